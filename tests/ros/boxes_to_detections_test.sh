#!/bin/bash
# ros (hsr_boxes): coco_boxes_to_detections on a real roscore, fed a synthetic RGB-D scene the
# way the HSR's head camera and darknet_ros would (coco_boxes_scene, ros1_bridge/boxes/test/).
# Runs itself inside a private network namespace so ROS stays on loopback.
#
#   COCO_BUILD_DIR=build tests/ros/boxes_to_detections_test.sh      (from the repository root)
#
# Checks, in order:
#   1. the node comes up and subscribes to the HSR / darknet_ros topics;
#   2. good (16UC1 depth in mm) and good_float (32FC1 in m): every frame gives one DetectionArray,
#      stamped with the depth image's capture time, in the map frame, with one apple within 2 cm
#      of the known point (the tool prints the 3-D error), through a rotated tf and a loose box;
#   3. bad input, each dropped with a log line naming it, the rest of the frame still published:
#      no depth (0 mm), NaN depth, a box outside the image (dropped) and one partly outside
#      (clipped, kept), an unknown class (counted in the stats line), a NaN probability,
#      camera_info of another size, an unsupported encoding, no tf for the camera frame, a
#      stale tf (extrapolation), and empty frames (no boxes; ObjectCount 0) -> empty arrays;
#   4. the node is still running, answers a good scene again, and its stats line has the
#      counts (unknown classes: sports ball=N);
#   5. SIGTERM stops the node with exit 0 and a final stats line;
#   6. rosbag: without COCO_ROSBAG the recorder is off; the `rosbag` entry of
#      config/launch/hsr.yaml, run by coco-launch with the node and a good scene as the
#      oneshot and COCO_ROSBAG_IMAGES=1, records a closed bag with the detector inputs and the
#      detections; replaying its inputs (docs/hsr.md) into a fresh node gives the detections
#      again, within 2 cm;
#   7. nothing is left running (trap).
set -u
source "$(dirname "$0")/ros_stack.sh"
ros_test_enter "$0" "$@"
for b in coco_boxes_to_detections coco_boxes_scene; do
  if [[ ! -x "$COCO_BUILD_DIR/bin/$b" ]]; then
    echo "missing $COCO_BUILD_DIR/bin/$b: ninja -C $COCO_BUILD_DIR $b"
    exit 1
  fi
done
ros_stack_init "$COCO_BUILD_DIR/ros_test/hsr_boxes"
LOG="$ROS_STACK_DIR"
NODE="$COCO_BUILD_DIR/bin/coco_boxes_to_detections"
SCENE="$COCO_BUILD_DIR/bin/coco_boxes_scene"
FAILS=0
FAILED=()  # the descriptions of the failed checks, repeated on the last line (CI shows the tail)
# config/hsr.yaml with a 1 s stats line and a short log throttle (test run time only).
HSR="$LOG/hsr_test.yaml"
cat >"$HSR" <<'EOF'
boxes: {stats_period_s: 1.0, log_throttle_s: 0.5}
EOF

check() {  # check DESCRIPTION COMMAND...
  local what="$1"
  shift
  if "$@"; then
    echo "ok   $what"
  else
    echo "FAIL $what"
    FAILS=$((FAILS + 1))
    FAILED+=("$what")
  fi
}
# scene CASE [flags]: runs the scene tool, output in $LOG/scene_CASE.out, returns its exit code.
scene() {
  local name="$1"
  shift
  local t0=$SECONDS
  "$SCENE" --case "$name" --hsr-config "$HSR" "$@" >"$LOG/scene_$name.out" 2>&1
  local rc=$?
  grep -E "^(scene|ObjectCount)|error_m" "$LOG/scene_$name.out" | head -n 3 | sed "s/^/    [$name] /"
  grep -E "^case " "$LOG/scene_$name.out" | sed "s/^/    [$name] /"
  echo "    [$name] $((SECONDS - t0)) s, exit $rc"
  return $rc
}
logged() { grep -qE "$1" "$LOG/boxes.log"; }
# subscribed TOPIC NODE_PATTERN [TIMEOUT_S]: waits until a node matching the pattern subscribes.
subscribed() {
  local deadline=$((SECONDS + ${3:-15}))
  until rostopic info "$1" 2>/dev/null | sed -n '/Subscribers:/,$p' | grep -qE "$2"; do
    ((SECONDS < deadline)) || return 1
    sleep 0.2
  done
}
alive() { kill -0 "${ROS_STACK_PIDS[1]}" 2>/dev/null; }

