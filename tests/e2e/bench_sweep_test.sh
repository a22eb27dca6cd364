#!/usr/bin/env bash
# e2e: a small coco_bench sweep (2 layouts x 3 households x all 10 methods) writes one CSV row per
# episode, summary.md with Tables II and III for every method (cells recomputed here from the
# CSV: paired difference to the best method, t-interval with df = n - 1), the figures; a rerun
# appends nothing (resume), a row cut short by a kill is re-run, shards + merge give the same
# episodes, the Oracle needs no more replans than any method, and --scenario prints the
# appendix-style detect listing.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
BIN="$BUILD/bin/coco_bench"
SRC="${COCO_SOURCE_DIR:-$ROOT}"
HK="$SRC/../shared/housekeep/housekeep_rankings.csv"
OUT="$BUILD/artifacts/e2e/bench_sweep"
cd "$ROOT"
[[ -x "$BIN" ]] || { echo "FAIL: $BIN not built"; exit 1; }
[[ -f "$HK" ]] || { echo "FAIL: Housekeep CSV $HK missing"; exit 1; }
rm -rf "$OUT"; mkdir -p "$OUT"
fail() { echo "FAIL: $*"; exit 1; }

# The real offline model servers (Gemma, MiniLM) on ports of the test's own, so the MCQA rows
# are answered (coco_bench --max-fallbacks defaults to 0: no plausible uniform rows).
LLM_PORT=18181 EMBED_PORT=18182
modules/llm/model_servers/run_model_servers.sh --llm-port $LLM_PORT --embed-port $EMBED_PORT \
  --wait-ready >"$OUT/servers.log" 2>&1 &
SERVERS=$!
trap 'kill -TERM $SERVERS 2>/dev/null; wait $SERVERS 2>/dev/null' EXIT
for _ in $(seq 1 240); do
  curl -sf http://127.0.0.1:$LLM_PORT/health >/dev/null && curl -sf http://127.0.0.1:$EMBED_PORT/health >/dev/null && break
  kill -0 $SERVERS 2>/dev/null || { cat "$OUT/servers.log"; fail "the model servers exited"; }
  sleep 0.5
done
cat >"$OUT/servers.yaml" <<YAML
# bench_sweep_test: the model servers it started
llm:
  completions_base_url: "http://127.0.0.1:$LLM_PORT/v1"
  embeddings_base_url: "http://127.0.0.1:$EMBED_PORT/v1"
YAML
# 3 households: the LGBU rows ask Gemma two questions per replan, cold on a fresh machine, and
# are most of this test's time (5 households took 13 min on shared cores).
PROBLEMS=3
ARGS=(--housekeep "$HK" --config config/coco.yaml --config "$OUT/servers.yaml"
      --layouts 4r8s,6r12s --problems $PROBLEMS --methods all --jobs 2)
N_METHODS=10  # baseline comodel mcqa mcqa_comodel lgbu mcqa_lgbu oracle human_prior human_comodel human_answers
EXPECT=$((2 * PROBLEMS * N_METHODS))

echo "== sweep"
t0=$(date +%s.%N)
"$BIN" "${ARGS[@]}" --out "$OUT/run" 2>"$OUT/run.log" || { tail -20 "$OUT/run.log"; fail "sweep failed"; }
t1=$(date +%s.%N)
echo "sweep wall time: $(awk -v a="$t0" -v b="$t1" 'BEGIN { print b - a }') s"
CSV="$OUT/run/episodes.csv"
# coco_bench's columns (docs/evaluation.md): the paper's, the model that answered, and the
# living-in-a-home ones (task_index 1 and memory 0 in a single-task run; the learned move rate
# empty).
HEADER='layout,household_seed,method,success,replans,planning_s,execution_s,detects,base_distance,fallbacks,llm,task_index,memory,target,target_known,moves_before_found,move_rate_per_h,move_rate_lo_per_h,move_rate_hi_per_h,true_move_rate_per_h'
NCOL=20
head -1 "$CSV" | grep -qx "$HEADER" || fail "bad header: $(head -1 "$CSV")"
rows=$(($(wc -l <"$CSV") - 1))
(( rows == EXPECT )) || fail "episodes.csv has $rows rows, expected $EXPECT"
awk -F, -v n=$NCOL 'NR > 1 && NF != n { bad = 1 } END { exit bad }' "$CSV" || fail "a row has != $NCOL columns"
dups=$(tail -n +2 "$CSV" | cut -d, -f1-3 | sort | uniq -d | wc -l)
(( dups == 0 )) || fail "$dups duplicate (layout, household, method) rows"
for l in 4r8s 6r12s; do
  for m in baseline comodel mcqa mcqa_comodel lgbu mcqa_lgbu oracle human_prior human_comodel human_answers; do
    n=$(awk -F, -v l=$l -v m=$m '$1 == l && $3 == m' "$CSV" | wc -l)
    (( n == PROBLEMS )) || fail "$l/$m has $n rows, expected $PROBLEMS"
  done
