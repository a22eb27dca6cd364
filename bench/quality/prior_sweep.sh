#!/usr/bin/env bash
# The prior sweep of docs/results.md: 6 layouts x 50 test households (seed 1) for the paper's
# methods with the calibrated default prior, the same uncalibrated, the annotators' stand-in
# (a reference) calibrated and uncalibrated, and the references; merged into OUT/final.
#
#   bench/quality/prior_sweep.sh [OUT]      # default build/artifacts/bench/priors
#
# Needs the model servers on loopback: modules/llm/model_servers/run_model_servers.sh (Gemma and
# MiniLM) and run_model_servers.sh --only standin (started here if not up). Resumable.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
HK="${COCO_HOUSEKEEP_CSV:-../shared/housekeep/housekeep_rankings.csv}"
B="${COCO_BUILD_DIR:-build}/bin/coco_bench"
O="${1:-build/artifacts/bench/priors}"
P=(--housekeep "$HK" --problems 50 --jobs 2)
started=()
up() { curl -sf "http://127.0.0.1:$1/health" >/dev/null; }
trap 'for p in "${started[@]}"; do kill -TERM "$p" 2>/dev/null || true; done' EXIT
if ! up 18081 || ! up 18082; then modules/llm/model_servers/run_model_servers.sh --wait-ready & started+=($!); fi
if ! up 18085; then modules/llm/model_servers/run_model_servers.sh --only standin --wait-ready & started+=($!); fi
for _ in $(seq 1 600); do up 18081 && up 18082 && up 18085 && break; sleep 0.5; done
"$B" "${P[@]}" --methods baseline,comodel,mcqa,mcqa_comodel,oracle,human_prior,human_answers --out "$O/main"
"$B" "${P[@]}" --config config/standin.yaml --methods mcqa,mcqa_comodel --variant standin_q1 --out "$O/standin"
"$B" "${P[@]}" --config config/standin.yaml --prior-source model --methods mcqa,mcqa_comodel \
  --variant standin_q1_raw --out "$O/standin_raw"
"$B" "${P[@]}" --prior-source model --methods mcqa,mcqa_comodel --variant gemma_raw --out "$O/gemma_raw"
"$B" merge "$O/main" "$O/standin" "$O/standin_raw" "$O/gemma_raw" --out "$O/final"
echo "$O/final/summary.md"
