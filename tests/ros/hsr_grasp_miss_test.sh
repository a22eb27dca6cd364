#!/bin/bash
# ros: a grasp that knows. The HSR apartment task over the bridge (config/launch/hsr.yaml, as
# hsr_stack_test.sh) with the fake HSR told to miss the first grasp (--miss-grasps 1: its hand
# closes on nothing and reaches the closed limit). Checks:
#   - the fake missed grasp 1 and held on grasp 2 (its log);
#   - the bridge read the hand joint after closing and FAILED the first pick with the measured
#     position: "grasp missed: hand_motor_joint at -0.100 rad after closing ...";
#   - the executor replanned on that status, the second pick SUCCEEDED ("holding"), and the task
#     still succeeded (episode line success=1, replans >= 1);
#   - everything is stopped at the end (ros_stack.sh).
set -u
source "$(dirname "$0")/ros_stack.sh"
ros_test_enter "$0" "$@"
ros_stack_init "$COCO_BUILD_DIR/ros_test/hsr_grasp_miss"
LOG="$ROS_STACK_DIR"
SCENARIO=config/scenarios/hsr_apartment.yaml

ros_start_roscore || exit 1
ros_start_fake_hsr "$SCENARIO" --miss-grasps 1 || exit 1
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
  fail "the task did not complete after the missed grasp"; tail -n 40 "$LOG/launch.log"
fi
replans="$(sed -E 's/.*replans=([0-9]+).*/\1/' <<<"$line")"
[[ -n "$line" && "$replans" -ge 1 ]] || fail "no replan counted (replans=${replans:-?})"
grep -q "grasp 1: missed on purpose" "$LOG/fake_hsr.log" || fail "the fake HSR did not miss grasp 1"
grep -q "grasp 2: stops on the object" "$LOG/fake_hsr.log" || fail "the fake HSR did not hold on grasp 2"
miss='grasp missed: hand_motor_joint at -0.100 rad after closing \(at or below -0.050 rad: nothing held\)'
if grep -E "$miss" "$LOG/launch.log" | grep -q "FAILED"; then
  echo "bridge: $(grep -E "$miss" "$LOG/launch.log" | grep -m1 FAILED | sed -E 's/^.*(command [0-9]+)/\1/')"
else
  fail "no pick FAILED with the measured hand position"; grep -iE "grasp|pick" "$LOG/launch.log" | tail -n 20
fi
grep -qE "replan [0-9]+: .*grasp missed" "$LOG/launch.log" || fail "the executor did not replan on the missed grasp"
grep -qE "holding '[a-z_]+' \(hand_motor_joint at 0.350 rad\)" "$LOG/launch.log" ||
  fail "the bridge never saw the hand holding the object"
[[ $FAILS == 0 ]] && echo "PASS" || echo "FAILED ($FAILS)"
exit $((FAILS > 0))
