#!/bin/bash
# Integration test of coco_ros1_bridge against a real roscore and the fake HSR, driven over
# LCM like the executor drives coco_sim. Runs itself inside a private network namespace so
# ROS (127.0.0.1) and LCM udpm multicast stay on loopback.
#
#   COCO_BUILD_DIR=build-ros tests/ros/hsr_bridge_test.sh      (from the repository root)
#
# Checks, in order:
#   1. the bridge, started before roscore, logs "ROS master at ... unreachable, retrying every
#      2 s", keeps running, publishes COCO_WORLD, and rejects a command naming the master;
#   2. after roscore + fake HSR come up it connects and publishes COCO_ROBOT_STATE;
#   3. move_base along a path -> MoveBaseAction goal (final waypoint), SUCCEEDED, state at goal
#      (published before the status, as coco_sim does);
#   4. move_head -> JointTrajectory seen by `rostopic echo -n 1`, SUCCEEDED, state has the head;
#   5. detect in front of the kitchen table -> observation: banana on table, apple hidden behind
#      the boxes (Bullet ground truth in the fake), camera pose from base + measured head;
#   6. detect from the far side -> the apple at its true position (detections arrive in the
#      camera optical frame and go through tf: map -> base_footprint -> camera); the same
#      command resent -> its stored result replayed;
#  6b. move_head with a camera height -> arm_lift_joint through the arm controller, the height
#      back in the state from joint_states; a height beyond camera.max_height_m -> REJECTED;
#   7. a goal outside the map -> FAILED "move_base aborted: goal outside the map";
#   8. pick then place -> SUCCEEDED, held_object set/cleared, arm + gripper commands sent;
#   9. SIGTERM to the bridge during a move_base -> goal cancelled, the fake sees it preempted;
#  10. a second bridge with pose_source tf and intermediate waypoints: state from tf, one goal
#      per waypoint;
#  11. a new command preempts the running one (PREEMPTED "superseded by command N");
#  12. roscore (and the robot's nodes) restarted: the bridge re-registers by itself;
#  13. a head topic nobody subscribes to -> REJECTED "no subscriber on <topic>"; a head
#      target beyond the joint limits -> REJECTED naming the limits;
#  14. everything stopped (trap), no leftover processes.
#
# To build a bigger test (e.g. the whole stack with config/launch/hsr.yaml), source
# tests/ros/ros_stack.sh and call ros_stack_init, ros_start_roscore, ros_start_fake_hsr,
# ros_start_bridge, ros_start_proc inside the namespace, as below.
set -u
source "$(dirname "$0")/ros_stack.sh"
ros_test_enter "$0" "$@"
for b in coco_ros1_bridge coco_fake_hsr coco_hsr_lcm_client; do
  if [[ ! -x "$COCO_BUILD_DIR/bin/$b" ]]; then
    echo "missing $COCO_BUILD_DIR/bin/$b: ninja -C $COCO_BUILD_DIR $b (needs sim and ros1_bridge)"
    exit 1
  fi
done
ros_stack_init "$COCO_BUILD_DIR/ros_test/hsr_bridge"
LOG="$ROS_STACK_DIR"
SCENARIO=config/scenarios/hsr_apartment.yaml
CLIENT="$COCO_BUILD_DIR/bin/coco_hsr_lcm_client"
FAILS=0
# config/hsr.yaml with faster arm/gripper motions (only timings differ: test run time).
export HSR_CONFIG="$LOG/hsr_test.yaml"
cat >"$HSR_CONFIG" <<'EOF'
arm: {move_time_s: 0.5}
gripper: {move_time_s: 0.3}
bridge: {pick_place_settle_s: 0.1}
EOF
# The same with the pose from tf and every waypoint sent as a goal (phase 2).
HSR_TF_CONFIG="$LOG/hsr_tf.yaml"
cat "$HSR_CONFIG" >"$HSR_TF_CONFIG"
cat >>"$HSR_TF_CONFIG" <<'EOF'
frames: {pose_source: tf}
navigation: {send_intermediate_waypoints: true}
EOF

