#!/bin/bash
# ros: RViz topics mid-task. roscore, the fake HSR, coco_rviz, coco_rviz_probe and the stack of
# config/launch/hsr.yaml run inside one private network namespace while the HSR apartment task
# runs. The probe subscribes coco_rviz's topics and the LCM channels they are drawn from, and
# checks (ros1_bridge/rviz/test/rviz_probe.cpp): every marker in frames.map, each array
# starting with DELETEALL; per belief one bar and one label per surface, the tallest bar on the
# most believed surface, bars on their surfaces' tops, labels with the belief's percentage, one
# particle point per particle; detections = an observation's (count, positions, classes) with
# its camera frustum; the plan path = a plan's move_base waypoints; the next detect's view; the
# layout. It must match at least 2 distinct beliefs, 1 detection and 1 plan before the task ends;
# the task must complete; everything is stopped at the end.
set -u
source "$(dirname "$0")/ros_stack.sh"
ros_test_enter "$0" "$@"
ros_stack_init "$COCO_BUILD_DIR/ros_test/hsr_rviz"
LOG="$ROS_STACK_DIR"
SCENARIO=config/scenarios/hsr_apartment.yaml

ros_start_roscore || exit 1
ros_start_fake_hsr "$SCENARIO" || exit 1
ros_start_proc rviz "$COCO_BUILD_DIR/bin/coco_rviz" --hsr-config config/hsr.yaml \
  --config config/coco.yaml
wait_log "$LOG/rviz.log" "publishing /coco/rviz/belief" 20 || exit 1
ros_start_proc probe "$COCO_BUILD_DIR/bin/coco_rviz_probe" --hsr-config config/hsr.yaml \
  --timeout-s 200 --min-beliefs 2 --min-detections 1 --min-plans 1
PROBE_PID=$!
export COCO_STATE="$LOG/state" COCO_ARTIFACTS="$LOG/artifacts" COCO_LCM_LOG="$LOG/run.lcmlog"
export COCO_SCENARIO="$SCENARIO" COCO_METHOD="${1:-mcqa_comodel}"
mkdir -p "$COCO_STATE"
scripts/coco-launch config/launch/hsr.yaml --build-dir "$COCO_BUILD_DIR" >"$LOG/launch.log" 2>&1
code=$?
line="$(grep -oE 'episode: success=[0-9]+ replans=[0-9]+ detects=[0-9]+ planning_s=[0-9.]+ execution_s=[0-9.]+' "$LOG/launch.log" | tail -n 1)"
echo "coco-launch exit $code; ${line:-no episode line}"
FAILS=0
fail() { echo "FAIL: $*"; FAILS=$((FAILS + 1)); }
if [[ "$code" != 0 || "$line" != *"success=1"* ]]; then
  fail "the HSR apartment task did not complete"; tail -n 40 "$LOG/launch.log"
fi
# The probe has seen everything it needs by now (it checks while the task runs); a few seconds
# for the last arrays, then its verdict.
n=0
while kill -0 "$PROBE_PID" 2>/dev/null && ((n < 50)); do sleep 0.1; n=$((n + 1)); done
if kill -0 "$PROBE_PID" 2>/dev/null; then
  fail "the probe had not matched enough arrays when the task ended"
  kill -TERM "$PROBE_PID"
fi
wait "$PROBE_PID"
probe_rc=$?
grep -vE '^\[' "$LOG/probe.log" | tail -n 3
grep -E "belief seq|detections of|plan of" "$LOG/probe.log" | sed -E 's/^\[[^]]*\] *//' | head -n 8
[[ $probe_rc == 0 ]] || fail "coco_rviz_probe exit $probe_rc"
# The topics are latched: a late subscriber (rviz started mid-task) still gets every one.
for t in /coco/rviz/belief /coco/rviz/detections /coco/rviz/plan /coco/rviz/plan_markers /coco/rviz/world; do
  timeout 10 rostopic echo -n 1 "$t" >"$LOG/echo_$(basename "$t").log" 2>&1 ||
    fail "rostopic echo -n 1 $t got nothing (latched?)"
done
grep -q "frame_id: \"map\"" "$LOG/echo_belief.log" || fail "belief markers not in map"
[[ $FAILS == 0 ]] && echo "PASS" || echo "FAILED ($FAILS)"
exit $((FAILS > 0))
