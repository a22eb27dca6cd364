#!/usr/bin/env bash
# The whole benchmark at one commit: every per-episode data set behind docs/results.md,
# docs/priors.md and the living-in-a-home section, each into OUT/<name>/ (coco_bench's
# episodes.csv, summaries, figures). Resumable: coco_bench keeps the rows it has; a step whose
# folder is complete is skipped in seconds.
#
#   bench/sweep/rerun.sh [--only NAME[,NAME...]] [OUT]       # default OUT build/artifacts/sweep
#   scripts/docs/collect_data.sh OUT                         # then: the data into docs/data/
#
# Steps (names): main main_paper_literal gemma_raw standin_q1 standin_q1_raw standin_q05 standin_q05_raw
# lgbu_gemma adversarial5 adversarial50 adversarial50_standin apartment living_p01
# living_p01_adversarial living_p1 living_p1_adversarial living_p0 coverage_calibration
# coverage_calibration_adversarial. 6 layouts x 50 test households (seed 1) unless
# a step says otherwise; the stand-in rows are references (docs/llm.md).
# Needs the model servers on loopback (started here if not up): run_model_servers.sh (Gemma,
# MiniLM) and run_model_servers.sh --only standin. Measured times: docs/results.md.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
ONLY=""
if [ "${1:-}" = "--only" ]; then ONLY=",$2,"; shift 2; fi
O="${1:-build/artifacts/sweep}"
HK="${COCO_HOUSEKEEP_CSV:-../shared/housekeep/housekeep_rankings.csv}"
B="${COCO_BUILD_DIR:-build}/bin/coco_bench"
JOBS="${COCO_JOBS:-2}"
P=(--housekeep "$HK" --jobs "$JOBS")
mkdir -p "$O"
started=()
up() { curl -sf "http://127.0.0.1:$1/health" >/dev/null; }
trap 'for p in "${started[@]}"; do kill -TERM "$p" 2>/dev/null || true; done' EXIT
if ! up 18081 || ! up 18082; then modules/llm/model_servers/run_model_servers.sh --wait-ready & started+=($!); fi
if ! up 18085; then modules/llm/model_servers/run_model_servers.sh --only standin --wait-ready & started+=($!); fi
for _ in $(seq 1 600); do up 18081 && up 18082 && up 18085 && break; sleep 0.5; done

# The stand-in (a reference): config/standin.yaml, and at quality 0.5 with its own calibration
# (fitted on val households: bench/sweep/fit_standin_q05.sh) config/standin_q05.yaml on top.
Q1=(--config config/coco.yaml --config config/standin.yaml)
Q05=("${Q1[@]}" --config config/standin_q05.yaml)