check() {  # check DESCRIPTION COMMAND...
  local what="$1"
  shift
  if "$@"; then
    echo "ok   $what"
  else
    echo "FAIL $what"
    FAILS=$((FAILS + 1))
  fi
}
# client NAME ARGS...: runs the LCM client, output in $LOG/NAME.out, returns its exit code.
client() {
  local name="$1"
  shift
  "$CLIENT" "$@" >"$LOG/$name.out" 2>&1
  local rc=$?
  sed "s/^/    [$name] /" "$LOG/$name.out"
  return $rc
}
has() { grep -qE "$2" "$LOG/$1.out"; }
# line_near PREFIX NAME KEY=VALUE...: the last line of $LOG/NAME.out starting with PREFIX has
# each numeric KEY within 0.05 of VALUE.
line_near() {
  local prefix="$1" file="$LOG/$2.out"
  shift 2
  local line kv key want got
  line=$(grep "^$prefix " "$file" | tail -n 1)
  for kv in "$@"; do
    key=${kv%%=*}
    want=${kv#*=}
    got=$(sed -nE "s/.* $key=([-0-9.]+).*/\1/p" <<<" $line")
    awk -v a="$got" -v b="$want" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(a != "" && d < 0.05) }' || {
      echo "    $key=$got, expected $want"
      return 1
    }
  done
}
near() { line_near state "$@"; }
obs_near() { line_near observation "$@"; }

# 1. No master yet.
ros_start_bridge --layout "$SCENARIO"
check "bridge says the master is unreachable" \
  wait_log "$LOG/bridge.log" "ROS master at http://127.0.0.1:11311 unreachable, retrying every 2 s" 15
check "COCO_WORLD without ROS" client world wait-world --timeout 10
check "world is the scenario's known layout" has world "name=hsr_apartment rooms=2 surfaces=3 classes=5"
check "command rejected while the master is down" \
  client rejected move-head --id 100 --pan 0 --tilt 0 --expect rejected --timeout 10
check "rejection names the master" has rejected "reason=ROS master at http://127.0.0.1:11311 unreachable"

# 2. roscore + fake HSR.
ros_start_roscore || exit 1
ros_start_fake_hsr "$SCENARIO" || exit 1
check "bridge connects once the master is up" wait_log "$LOG/bridge.log" "connected to ROS master" 15
check "robot state from /global_pose" client state0 wait-state --timeout 10
check "start pose = scenario robot_start" near state0 x=1.0 y=1.0 yaw=0.0

# 3. move_base through the doorway to the kitchen (the goal is the final waypoint).
check "move_base succeeded" client move1 move-base --id 1 --via 5,2,0 --to 6,2,0 --timeout 30
check "move_base status kind 1" has move1 "status id=1 kind=1 outcome=succeeded"
check "fake got the final waypoint" grep -q "move_base goal accepted: (6.00, 2.00, 0.00)" "$LOG/fake_hsr.log"
check "state at the goal" near move1 x=6.0 y=2.0 yaw=0.0
check "post-action state published before the status" line_near state_before_status move1 x=6.0 y=2.0

# 4. move_head, observed on the ROS topic.
rostopic echo -n 1 /hsrb/head_trajectory_controller/command >"$LOG/head_echo.out" 2>&1 &
ECHO_PID=$!
n=0
until rostopic info /hsrb/head_trajectory_controller/command 2>/dev/null |
  sed -n '/Subscribers:/,$p' | grep -q rostopic; do
  sleep 0.2
  n=$((n + 1))
  ((n < 75)) || break
done
check "move_head succeeded" client head move-head --id 2 --pan 0.3 --tilt -0.4 --timeout 20
wait "$ECHO_PID"
sed 's/^/    [rostopic] /' "$LOG/head_echo.out" | head -n 30
check "rostopic echo shows the head joints" grep -q "head_pan_joint" "$LOG/head_echo.out"
check "rostopic echo shows the target" grep -qE "positions: \[0\.3, -0\.4\]" "$LOG/head_echo.out"
check "state has the head joints" near head pan=0.3 tilt=-0.4