done
grep -q "episodes/s" "$OUT/run.log" || fail "no progress lines on stderr"

echo "== summary.md"
SUM="$OUT/run/summary.md"
python3 - "$CSV" "$SUM" <<'EOF' || fail "summary.md does not match the CSV"
import csv, math, re, sys
rows = list(csv.DictReader(open(sys.argv[1])))
text = open(sys.argv[2]).read()
names = {"baseline": "Baseline", "comodel": "Co-Model", "mcqa": "MCQA",
         "mcqa_comodel": "MCQA with Co-Model", "lgbu": "LGBU", "mcqa_lgbu": "MCQA with LGBU",
         "oracle": "Oracle (reference)", "human_prior": "Human prior (reference)",
         "human_comodel": "Human prior with annotation Co-Model (reference)",
         "human_answers": "Human answers (reference)"}
t975 = {1: 12.7062, 2: 4.30265, 3: 3.18245, 4: 2.77645, 5: 2.57058}
layouts = ["4r8s", "6r12s"]
def table(title):
    m = re.search(r"## " + title + r"[^\n]*\n\n(.*?)\n\n", text, re.S)
    assert m, "no section " + title
    lines = [l for l in m.group(1).splitlines() if l.startswith("| **")]
    cells = {}
    for l in lines:
        parts = [p.strip() for p in l.strip("|").split("|")]
        cells[parts[0].strip("*")] = parts[1:]
    return cells
for title, metric in [("Table II", lambda r: float(r["planning_s"]) + float(r["execution_s"])),
                      ("Table III", lambda r: float(r["replans"]))]:
    cells = table(title)
    for key, disp in names.items():
        assert disp in cells, f"{title}: no row for {disp}"
    for li, l in enumerate(layouts):
        v = {}
        for r in rows:
            if r["layout"] == l:
                v.setdefault(r["method"], {})[r["household_seed"]] = metric(r)
        means = {m: sum(x.values()) / len(x) for m, x in v.items()}
        order = ["baseline", "comodel", "mcqa", "mcqa_comodel", "lgbu", "mcqa_lgbu", "oracle",
                 "human_prior", "human_comodel", "human_answers"]
        # The best of the paper's six; the references' rows are their difference to it.
        best = min(order[:6], key=lambda m: (means[m], order.index(m)))
        for m in order:
            cell = cells[names[m]][li]
            if m == best:
                assert cell == "0", f"{title} {l}: best {m} shows {cell}"
                continue
            d = [v[m][s] - v[best][s] for s in v[m]]
            n = len(d); mu = sum(d) / n
            sd = math.sqrt(sum((x - mu) ** 2 for x in d) / (n - 1))
            hw = t975[n - 1] * sd / math.sqrt(n)
            got = re.match(r"(-?[\d.]+) ± (-?[\d.]+|n/a)( \*)?$", cell)
            assert got, f"{title} {l} {m}: cell '{cell}'"
            assert abs(float(got.group(1)) - mu) <= 0.051, f"{title} {l} {m}: mean {got.group(1)} != {mu:.2f}"
            # Printed to 0.1; the t quantiles above have 6 digits, the tool's are exact (Boost):
            # a wide interval (LGBU's, ~1400 s) may differ by a few thousandths at a rounding edge.
            assert abs(float(got.group(2)) - hw) <= 0.051 + 1e-5 * abs(hw), f"{title} {l} {m}: CI {got.group(2)} != {hw:.2f}"
            assert (got.group(3) is not None) == (mu - hw > 0 and abs(mu) >= 0.05), f"{title} {l} {m}: '*' wrong in '{cell}'"
    print(f"{title}: all {len(names)} methods x {len(layouts)} layouts match the CSV")
assert "Reduction in cumulative time against Baseline" in text
EOF
[[ -s "$OUT/run/summary.csv" && -s "$OUT/run/paired.csv" ]] || fail "summary.csv / paired.csv missing"
grep -q "figures (PNG, SVG, PDF) drawn in" "$OUT/run.log" || fail "coco_bench did not draw the figures"
echo "== the plotting program by hand on the sweep's output"
mkdir -p "$OUT/replot"
"$ROOT/.venv/bin/python" "$ROOT/scripts/plots/coco_plots.py" --quiet bench "$OUT/run" --out-dir "$OUT/replot" \
  || fail "coco_plots.py bench failed"
for dir in "$OUT/run" "$OUT/replot"; do
  for l in 4r8s 6r12s; do
    for f in "fig3_time_$l" "fig4_replans_$l"; do
      for ext in png svg pdf; do [[ -s "$dir/$f.$ext" ]] || fail "$dir/$f.$ext missing or empty"; done
      head -c 8 "$dir/$f.png" | od -An -tx1 | tr -d ' \n' | grep -q '^89504e470d0a1a0a$' || fail "$f.png is not a PNG"
      head -c 5 "$dir/$f.pdf" | grep -q '%PDF-' || fail "$f.pdf is not a PDF"
      grep -q '<svg' "$dir/$f.svg" || fail "$f.svg is not an SVG"
    done
  done
