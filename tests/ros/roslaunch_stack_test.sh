#!/bin/bash
# ros (hsr_roslaunch): hsr_stack's checks with the ROS side started by roslaunch. In one
# private network namespace: a real roscore; `roslaunch coco_ros1_bridge fake_hsr.launch` from
# the catkin workspace hsr_catkin built against the installed runtime (fixture ros_catkin_ws),
# with the head command topic remapped through its arg; the LCM side from
# config/launch/hsr_lcm.yaml under coco-launch. Checks: roslaunch starts the three nodes from
# the workspace's devel/ with the installed config; the HSR apartment task completes over the
# bridge; `rostopic echo` of the remapped head topic shows the bridge's head commands (so the
# fake HSR and the bridge both took the remap); SIGTERM to roslaunch stops every node.
#
#   COCO_BUILD_DIR=build tests/ros/roslaunch_stack_test.sh     # after catkin_package_test.sh
set -u
source "$(dirname "$0")/ros_stack.sh"
ros_test_enter "$0" "$@"
WS="$COCO_BUILD_DIR/ros_test/catkin/ws"
if [[ ! -f "$WS/devel/setup.bash" ]]; then
  echo "FAIL no catkin workspace at $WS (run tests/ros/catkin_package_test.sh first)"; exit 1
fi
unset CMAKE_PREFIX_PATH ROS_PACKAGE_PATH PYTHONPATH COCO_DATA_DIR
ros_stack_init "$COCO_BUILD_DIR/ros_test/hsr_roslaunch"
LOG="$ROS_STACK_DIR"
set +u  # catkin's setup scripts read unset variables
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -u
DATA="${COCO_DATA_DIR:-}"  # the installed runtime's share/coco, from the package's env hook
HEAD_TOPIC=/coco_test/head_command
FAILS=0
check() {
  local what="$1"
  shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; FAILS=$((FAILS + 1)); fi
}

ros_start_roscore || exit 1
ros_start_proc roslaunch roslaunch coco_ros1_bridge fake_hsr.launch head_topic:=$HEAD_TOPIC
check "fake HSR serving" wait_log "$LOG/roslaunch.log" "fake HSR .* serving" 30
check "bridge connected to the master" wait_log "$LOG/roslaunch.log" "connected to ROS master" 30
check "boxes adapter up" wait_log "$LOG/roslaunch.log" "process\[coco_boxes_to_detections-[0-9]+\]: started" 10
nodes="$(rosnode list 2>/dev/null | sort | tr '\n' ' ')"
check "rosnode list: $nodes" bash -c "[[ '$nodes' == *'/coco_boxes_to_detections /coco_fake_hsr /coco_ros1_bridge '* ]]"
# node_pids NAME: pids of node NAME (any binary called NAME) in this network namespace.
node_pids() {
  local p
  for p in $(pgrep -f -- "/$1( |\$)"); do
    [[ "$(readlink /proc/$p/ns/net)" == "$(readlink /proc/$$/ns/net)" ]] && echo "$p"
  done
}
for n in coco_ros1_bridge coco_fake_hsr coco_boxes_to_detections; do
  pid="$(node_pids "$n" | head -n 1)"
  exe="$(readlink "/proc/${pid:-0}/exe" 2>/dev/null)"
  check "$n runs from the workspace ($exe)" test "$exe" == "$WS/devel/lib/coco_ros1_bridge/$n"
done
bridge_pid="$(node_pids coco_ros1_bridge | head -n 1)"
check "with the installed config ($DATA)" bash -c "[[ '$DATA' == */share/coco ]] && \
  tr '\\0' ' ' </proc/${bridge_pid:-0}/cmdline | grep -q -- '--hsr-config $DATA/config/hsr.yaml'"
ros_start_proc head_echo rostopic echo $HEAD_TOPIC

export COCO_STATE="$LOG/state" COCO_ARTIFACTS="$LOG/artifacts" COCO_LCM_LOG="$LOG/run.lcmlog"
export COCO_SCENARIO=config/scenarios/hsr_apartment.yaml COCO_METHOD="${1:-mcqa_comodel}"
mkdir -p "$COCO_STATE"
# Already inside the namespace: coco-launch runs without --isolated here.
scripts/coco-launch config/launch/hsr_lcm.yaml --build-dir "$COCO_BUILD_DIR" >"$LOG/launch.log" 2>&1
code=$?
line="$(grep -oE 'episode: success=[0-9]+ replans=[0-9]+ detects=[0-9]+ planning_s=[0-9.]+ execution_s=[0-9.]+' "$LOG/launch.log" | tail -n 1)"
echo "     coco-launch exit $code; ${line:-no episode line}"
if [[ "$code" == 0 && "$line" == *"success=1"* ]]; then
  echo "ok   the HSR apartment task completed over the roslaunch'd bridge"
else
  echo "FAIL the HSR apartment task did not complete"; tail -n 40 "$LOG/launch.log"
  tail -n 40 "$LOG/roslaunch.log"; FAILS=$((FAILS + 1))
fi
sleep 0.5
if grep -q "head_pan_joint" "$LOG/head_echo.log" && grep -q "positions" "$LOG/head_echo.log"; then
  echo "ok   rostopic echo $HEAD_TOPIC saw $(grep -c 'positions' "$LOG/head_echo.log") head command(s)"
else
  echo "FAIL rostopic echo of $HEAD_TOPIC showed nothing"; FAILS=$((FAILS + 1))
fi
check "nothing on the stock head topic" bash -c \
  "! rostopic list 2>/dev/null | grep -qx /hsrb/head_trajectory_controller/command"

# roslaunch stops its nodes on SIGTERM (ros_stack_stop then checks roscore's processes).
ros_stop_proc head_echo
ros_stop_proc roslaunch
check "roslaunch exited 0 on SIGTERM (rc ${ROS_STACK_RC[roslaunch]:-?})" test "${ROS_STACK_RC[roslaunch]:-1}" == 0
left=""
for n in coco_ros1_bridge coco_fake_hsr coco_boxes_to_detections; do
  for p in $(node_pids "$n"); do left+=" $n($p)"; done
done
check "no node left after roslaunch${left:+:$left}" test -z "$left"
[[ $FAILS == 0 ]] && echo "PASS" || echo "FAILED ($FAILS)"
exit $((FAILS > 0))
