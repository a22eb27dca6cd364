#!/usr/bin/env bash
# The stand-in at quality 0.5 (a reference): its prior calibration for generated households,
# fitted on val households (seed 1001, 200 per layout) like standin_q1_bench.yaml, then its
# shrink chosen on other val households (seed 2002) by bench/quality/choose_shrink.py.
# Writes config/priors/standin_q05_bench.yaml. Needs run_model_servers.sh --only standin.
#
#   bench/sweep/fit_standin_q05.sh [OUT]     # default build/artifacts/sweep
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
O="${1:-build/artifacts/sweep}"
HK="${COCO_HOUSEKEEP_CSV:-../shared/housekeep/housekeep_rankings.csv}"
B="${COCO_BUILD_DIR:-build}/bin/coco_bench"
mkdir -p "$O"
Q05=(--config config/coco.yaml --config config/standin.yaml --config config/standin_q05.yaml)
"$B" --housekeep "$HK" "${Q05[@]}" --seed 1001 --problems 200 \
  --fit-calibration config/priors/standin_q05_bench.yaml > /dev/null
.venv/bin/python bench/quality/choose_shrink.py --housekeep "$HK" "${Q05[@]}" \
  --levels 0,0.25,0.5,0.75,1 --out "$O/shrink_standin_q05"