# 1. roscore + the node.
ros_start_roscore || exit 1
ros_start_proc boxes "$NODE" --hsr-config "$HSR"
check "node ready" wait_log "$LOG/boxes.log" "\] ready \(ROS master" 15
check "node names its topics" logged \
  "boxes '/darknet_ros/bounding_boxes' \+ depth '/hsrb/head_rgbd_sensor/depth_registered/image_rect_raw' \+ camera_info '/hsrb/head_rgbd_sensor/depth_registered/camera_info' -> '/coco/detections' in frame 'map'"

# 2. Good scenes.
check "good (16UC1 mm): apple within 2 cm every frame" scene good
check "good_float (32FC1 m): apple within 2 cm every frame" scene good_float

# 3. Bad input: each case's expectation is checked by the tool, the reason in the node's log.
check "no depth on the object: arrays without it" scene no_depth
check "  logged" logged "dropping box 'apple' \([0-9.]+ x [0-9.]+\): 0 of [0-9]+ central pixels have depth"
check "NaN depth on the object: arrays without it" scene nan_depth
check "boxes outside / partly outside the image" scene outside
check "  outside box dropped, logged" logged "dropping box 'banana' \(650\.\.700 x [0-9.]+\): outside the image"
check "  partly outside box clipped, logged" logged "box 'cup' \(0\.\.60 x [0-9]+\.\.479\) -> cup at map .* clipped to the image"
check "unknown class: only the apple" scene unknown_class
check "  logged once" logged "box 'sports ball' .*: class not in boxes.classes: dropped \(counted in the stats line\)"
check "NaN probability: dropped" scene bad_probability
check "  logged" logged "dropping box 'apple' .*: probability nan not in \[0,1\]"
check "camera_info of another size: no array" scene size_mismatch
check "  logged" logged "dropping depth frame on .*: depth image is 640x480 but its camera_info is 320x240"
check "rgb8 depth: no array" scene encoding
check "  logged" logged "depth image encoding 'rgb8' not supported"
check "no tf for the camera frame: no array" scene no_tf
check "  logged" logged "no tf map <- camera_nowhere at [0-9.]+ after waiting 0\.20 s"
check "stale tf: no array" scene stale_tf
check "  logged" logged "no tf map <- stale_camera at [0-9.]+ after waiting 0\.20 s: Lookup would require extrapolation"
check "empty frames and ObjectCount 0: empty arrays" scene empty

# 4. Still running, still right, counts visible.
check "node still running after the bad input" alive
check "good again after the bad input" scene good
sleep 1.5
check "stats line counts the unknown class" logged "stats: .* unknown classes: sports ball=[1-9][0-9]*"
check "stats line counts the drops" logged "stats: .*dropped: bad_depth_frame=[1-9].* no_depth=[1-9].* no_tf=[1-9].* outside_image=[1-9]"
check "stats line counts the ObjectCount arrays" logged "stats: .*, [1-9][0-9]* empty from ObjectCount"
grep "stats:" "$LOG/boxes.log" | tail -n 1 | sed 's/^/    /'

# 5.-6. rosbag record, as config/launch/hsr.yaml runs it: its `rosbag` entry under coco-launch, with
# this node and a good scene as the oneshot; then the inputs replayed into a fresh node.
ros_stop_proc boxes
check "node stopped with exit 0 on SIGTERM" test "${ROS_STACK_RC[boxes]}" -eq 0
check "final stats line" logged "stopped; [0-9]+ depth frames"
BAG="$LOG/run.bag"
check "recording is off without COCO_ROSBAG" bash -c \
  "ros1_bridge/scripts/coco_rosbag_record.sh --build-dir '$COCO_BUILD_DIR' --hsr-config '$HSR' 2>&1 | grep -q 'off (set COCO_ROSBAG'"