# 5. detect from the doorway side: banana visible, apple hidden behind the boxes.
check "detect (near side) succeeded" client det1 detect --id 3 --aim 7.2,2.0,0.75 --surface table --timeout 20
check "observation of command 3" has det1 "^observation id=3 surface=table"
check "banana seen on the table" has det1 "detection class=banana id=banana .* surface=table"
check "apple hidden behind the boxes" bash -c "! grep -q 'class=apple' '$LOG/det1.out'"
check "camera = base + 0.05 m ahead at 1.0 m (torso down)" has det1 "camera=6\.050,2\.000,1\.000 "
# Aim at (7.2, 2.0, 0.75) from the camera (6.05, 2.0, 1.0): pan 0, tilt = -atan(0.25 / 1.15)
# = -0.214; the observation has the measured head at capture (within head.tolerance_rad).
check "camera looks at the table (measured head)" obs_near det1 yaw=0.0 pitch=-0.214

check "perception topic readable with rostopic (genpy messages)" bash -c \
  "PYTHONPATH='$COCO_BUILD_DIR/devel/lib/python3/dist-packages':\${PYTHONPATH:-} timeout 15 rostopic echo -n 1 /coco/detections >'$LOG/det_echo.out' 2>&1 && grep -q 'class_label: \"banana\"' '$LOG/det_echo.out'"

# 6. From the far side of the table the apple is visible, at its true position.
check "move to the far side" client move2 move-base --id 4 --to 8.4,2.0,3.14159 --timeout 30
check "detect (far side) succeeded" client det2 detect --id 5 --aim 7.2,2.0,0.75 --surface table --timeout 20
check "apple at its true position" has det2 "detection class=apple id=apple conf=0\.90 pos=7\.450,2\.000,0\.790 surface=table"
# A resent command (executor restart) gets the stored result again, as coco_sim does.
check "resent detect replays its result" client det2_again detect --id 5 --aim 7.2,2.0,0.75 --timeout 10
check "replayed observation" has det2_again "detection class=apple id=apple"
check "bridge did not act again" grep -q "command 5 was already executed: replaying" "$LOG/bridge.log"

# 6b. The head rises with the torso: a 1.35 m camera is arm_lift_joint = (1.35 - 1.0) / 0.5 =
# 0.7 through the arm controller; the state's height comes back from joint_states.
check "raise the head" client lift move-head --id 60 --pan 0 --tilt -0.3 --height 1.35 --timeout 20
check "lift commanded through the arm controller" grep -q "arm command arm_lift_joint=0.70" "$LOG/fake_hsr.log"
check "state has the raised head" near lift height=1.35
check "lower the head again" client lower move-head --id 61 --pan 0 --tilt -0.3 --height 1.0 --timeout 20
check "state has the head down" near lower height=1.0
check "a head above the lift's range is rejected" client lift_bad move-head --id 62 --height 1.6 --expect rejected --timeout 10
check "rejection names the range" has lift_bad "reason=head_height 1.60 m outside \[1.00, 1.35\]"

# 7. A goal outside every room: move_base aborts -> FAILED with the server's text.
check "move_base outside the map fails" client move3 move-base --id 6 --to 20,20,0 --expect failed --timeout 20
check "failure reason from move_base" has move3 "outcome=failed .*reason=move_base aborted: goal outside the map"

# 8. pick + place (pre-set arm poses, gripper).
check "pick succeeded" client pick pick --id 7 --object apple --surface table --timeout 30
check "holding the apple" has pick "held=apple"
check "held_object in the state before the status" has pick "^state_before_status .*held=apple$"
check "arm and gripper commanded" bash -c "grep -q 'arm command arm_lift_joint=0.25' '$LOG/fake_hsr.log' && grep -q 'gripper command hand_motor_joint=-0.1' '$LOG/fake_hsr.log'"
check "place succeeded" client place place --id 8 --object apple --surface table --timeout 30
check "gripper empty" bash -c "grep '^state ' '$LOG/place.out' | grep -q 'held=$'"
check "empty gripper in the state before the status" has place "^state_before_status .*held=$"

# 9. Shutdown cancels the active goal: a slow move (fake speed 2 m/s over ~8 m).
check "long move started" client move4 move-base --id 9 --to 1.0,1.0,0 --no-wait --timeout 10
check "goal sent" wait_log "$LOG/bridge.log" "command 9: move_base goal 1/1" 5
ros_stop_proc bridge
check "bridge exited cleanly" test "${ROS_STACK_RC[bridge]}" -eq 0
check "bridge cancelled its goal" grep -q "command 9: move_base goal cancelled" "$LOG/bridge.log"
check "fake saw the goal preempted" wait_log "$LOG/fake_hsr.log" "move_base goal preempted" 5

