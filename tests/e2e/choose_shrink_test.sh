#!/usr/bin/env bash
# e2e: bench/quality/choose_shrink.py against the annotators' stand-in (a real HTTP server on
# 127.0.0.1, started here): it fits nothing, runs Baseline and MCQA at shrink 0 and 1 on val
# households, prints the table, and writes the chosen shrink into the calibration file. At
# shrink 1 the calibrated belief is exactly uniform, so MCQA must equal Baseline row for row
# (0.0 % reduction); the stand-in at quality 1 must win at shrink 0.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
SRC="${COCO_SOURCE_DIR:-$ROOT}"
HK="$SRC/../shared/housekeep/housekeep_rankings.csv"
PORT=18185
T="$(mktemp -d)"
pid=""
cleanup() { [[ -n "$pid" ]] && kill "$pid" 2>/dev/null; wait 2>/dev/null || true; rm -rf "$T"; }
trap cleanup EXIT
cd "$ROOT"
"$BUILD/bin/coco_annotations" --housekeep "$HK" --out "$T/annotations.json" 2>/dev/null
/usr/bin/python3 modules/llm/model_servers/standin_server.py --port $PORT --table "$T/annotations.json" \
  --quality 1 2>"$T/server.log" &
pid=$!
for _ in $(seq 1 100); do curl -sf "http://127.0.0.1:$PORT/health" >/dev/null && break; sleep 0.1; done
cp config/priors/standin_q1_bench.yaml "$T/cal.yaml"
cat >"$T/local.yaml" <<YAML
llm:
  completions_base_url: "http://127.0.0.1:$PORT/v1"
  cache_path: "$T/cache.sqlite"
prior:
  calibration:
    benchmark: $T/cal.yaml
YAML
/usr/bin/python3 bench/quality/choose_shrink.py --housekeep "$HK" \
  --config config/coco.yaml --config config/standin.yaml --config "$T/local.yaml" \
  --layouts 4r8s --problems 4 --levels 0,1 --methods mcqa --out "$T/out" >"$T/table.md" 2>"$T/run.log" \
  || { tail -20 "$T/run.log"; echo "FAIL: choose_shrink.py"; exit 1; }
cat "$T/table.md"
grep -q "^| 1 | 0.0 % | -\?0.0 % | 0 | 1 |$" "$T/table.md" || { echo "FAIL: shrink 1 row"; exit 1; }
# Row for row: MCQA at shrink 1 = Baseline in everything but planning wall time.
/usr/bin/python3 - "$T/out/bench/episodes.csv" <<'PY' || { echo "FAIL: shrink 1 is not exactly Baseline"; exit 1; }
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
key = lambda r: (r["replans"], r["execution_s"], r["detects"], r["base_distance"], r["success"])
base = {r["household_seed"]: key(r) for r in rows if r["method"] == "baseline"}
one = {r["household_seed"]: key(r) for r in rows if r["method"] == "mcqa@standin_shrink1"}
assert base and base == one, (base, one)
print(f"shrink 1 = Baseline on all {len(base)} households")
PY
grep -q '^shrink: 0 ' "$T/cal.yaml" || { grep shrink "$T/cal.yaml"; echo "FAIL: shrink 0 not chosen for the quality-1 stand-in"; exit 1; }
grep -q '^shrink_note: "chosen on val episodes: 4 households x 1 layouts' "$T/cal.yaml" || { echo "FAIL: no note"; exit 1; }
echo "PASS: choose_shrink ran on the stand-in, shrink 1 = Baseline, shrink 0 chosen and written"