step() {  # step NAME coco_bench-args...
  local name="$1"; shift
  if [ -n "$ONLY" ] && [[ "$ONLY" != *",$name,"* ]]; then return 0; fi
  echo "==> [rerun] $name: coco_bench $*" >&2
  local t0=$SECONDS
  git rev-parse --short HEAD > "$O/$name.commit"
  echo "coco_bench $* --out $O/$name" > "$O/$name.cmd"
  "$B" "$@" --out "$O/$name" 2> >(tee "$O/$name.log" >&2)
  echo "==> [rerun] $name done in $(( SECONDS - t0 )) s" >&2
}
FIFTY=(--problems 50 --seed 1)
SIX="baseline,comodel,mcqa,mcqa_comodel,lgbu,mcqa_lgbu"
step main "${P[@]}" "${FIFTY[@]}" --methods baseline,comodel,mcqa,mcqa_comodel,oracle,human_prior,human_comodel,human_answers
# The paper's eq. 3 and DetectCost as they read (config/paper_literal.yaml), the methods of
# Table II: what the two exact readings (the defaults) change.
step main_paper_literal "${P[@]}" "${FIFTY[@]}" --config config/coco.yaml --config config/paper_literal.yaml --methods baseline,comodel,mcqa,mcqa_comodel,oracle,human_prior --variant paper_literal
step gemma_raw "${P[@]}" "${FIFTY[@]}" --prior-source model --methods mcqa,mcqa_comodel --variant gemma_raw
step standin_q1 "${P[@]}" "${FIFTY[@]}" "${Q1[@]}" --methods mcqa,mcqa_comodel,lgbu,mcqa_lgbu --variant standin_q1
step standin_q1_raw "${P[@]}" "${FIFTY[@]}" "${Q1[@]}" --prior-source model --methods mcqa,mcqa_comodel,mcqa_lgbu --variant standin_q1_raw
step standin_q05 "${P[@]}" "${FIFTY[@]}" "${Q05[@]}" --methods mcqa,mcqa_comodel,lgbu,mcqa_lgbu --variant standin_q05
step standin_q05_raw "${P[@]}" "${FIFTY[@]}" "${Q05[@]}" --prior-source model --methods mcqa,mcqa_comodel,mcqa_lgbu --variant standin_q05_raw
# LGBU with Gemma: two questions per replan and most episodes reach the replan limit (about
# half a minute of wall time each on 2 cores, cache warm), so the number of households is a knob:
# COCO_LGBU_GEMMA_PROBLEMS (default 50; the committed run says what it used).
step lgbu_gemma "${P[@]}" --problems "${COCO_LGBU_GEMMA_PROBLEMS:-50}" --seed 1 --methods lgbu,mcqa_lgbu
# The paper's Fig. 6: adversarial placements on 6r12s, its 5 households and 50 (Gemma's LGBU
# rows are lgbu_gemma's, in the world with common sense: see there for why).
ADV="baseline,comodel,mcqa,mcqa_comodel,oracle,human_prior"
step adversarial5 "${P[@]}" --problems 5 --seed 1 --layouts 6r12s --adversarial --methods "$ADV"
step adversarial50 "${P[@]}" --problems 50 --seed 1 --layouts 6r12s --adversarial --methods "$ADV"
step adversarial50_standin "${P[@]}" --problems 50 --seed 1 --layouts 6r12s --adversarial "${Q1[@]}" --methods mcqa,mcqa_comodel,lgbu,mcqa_lgbu --variant standin_q1
# The HSR apartment (Sec. IV-B), simulated: times next to the paper's 365 / 112 / 100 s.
step apartment --scenario config/scenarios/hsr_apartment.yaml --methods "$SIX,oracle"
# Living in a home (issue 33): 6r12s and 8r32s x 30 households x 10 tasks, paired with and
# without the household memory.
L=(--layouts 6r12s,8r32s --problems 30 --seed 1 --tasks-per-household 10 --memory both)
step living_p01 "${P[@]}" "${L[@]}" --move-prob 0.1 --methods baseline,mcqa_comodel,oracle
step living_p01_adversarial "${P[@]}" "${L[@]}" --move-prob 0.1 --adversarial --methods baseline,mcqa_comodel,oracle
step living_p1 "${P[@]}" "${L[@]}" --move-prob 1 --methods baseline,mcqa_comodel,oracle
step living_p1_adversarial "${P[@]}" "${L[@]}" --move-prob 1 --adversarial --methods baseline,mcqa_comodel
step living_p0 "${P[@]}" "${L[@]}" --move-prob 0 --methods baseline,mcqa_comodel,oracle
# The memory's miss model against the simulated detector (estimator.memory.coverage_full is
# read from these): households of seed 2, not the reported seed 1.
C=(--layouts 6r12s,8r32s --problems 30 --seed 2 --tasks-per-household 10 --memory on --move-prob 0.1 --methods baseline --coverage-calibration)
step coverage_calibration "${P[@]}" "${C[@]}"
step coverage_calibration_adversarial "${P[@]}" "${C[@]}" --adversarial
echo "==> [rerun] all steps done; data in $O (scripts/docs/collect_data.sh $O)" >&2
