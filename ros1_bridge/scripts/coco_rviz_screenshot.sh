#!/bin/bash
# Screenshots of rviz (config/rviz/coco.rviz) with the fake HSR mid-task, headless (docs/hsr.md,
# "RViz"): roscore, the fake HSR, coco_rviz, Xvfb, rviz and the stack of config/launch/hsr.yaml
# in one private network namespace; one screenshot of the virtual screen per second until the
# task ends, as OUT_DIR/fNNN.png (NNN = seconds since the task was started).
#
#   ros1_bridge/scripts/coco_rviz_screenshot.sh [--build-dir build] [--out-dir DIR]
#
# Needs rviz, xvfb, imagemagick (not in scripts/apt-packages.txt: apt-get install rviz).
set -u
if [[ -z "${COCO_IN_NETNS:-}" ]]; then
  exec unshare -n bash -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo &&
    COCO_IN_NETNS=1 exec "$0" "$@"' "$0" "$@"
fi
cd "$(dirname "$0")/../.." || exit 1
BUILD=build
OUT=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) BUILD="$2"; shift 2 ;;
    --out-dir) OUT="$2"; shift 2 ;;
    *) echo "usage: $0 [--build-dir DIR] [--out-dir DIR]" >&2; exit 2 ;;
  esac
done
export COCO_BUILD_DIR="$(cd "$BUILD" && pwd)" || exit 1
: "${OUT:=$COCO_BUILD_DIR/artifacts/rviz_screenshots}"
for tool in rviz Xvfb import; do
  command -v "$tool" >/dev/null || { echo "$0: $tool not found (apt-get install rviz xvfb imagemagick)" >&2; exit 1; }
done
source tests/ros/ros_stack.sh
ros_stack_init "$COCO_BUILD_DIR/ros_test/rviz_screenshot"
LOG="$ROS_STACK_DIR"
SCENARIO=config/scenarios/hsr_apartment.yaml
rm -rf "$OUT" && mkdir -p "$OUT"
ros_start_roscore || exit 1
ros_start_fake_hsr "$SCENARIO" || exit 1
ros_start_proc coco_rviz "$COCO_BUILD_DIR/bin/coco_rviz" --hsr-config config/hsr.yaml --config config/coco.yaml
ros_start_proc xvfb Xvfb :99 -screen 0 1280x800x24 +extension GLX -nolisten tcp
sleep 1
export DISPLAY=:99 LIBGL_ALWAYS_SOFTWARE=1  # Mesa's llvmpipe
ros_start_proc rviz rviz -d config/rviz/coco.rviz
wait_log "$LOG/rviz.log" "compiled against OGRE" 30 || exit 1
sleep 6  # the window, the displays and the latched layout
export COCO_STATE="$LOG/state" COCO_ARTIFACTS="$LOG/artifacts" COCO_LCM_LOG="$LOG/run.lcmlog"
export COCO_SCENARIO="$SCENARIO" COCO_METHOD=mcqa_comodel
mkdir -p "$COCO_STATE"
scripts/coco-launch config/launch/hsr.yaml --build-dir "$COCO_BUILD_DIR" >"$LOG/launch.log" 2>&1 &
LAUNCH=$!
i=0
while kill -0 "$LAUNCH" 2>/dev/null && ((i < 300)); do
  import -window root "$OUT/f$(printf %03d $i).png" 2>/dev/null
  i=$((i + 1))
  sleep 1
done
wait "$LAUNCH"
echo "$i screenshots in $OUT; the run's log: $LOG/launch.log"