done

echo "== Oracle needs no more replans than any method (mean per layout)"
awk -F, 'NR > 1 { s[$1 "," $3] += $5; n[$1 "," $3]++ }
  END { for (k in s) { split(k, a, ","); m[a[1]] = 1 }
        for (l in m) for (k in s) { split(k, a, ",");
          if (a[1] == l && s[l ",oracle"] / n[l ",oracle"] > s[k] / n[k] + 1e-9) {
            print "oracle worse than " a[2] " in " l; bad = 1 } }
        exit bad }' "$CSV" || fail "Oracle needs more replans than some method"

echo "== resume: a rerun appends nothing"
before=$(md5sum <"$CSV")
"$BIN" "${ARGS[@]}" --out "$OUT/run" 2>"$OUT/rerun.log" || fail "rerun failed"
grep -q "0 episodes to run" "$OUT/rerun.log" || { cat "$OUT/rerun.log"; fail "rerun ran episodes"; }
[[ "$(md5sum <"$CSV")" == "$before" ]] || fail "rerun changed episodes.csv"

echo "== resume after a kill: a row cut short is re-run"
last=$(tail -1 "$CSV")
head -n -1 "$CSV" >"$OUT/cut.csv"; printf '%s' "${last:0:20}" >>"$OUT/cut.csv"; cp "$OUT/cut.csv" "$CSV"
"$BIN" "${ARGS[@]}" --out "$OUT/run" 2>"$OUT/rerun2.log" || fail "rerun after cut failed"
grep -q "^coco_bench: 1 episodes to run" "$OUT/rerun2.log" || { cat "$OUT/rerun2.log"; fail "cut row not re-run"; }
rows=$(($(tail -n +2 "$CSV" | awk -F, -v n=$NCOL 'NF == n' | wc -l)))
(( rows == EXPECT )) || fail "after the cut rerun: $rows complete rows, expected $EXPECT"

echo "== shards + merge"
"$BIN" "${ARGS[@]}" --shard 0/2 --out "$OUT/s0" 2>"$OUT/s0.log" || fail "shard 0/2 failed"
"$BIN" "${ARGS[@]}" --shard 1/2 --out "$OUT/s1" 2>"$OUT/s1.log" || fail "shard 1/2 failed"
n0=$(($(wc -l <"$OUT/s0/episodes.csv") - 1)); n1=$(($(wc -l <"$OUT/s1/episodes.csv") - 1))
(( n0 == EXPECT / 2 && n1 == EXPECT / 2 )) || fail "shards have $n0 + $n1 rows, expected $((EXPECT / 2)) each"
"$BIN" merge "$OUT/s0" "$OUT/s1" --out "$OUT/merged" 2>"$OUT/merge.log" || { cat "$OUT/merge.log"; fail "merge failed"; }
# Episodes are deterministic given the household seed; only planning_s (wall time) may differ.
diff <(tail -n +2 "$CSV" | awk -F, -v n=$NCOL 'NF == n' | cut -d, -f1-5,7- | sort) \
     <(tail -n +2 "$OUT/merged/episodes.csv" | cut -d, -f1-5,7- | sort) || fail "merged shard episodes differ from the single run's"
grep -q "## Table II" "$OUT/merged/summary.md" || fail "merge wrote no summary"
[[ -s "$OUT/merged/fig3_time_6r12s.png" && -s "$OUT/merged/fig3_time_6r12s.svg" ]] || fail "merge wrote no figures"

echo "== adversarial"
"$BIN" --housekeep "$HK" --config config/coco.yaml --config "$OUT/servers.yaml" --layouts 6r12s \
  --problems 1 --methods baseline,mcqa_comodel --adversarial \
  --out "$OUT/adv" 2>"$OUT/adv.log" || fail "adversarial run failed"
for ext in png svg pdf; do [[ -s "$OUT/adv/fig6_adversarial.$ext" ]] || fail "fig6_adversarial.$ext missing"; done

echo "== scenario"
"$BIN" --scenario config/scenarios/hsr_apartment.yaml --config config/coco.yaml --config "$OUT/servers.yaml" \
  --methods baseline,comodel,mcqa_comodel \
  >"$OUT/scenario.txt" 2>"$OUT/scenario.log" || { cat "$OUT/scenario.log"; fail "scenario failed"; }
cat "$OUT/scenario.txt"
for m in "Baseline:" "Co-Model:" "MCQA with Co-Model:"; do
  grep -qx "$m" "$OUT/scenario.txt" || fail "scenario output lacks '$m'"
done
[[ $(grep -c '^Num of Replan: [0-9]' "$OUT/scenario.txt") == 3 ]] || fail "scenario: not 3 'Num of Replan' lines"
grep -Eq '^detect \?apple \?[a-z_0-9]+ \?[a-z_0-9]+ \(1\)' "$OUT/scenario.txt" || fail "scenario: no detect line"
echo "PASS: $EXPECT episodes, tables match, resume, shards+merge, oracle, scenario"
