#!/usr/bin/env bash
# e2e: one seeded episode of the HSR apartment scene run twice: in-process (coco_episode_run,
# no LCM) and across processes (scripts/demo.sh: every node over udpm in a private network
# namespace). Both must end with the same detect sequence and the same number of replans.
# The LCM run is recorded with lcm-logger for log_replay_test.sh.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
METHOD="${1:-comodel}"
OUT="$BUILD/artifacts/e2e/equivalence-$METHOD"
rm -rf "$OUT"; mkdir -p "$OUT"
cd "$ROOT"

echo "== in-process ($METHOD)"
"$BUILD/bin/coco_episode_run" --layout config/scenarios/hsr_apartment.yaml --method "$METHOD" \
  >"$OUT/in_process.txt" 2>&1 || { cat "$OUT/in_process.txt"; echo "FAIL: in-process episode failed"; exit 1; }
echo "== multi-process ($METHOD)"
COCO_LCM_LOG="$OUT/run.lcmlog" "$ROOT/scripts/demo.sh" --method "$METHOD" >"$OUT/multi_process.txt" 2>&1 || {
  tail -n 40 "$OUT/multi_process.txt"; echo "FAIL: multi-process episode failed"; exit 1; }

seq_of() { grep -E '^ *detect \?' "$1" | sed -E 's/^ *//; s/, saw.*$//'; }
line_of() { grep -oE 'episode: success=[0-9]+ replans=[0-9]+ detects=[0-9]+' "$1" | tail -n 1; }
seq_of "$OUT/in_process.txt" >"$OUT/in_process.detects"
seq_of "$OUT/multi_process.txt" >"$OUT/multi_process.detects"
echo "in-process:    $(line_of "$OUT/in_process.txt")"
echo "multi-process: $(line_of "$OUT/multi_process.txt")"
cat "$OUT/in_process.detects"
if ! diff -u "$OUT/in_process.detects" "$OUT/multi_process.detects"; then
  echo "FAIL: detect sequences differ"; exit 1
fi
if [ "$(line_of "$OUT/in_process.txt")" != "$(line_of "$OUT/multi_process.txt")" ]; then
  echo "FAIL: episode lines differ"; exit 1
fi
[ -s "$OUT/in_process.detects" ] || { echo "FAIL: no detects recorded"; exit 1; }
echo "PASS: identical detect sequence and replans"