# 10. A second bridge: pose from tf (map -> base_footprint), intermediate waypoints as goals.
ros_start_proc bridge_tf "$COCO_BUILD_DIR/bin/coco_ros1_bridge" --hsr-config "$HSR_TF_CONFIG" \
  --layout "$SCENARIO"
check "tf bridge connects" wait_log "$LOG/bridge_tf.log" "connected to ROS master" 15
check "tf bridge reads the pose from tf" grep -q "pose tf 'map->base_footprint'" "$LOG/bridge_tf.log"
check "robot state from tf" client state_tf wait-state --timeout 10
check "move_base with waypoints" client move5 move-base --id 10 --via 6,2,3.14159 --to 4,1,0 --timeout 30
check "fake got the waypoint, then the goal" bash -c "grep -A100 'goal accepted: (6.00, 2.00, 3.14)' '$LOG/fake_hsr.log' | grep -q 'goal accepted: (4.00, 1.00, 0.00)'"
check "state (from tf) at the goal" near move5 x=4.0 y=1.0 yaw=0.0

# 11. A new command preempts the running one.
"$CLIENT" move-base --id 11 --to 6,2,0 --expect preempted --timeout 20 >"$LOG/move6.out" 2>&1 &
MOVE6=$!
check "slow goal sent" wait_log "$LOG/bridge_tf.log" "command 11: move_base goal 1/1" 10
check "move_head during the move" client head2 move-head --id 12 --pan 0 --tilt 0 --timeout 20
wait "$MOVE6"
MOVE6_RC=$?
sed "s/^/    [move6] /" "$LOG/move6.out"
check "first command preempted" test "$MOVE6_RC" -eq 0
check "preemption reason" has move6 "outcome=preempted .*reason=superseded by command 12"

# 12. The master is restarted (with the robot's nodes): the bridge registers again by itself.
ros_stop_proc fake_hsr
ros_stop_proc roscore
check "bridge notices the master is gone" \
  wait_log "$LOG/bridge_tf.log" "ROS master at http://127.0.0.1:11311 unreachable" 10
ros_start_roscore || exit 1
ros_start_fake_hsr "$SCENARIO" || exit 1
check "bridge re-registers with the new master" \
  wait_log "$LOG/bridge_tf.log" "was restarted .*: re-registering" 15
check "robot state after the restart" client state_restart wait-state --timeout 15
check "start pose again (new fake)" near state_restart x=1.0 y=1.0
check "move_head after the restart" client head3 move-head --id 13 --pan -0.2 --tilt 0.1 --timeout 20

# 13. A head controller that is not running (nobody subscribes): rejected, not silently lost.
ros_stop_proc bridge_tf
cat "$HSR_CONFIG" >"$LOG/hsr_nosub.yaml"
cat >>"$LOG/hsr_nosub.yaml" <<'EOF'
head: {topic: /nobody/head/command}
EOF
sed -i 's/^bridge: {pick_place_settle_s: 0.1}$/bridge: {pick_place_settle_s: 0.1, subscriber_wait_s: 1.0}/' \
  "$LOG/hsr_nosub.yaml"
ros_start_proc bridge_nosub "$COCO_BUILD_DIR/bin/coco_ros1_bridge" --hsr-config "$LOG/hsr_nosub.yaml" \
  --layout "$SCENARIO"
check "third bridge connects" wait_log "$LOG/bridge_nosub.log" "connected to ROS master" 15
check "move_head without a controller is rejected" \
  client head4 move-head --id 14 --pan 0.1 --tilt 0 --expect rejected --timeout 20
check "rejection names the topic" has head4 "reason=no subscriber on /nobody/head/command after 1.00 s"
check "head beyond its joint limits is rejected" \
  client head5 move-head --id 15 --pan 5.0 --tilt 0 --expect rejected --timeout 20
check "rejection names the limits" has head5 "reason=head \(5\.000, 0\.000\) outside limits pan \[-3\.84, 1\.75\]"

echo "logs in $LOG"
if ((FAILS > 0)); then
  echo "hsr_bridge_test: $FAILS check(s) failed"
  exit 1
fi
echo "hsr_bridge_test: all checks passed"
exit 0
