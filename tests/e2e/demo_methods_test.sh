#!/usr/bin/env bash
# e2e (issue acceptance): scripts/demo.sh succeeds with --method baseline and with
# --method mcqa_comodel, and on the apartment scene MCQA with Co-Model needs no more replans
# than Baseline (the paper: 4 vs 1).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
OUT="$BUILD/artifacts/e2e/demo_methods"
mkdir -p "$OUT"
declare -A replans
for m in baseline mcqa_comodel; do
  echo "== scripts/demo.sh --method $m"
  if ! "$ROOT/scripts/demo.sh" --method "$m" >"$OUT/$m.txt" 2>&1; then
    tail -n 40 "$OUT/$m.txt"; echo "FAIL: demo --method $m failed"; exit 1
  fi
  last="$(tail -n 1 "$OUT/$m.txt")"
  echo "$last"
  [[ "$last" =~ ^episode:\ success=1\ replans=([0-9]+)\ detects=([0-9]+)\ planning_s=[0-9.]+\ execution_s=[0-9.]+$ ]] || {
    echo "FAIL: last line of demo --method $m is not the episode line: '$last'"; exit 1; }
  replans[$m]="${BASH_REMATCH[1]}"
  ls "$BUILD/artifacts/demo"/belief_*.png >/dev/null 2>&1 || { echo "FAIL: no belief PNGs written"; exit 1; }
done
if (( replans[mcqa_comodel] > replans[baseline] )); then
  echo "FAIL: mcqa_comodel needed ${replans[mcqa_comodel]} replans, baseline ${replans[baseline]}"; exit 1
fi
echo "PASS: baseline replans=${replans[baseline]}, mcqa_comodel replans=${replans[mcqa_comodel]}"
