#!/bin/bash
# ros: the whole stack on the (fake) HSR. roscore, the fake HSR and the rest of the stack
# started from config/launch/hsr.yaml (the bridge in place of coco_sim) run inside one private
# network namespace; the HSR apartment task must complete, and `rostopic echo` of the head
# command topic must show the head commands the bridge sent. Everything is stopped at the end.
set -u
source "$(dirname "$0")/ros_stack.sh"
ros_test_enter "$0" "$@"
ros_stack_init "$COCO_BUILD_DIR/ros_test/hsr_stack"
LOG="$ROS_STACK_DIR"
SCENARIO=config/scenarios/hsr_apartment.yaml

ros_start_roscore || exit 1
ros_start_fake_hsr "$SCENARIO" || exit 1
ros_start_proc head_echo rostopic echo /hsrb/head_trajectory_controller/command
export COCO_STATE="$LOG/state" COCO_ARTIFACTS="$LOG/artifacts" COCO_LCM_LOG="$LOG/run.lcmlog"
export COCO_SCENARIO="$SCENARIO" COCO_METHOD="${1:-mcqa_comodel}"
mkdir -p "$COCO_STATE"
# Already inside the namespace: coco-launch runs without --isolated here.
scripts/coco-launch config/launch/hsr.yaml --build-dir "$COCO_BUILD_DIR" >"$LOG/launch.log" 2>&1
code=$?
line="$(grep -oE 'episode: success=[0-9]+ replans=[0-9]+ detects=[0-9]+ planning_s=[0-9.]+ execution_s=[0-9.]+' "$LOG/launch.log" | tail -n 1)"
echo "coco-launch exit $code; ${line:-no episode line}"
FAILS=0
if [[ "$code" != 0 || "$line" != *"success=1"* ]]; then
  echo "FAIL: the HSR apartment task did not complete over the bridge"; tail -n 40 "$LOG/launch.log"; FAILS=1
fi
sleep 0.5
if grep -q "head_pan_joint" "$LOG/head_echo.log" && grep -q "positions" "$LOG/head_echo.log"; then
  echo "rostopic echo saw $(grep -c 'positions' "$LOG/head_echo.log") head command(s)"
else
  echo "FAIL: rostopic echo of /hsrb/head_trajectory_controller/command showed nothing"; FAILS=1
fi
[[ $FAILS == 0 ]] && echo "PASS" || echo "FAILED"
exit $FAILS
