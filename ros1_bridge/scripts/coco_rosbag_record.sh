#!/bin/bash
# Records the ROS topics of coco_ros1_bridge and coco_boxes_to_detections with rosbag: the
# optional `rosbag` process of config/launch/hsr.yaml (docs/hsr.md, "Recording and replaying").
#
#   COCO_ROSBAG=build/state/hsr/run.bag [COCO_ROSBAG_IMAGES=1] \
#       ros1_bridge/scripts/coco_rosbag_record.sh [--build-dir build] [--hsr-config config/hsr.yaml]
#
# COCO_ROSBAG unset or empty: recording is off and the script exits 0 at once. The topic list
# comes from the same config/hsr.yaml the bridge reads (coco_boxes_to_detections --list-topics):
# tf, pose, joint states, head/arm/gripper commands, move_base's action topics, the detections
# and the detector's boxes; COCO_ROSBAG_IMAGES=1 adds the depth image and its camera_info
# (about 18 MB/s). Stop it with SIGINT or SIGTERM to this script, or SIGINT to its process group
# (not SIGTERM to the group: the recorder would die without closing the bag): the bag is then
# FILE.bag, not FILE.bag.active. rosbag's own messages go to stderr; stdout stays empty.
set -u
build="${COCO_BUILD_DIR:-build}"
hsr=config/hsr.yaml
while (($#)); do
  case "$1" in
    --build-dir) build="$2"; shift 2 ;;
    --hsr-config) hsr="$2"; shift 2 ;;
    *) echo "coco_rosbag_record: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
if [[ -z "${COCO_ROSBAG:-}" ]]; then
  echo "coco_rosbag_record: off (set COCO_ROSBAG=FILE.bag to record the bridge's ROS topics)" >&2
  exit 0
fi
images=()
[[ "${COCO_ROSBAG_IMAGES:-0}" == 1 ]] && images=(--with-images)
if ! topics_text="$("$build/bin/coco_boxes_to_detections" --hsr-config "$hsr" --list-topics \
    "${images[@]}")"; then
  echo "coco_rosbag_record: cannot list the topics (is $build/bin/coco_boxes_to_detections built?)" >&2
  exit 1
fi
mapfile -t topics <<<"$topics_text"
# rosbag's recorder itself, found as `rosbag record` finds it. Not through the `rosbag` Python
# wrapper: on SIGTERM the wrapper SIGTERMs the recorder, which then dies without closing the
# bag (the bag stays FILE.bag.active). The recorder closes the bag on SIGINT, so SIGINT and
# SIGTERM to this script both become a SIGINT to it.
if ! record="$(/usr/bin/python3 -c "import roslib.packages as p; print(p.find_node('rosbag', 'record')[0])" 2>/dev/null)"; then
  echo "coco_rosbag_record: rosbag's recorder not found (Debian package python3-rosbag)" >&2
  exit 1
fi
mkdir -p "$(dirname "$COCO_ROSBAG")"
echo "coco_rosbag_record: recording ${#topics[@]} topics to $COCO_ROSBAG: ${topics[*]}" >&2
"$record" --output-name "$COCO_ROSBAG" "${topics[@]}" 1>&2 &
child=$!
trap 'kill -INT "$child" 2>/dev/null' INT TERM
rc=0
while :; do
  wait "$child"
  rc=$?
  kill -0 "$child" 2>/dev/null || break
done
echo "coco_rosbag_record: recorder exited with $rc" >&2
exit "$rc"
