#!/usr/bin/env bash
# The main job: the HSR apartment scene (paper Sec. IV-B) end to end in the simulator, with
# every process of the stack over LCM inside a private network namespace.
#
#   scripts/demo.sh [--method NAME] [--scenario FILE] [--keep-state]
#
# NAME: baseline, comodel, lgbu, mcqa, mcqa_comodel (default), mcqa_lgbu.
# Prints each plan, action, detect result and the top of the belief; writes a top-down PNG
# of the belief per step to build/artifacts/demo/; the last line is
#   episode: success=1 replans=N detects=M planning_s=X execution_s=Y
# Exits non-zero if the episode fails. The whole run is recorded with lcm-logger to
# build/state/demo-NAME/run.lcmlog (COCO_LCM_LOG overrides).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
METHOD=mcqa_comodel
SCENARIO="$ROOT/config/scenarios/hsr_apartment.yaml"
KEEP=0
while [ $# -gt 0 ]; do
  case "$1" in
    --method) METHOD="$2"; shift 2 ;;
    --scenario) SCENARIO="$(cd "$(dirname "$2")" && pwd)/$(basename "$2")"; shift 2 ;;
    --keep-state) KEEP=1; shift ;;
    -h|--help) sed -n '2,12p' "$0"; exit 0 ;;
    *) echo "demo.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
done
case "$METHOD" in
  baseline|comodel|lgbu|mcqa|mcqa_comodel|mcqa_lgbu) ;;
  *) echo "demo.sh: unknown method '$METHOD' (baseline, comodel, lgbu, mcqa, mcqa_comodel, mcqa_lgbu)" >&2; exit 2 ;;
esac
[ -f "$SCENARIO" ] || { echo "demo.sh: no scenario file $SCENARIO" >&2; exit 2; }
for b in coco_llm_gateway coco_sim coco_estimator coco_planner coco_executor coco_run_task; do
  [ -x "$BUILD/bin/$b" ] || { echo "demo.sh: $BUILD/bin/$b missing: run scripts/setup.sh first" >&2; exit 2; }
done
export COCO_METHOD="$METHOD" COCO_SCENARIO="$SCENARIO"
export COCO_STATE="$BUILD/state/demo-$METHOD"
export COCO_ARTIFACTS="$BUILD/artifacts/demo"
export COCO_LCM_LOG="${COCO_LCM_LOG:-$COCO_STATE/run.lcmlog}"  # lcm-logger records the run
[ "$KEEP" = 1 ] || rm -rf "$COCO_STATE"
mkdir -p "$COCO_STATE"
rm -f "$COCO_ARTIFACTS"/belief_*.png
mkdir -p "$COCO_ARTIFACTS"
LOG="$COCO_ARTIFACTS/launch.log"
echo "demo: method=$METHOD scenario=$SCENARIO (all process output: $LOG)"
# The narration comes from the 'task' process; everything goes to the log. The supervisor's
# own messages after the task ends are kept out of the last line.
set +e
# Emptied here, before tail follows it: truncated by the background job's own redirection it
# could still hold the previous run when tail starts (seen under load: the narration of the
# last demo, then "file truncated", then this one).
: >"$LOG"
"$ROOT/scripts/coco-launch" "$ROOT/config/launch/sim.yaml" --isolated --build-dir "$BUILD" \
  >>"$LOG" 2>&1 &
LAUNCH=$!
trap 'kill -INT $LAUNCH 2>/dev/null; wait $LAUNCH' INT TERM
tail -n +1 -f "$LOG" --pid=$LAUNCH | grep --line-buffered -E '^ *task +[|]|^ *coco-launch +[|].*(gave up|error|failed)' \
  | grep --line-buffered -v 'episode: ' | sed -u -E 's/^ *task +[|] //'
wait $LAUNCH
code=$?
set -e
line="$(grep -o 'episode: .*' "$LOG" | tail -n 1)"
if [ -z "$line" ]; then
  echo "demo: the episode did not finish (exit $code); see $LOG" >&2
  tail -n 30 "$LOG" >&2
  exit $(( code == 0 ? 1 : code ))
fi
echo "$line"
exit $code