/usr/bin/python3 - "$LOG/launch_rosbag.yaml" "$NODE" "$SCENE" "$HSR" <<'PY'
import sys, yaml
out, node, scene, hsr = sys.argv[1:]
with open("config/launch/hsr.yaml") as f:
    launch = yaml.safe_load(f)
rosbag = [p for p in launch["processes"] if p["name"] == "rosbag"]
assert len(rosbag) == 1, "config/launch/hsr.yaml has no rosbag process"
rosbag[0]["command"] = rosbag[0]["command"].replace("${ROOT}/config/hsr.yaml", hsr)
doc = {"name": "hsr_rosbag_test", "processes": rosbag + [
    {"name": "boxes", "command": [node, "--hsr-config", hsr],
     "ready": {"log": "ready \\(ROS master", "timeout_s": 15}},
    # The recorder subscribes within about a second of a topic appearing.
    {"name": "scene", "command": ["/bin/sh", "-c",
                                  f"sleep 2 && exec {scene} --case good --frames 12 --hsr-config {hsr}"],
     "oneshot": True}]}
with open(out, "w") as f:
    yaml.safe_dump(doc, f)
PY
COCO_ROSBAG="$BAG" COCO_ROSBAG_IMAGES=1 scripts/coco-launch "$LOG/launch_rosbag.yaml" \
  --build-dir "$COCO_BUILD_DIR" >"$LOG/launch_rosbag.log" 2>&1
LAUNCH_RC=$?
grep -E "^(scene|rosbag)|case good|coco_rosbag_record" "$LOG/launch_rosbag.log" | grep -vE "detection class" |
  cut -c1-160 | sed 's/^/    [launch] /'
check "coco-launch with the rosbag entry: the good scene passed (exit $LAUNCH_RC)" test "$LAUNCH_RC" -eq 0
check "rosbag closed the bag on coco-launch's SIGINT" test -s "$BAG" -a ! -e "$BAG.active"
check "recorder exited 0" grep -q "coco_rosbag_record: recorder exited with 0" "$LOG/launch_rosbag.log"
rosbag info "$BAG" >"$LOG/rosbag_info.out" 2>&1
sed 's/^/    [rosbag info] /' "$LOG/rosbag_info.out" | grep -E "duration|messages|/" | head -n 12
for t in /coco/detections /darknet_ros/bounding_boxes /hsrb/head_rgbd_sensor/depth_registered/image_rect_raw \
  /hsrb/head_rgbd_sensor/depth_registered/camera_info /tf_static; do
  check "bag has $t" grep -qE "^ *(topics:)? *$t +[1-9][0-9]* msg" "$LOG/rosbag_info.out"
done
ros_start_proc boxes_replay "$NODE" --hsr-config "$HSR"
check "replay node ready" wait_log "$LOG/boxes_replay.log" "\] ready \(ROS master" 15
# The listener stops once it has 8 arrays and none came for 2 s (--quiet-s), at the latest after
# 60 s, instead of a fixed 7 s window a slow replay could outlast; rosbag play waits 3 s after
# advertising so the node's subscriptions are up before the first frame.
"$SCENE" --listen-s 60 --quiet-s 2 --min-arrays 8 --hsr-config "$HSR" >"$LOG/scene_replay.out" 2>&1 &
LISTEN=$!
sleep 1.5
rosbag play -q -d 3 "$BAG" --topics /darknet_ros/bounding_boxes /darknet_ros/found_object \
  /hsrb/head_rgbd_sensor/depth_registered/image_rect_raw \
  /hsrb/head_rgbd_sensor/depth_registered/camera_info /tf /tf_static >"$LOG/rosbag_play.out" 2>&1
echo "    [rosbag play] exit $?"
wait "$LISTEN"
REPLAY_RC=$?
grep -E "^case|error_m" "$LOG/scene_replay.out" | tail -n 2 | sed 's/^/    [replay] /'
check "replayed inputs give the detections again (within 2 cm)" test "$REPLAY_RC" -eq 0

echo "logs in $LOG"
if ((FAILS > 0)); then
  printf 'boxes_to_detections_test: %d check(s) failed:' "$FAILS"
  printf ' [%s]' "${FAILED[@]}"
  echo
  exit 1
fi
echo "boxes_to_detections_test: all checks passed"
exit 0
