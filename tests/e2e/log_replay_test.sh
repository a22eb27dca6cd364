#!/usr/bin/env bash
# e2e: records a demo run with lcm-logger (scripts/demo.sh does by default), then feeds the
# log's observations and LLM answers to a fresh estimator (coco_replay_check) and checks it
# reproduces every recorded belief.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
METHOD="${1:-mcqa_comodel}"
OUT="$BUILD/artifacts/e2e/log_replay-$METHOD"
rm -rf "$OUT"; mkdir -p "$OUT"
cd "$ROOT"
COCO_LCM_LOG="$OUT/run.lcmlog" "$ROOT/scripts/demo.sh" --method "$METHOD" >"$OUT/demo.txt" 2>&1 || {
  tail -n 40 "$OUT/demo.txt"; echo "FAIL: demo run failed"; exit 1; }
[ -s "$OUT/run.lcmlog" ] || { echo "FAIL: lcm-logger wrote no log"; exit 1; }
echo "recorded $(stat -c %s "$OUT/run.lcmlog") bytes; $(tail -n 1 "$OUT/demo.txt")"
"$BUILD/bin/coco_replay_check" --log "$OUT/run.lcmlog" --config config/coco.yaml | tee "$OUT/replay.txt"
grep -qE "^replayed [1-9][0-9]* observations, matched [1-9]" "$OUT/replay.txt" || { echo "FAIL: nothing replayed"; exit 1; }
echo "PASS"
