#!/bin/bash
# ros (hsr_catkin): ros1_bridge as catkin packages in a fresh catkin workspace, built with
# catkin_make against an installed runtime (docs/hsr.md, "Build"). Checks:
#   1. `cmake --install` of the build tree into a fresh prefix (the runtime, find_package(coco));
#   2. a fresh workspace whose src/ links the three packages (coco_ros1_bridge = ros1_bridge/,
#      coco_ros_msgs, darknet_ros_msgs) builds with catkin_make, -Werror, ROS found only through
#      catkin and the runtime only through CMAKE_PREFIX_PATH=<prefix>;
#   3. the nodes link the installed libraries, not the build tree's;
#   4. genmsg made the messages: C++ headers and Python modules in devel/, and their md5sums
#      equal the top-level build's (one set of messages);
#   5. `source devel/setup.bash` finds the package, and the env hook sets COCO_DATA_DIR to the
#      prefix's share/coco;
#   6. roslaunch resolves both launch files (nodes, binaries from devel/, the installed config,
#      a topic arg becomes a remap); fake_hsr.launch repeats hsr.launch's topic defaults;
#   7. `catkin_make install` gives an install space with the nodes and the launch files;
#   8. no hard-coded gencpp / std_msgs paths in ros1_bridge/.
# The workspace stays for hsr_roslaunch (ctest fixture ros_catkin_ws):
#   $COCO_BUILD_DIR/ros_test/catkin/ws. Its path is fixed so that ccache hits on a rerun.
#
#   COCO_BUILD_DIR=build tests/ros/catkin_package_test.sh
#   COCO_RUNTIME_PREFIX=/opt/coco COCO_BUILD_DIR=build tests/ros/catkin_package_test.sh  # an
#       already installed runtime instead of step 1 (the build dir still gives the md5 check)
set -u
cd "${COCO_SOURCE_DIR:-$(dirname "$0")/../..}" || exit 1
SRC="$(pwd)"
: "${COCO_BUILD_DIR:=build}"
COCO_BUILD_DIR="$(cd "$COCO_BUILD_DIR" && pwd)" || exit 1
WORK="$COCO_BUILD_DIR/ros_test/catkin"
PREFIX="$WORK/prefix"
WS="$WORK/ws"
rm -rf "$WORK"
mkdir -p "$WORK" "$WS/src"
FAILS=0
check() {
  local what="$1"
  shift
  if "$@"; then echo "ok   $what"; else echo "FAIL $what"; FAILS=$((FAILS + 1)); fi
}
finish() {
  [[ $FAILS == 0 ]] && echo "PASS" || echo "FAILED ($FAILS)"
  exit $((FAILS > 0))
}
# A clean ROS environment: nothing from a sourced workspace.
unset CMAKE_PREFIX_PATH ROS_PACKAGE_PATH ROS_ROOT ROS_DISTRO PYTHONPATH COCO_DATA_DIR \
      LD_LIBRARY_PATH PKG_CONFIG_PATH ROS_ETC_DIR ROSLISP_PACKAGE_DIRECTORIES

# 1. The runtime, installed.
if [[ -n "${COCO_RUNTIME_PREFIX:-}" ]]; then
  PREFIX="$(cd "$COCO_RUNTIME_PREFIX" && pwd)" || exit 1
  echo "     (runtime: $PREFIX, installed before)"
else
  t0=$SECONDS
  if ! cmake --install "$COCO_BUILD_DIR" --prefix "$PREFIX" >"$WORK/install.log" 2>&1; then
    echo "FAIL cmake --install"; tail -n 20 "$WORK/install.log"; exit 1
  fi
  echo "     (install: $((SECONDS - t0)) s)"
fi
check "runtime installed with its CMake package" test -f "$PREFIX/lib/cmake/coco/cocoConfig.cmake"

# 2. A fresh workspace: the packages linked in, as a user would on the robot's PC.
ln -s "$SRC/ros1_bridge" "$WS/src/coco_ros1_bridge"
ln -s "$SRC/ros1_bridge/msg/coco_ros_msgs" "$WS/src/coco_ros_msgs"
ln -s "$SRC/ros1_bridge/msg/darknet_ros_msgs" "$WS/src/darknet_ros_msgs"
# catkin's Python is catkin_make's own interpreter (a pyenv python3 on PATH lacks catkin_pkg).
CATKIN_PY="$(head -n 1 "$(command -v catkin_make)" | sed -E 's/^#! *//; s/ .*//')"
[[ "$CATKIN_PY" == */env ]] && CATKIN_PY="$(command -v python3)"
launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
# No build type (-O0, no -g) keeps the test short: catkin_make took 196 s here against 830 s
# with RelWithDebInfo (2 loaded cores); the runtime's libraries from the prefix are optimised.
t0=$SECONDS
catkin_make -C "$WS" -j2 -DCMAKE_PREFIX_PATH="$PREFIX" -DPYTHON_EXECUTABLE="$CATKIN_PY" \
  -DCMAKE_BUILD_TYPE= -DCOCO_WERROR=ON "${launcher[@]}" >"$WORK/catkin_make.log" 2>&1
rc=$?
echo "     (catkin_make: $((SECONDS - t0)) s)"
if [[ $rc != 0 ]]; then
  echo "FAIL catkin_make exit $rc"; grep -E "error|Error" "$WORK/catkin_make.log" | head -n 20
  tail -n 30 "$WORK/catkin_make.log"; exit 1
fi
check "catkin_make built the workspace" true
BIN="$WS/devel/lib/coco_ros1_bridge"
for b in coco_ros1_bridge coco_fake_hsr coco_boxes_to_detections coco_hsr_lcm_client coco_boxes_scene; do
  check "node $b in devel/lib/coco_ros1_bridge" test -x "$BIN/$b"
done
check "catkin ordered the message packages first" bash -c \
  "grep -n '~~  - ' '$WORK/catkin_make.log' | grep -A2 coco_ros_msgs | grep -q coco_ros1_bridge"

# 3. Linked against the installed runtime.
link="$WS/build/coco_ros1_bridge/CMakeFiles/coco_ros1_bridge.dir/link.txt"
check "the bridge links the prefix's libcoco_transport.a" grep -q "$PREFIX/lib/libcoco_transport.a" "$link"
check "nothing from the build tree is linked" bash -c "! grep -q '$COCO_BUILD_DIR/lib' '$link'"
check "coco found in the prefix" grep -q "coco_DIR:PATH=$PREFIX/lib/cmake/coco" "$WS/build/CMakeCache.txt"

# 4. Messages through genmsg.
for h in coco_ros_msgs/Detection coco_ros_msgs/DetectionArray darknet_ros_msgs/BoundingBoxes; do
  check "header $h.h generated" test -f "$WS/devel/include/$h.h"
done
md5_of() {  # md5_of HEADER TYPE
  grep -A5 "struct MD5Sum< ::${2/\//::}_<ContainerAllocator> >" "$1" | grep -oE '"[0-9a-f]{32}"' | tr -d '"'
}
for t in coco_ros_msgs/DetectionArray darknet_ros_msgs/BoundingBoxes; do
  a="$(md5_of "$WS/devel/include/$t.h" "$t")"
  b="$(md5_of "$COCO_BUILD_DIR/devel/include/$t.h" "$t")"
  check "$t md5 $a is the top-level build's" test -n "$a" -a "$a" == "$b"
done
check "Python modules generated" test -f "$WS/devel/lib/python3/dist-packages/coco_ros_msgs/msg/_DetectionArray.py"

# 5. The workspace's environment.
set +u  # catkin's setup scripts read unset variables
# shellcheck disable=SC1091
source "$WS/devel/setup.bash"
set -u
check "rospack finds coco_ros1_bridge in src/" bash -c \
  "[[ \"\$(rospack find coco_ros1_bridge)\" == '$WS/src/coco_ros1_bridge' ]]"
check "env hook: COCO_DATA_DIR=$PREFIX/share/coco" test "${COCO_DATA_DIR:-}" == "$PREFIX/share/coco"
check "rosmsg knows coco_ros_msgs/DetectionArray" bash -c \
  "rosmsg show coco_ros_msgs/DetectionArray | grep -q 'coco_ros_msgs/Detection\[\] detections'"
check "python imports the messages" "$CATKIN_PY" -c "import coco_ros_msgs.msg, darknet_ros_msgs.msg"

# 6. The launch files, resolved by roslaunch (no master needed).
nodes="$(roslaunch --nodes coco_ros1_bridge hsr.launch 2>&1 | sort | tr '\n' ' ')"
check "hsr.launch: bridge and boxes adapter ($nodes)" test "$nodes" == "/coco_boxes_to_detections /coco_ros1_bridge "
nodes="$(roslaunch --nodes coco_ros1_bridge fake_hsr.launch 2>&1 | sort | tr '\n' ' ')"
check "fake_hsr.launch: + the fake HSR ($nodes)" test "$nodes" == "/coco_boxes_to_detections /coco_fake_hsr /coco_ros1_bridge "
args="$(roslaunch --args /coco_ros1_bridge coco_ros1_bridge hsr.launch head_topic:=/elsewhere/head 2>&1)"
echo "     $args"
check "the bridge runs from devel/" grep -q "^$BIN/coco_ros1_bridge " <<<"$args"
check "with the installed config" grep -q -- "--hsr-config $PREFIX/share/coco/config/hsr.yaml" <<<"$args"
check "head_topic:= remaps the head command" grep -q "/hsrb/head_trajectory_controller/command:=/elsewhere/head" <<<"$args"
check "move_base_action:= remaps the action's topics" bash -c "roslaunch --args /coco_ros1_bridge \
  coco_ros1_bridge hsr.launch move_base_action:=/nav 2>&1 | grep -q '/move_base/move/goal:=/nav/goal'"
check "boxes:=false leaves out the adapter" bash -c "[[ \"\$(roslaunch --nodes coco_ros1_bridge \
  hsr.launch boxes:=false 2>&1)\" == /coco_ros1_bridge ]]"
check "fake_hsr.launch repeats hsr.launch's topic defaults" "$CATKIN_PY" - \
  "$SRC/ros1_bridge/launch/hsr.launch" "$SRC/ros1_bridge/launch/fake_hsr.launch" <<'PY'
import sys, xml.etree.ElementTree as ET
def topic_args(path):
    return {a.get("name"): a.get("default") for a in ET.parse(path).getroot().iter("arg")
            if a.get("name").endswith(("_topic", "_action"))}
hsr, fake = (topic_args(p) for p in sys.argv[1:3])
if hsr != fake or len(hsr) < 10:
    print("     hsr.launch", hsr, "\n     fake_hsr.launch", fake)
    sys.exit(1)
PY

# 7. The install space.
if catkin_make -C "$WS" install -j2 >"$WORK/catkin_install.log" 2>&1; then
  check "install: nodes in lib/coco_ros1_bridge" test -x "$WS/install/lib/coco_ros1_bridge/coco_ros1_bridge" \
    -a -x "$WS/install/lib/coco_ros1_bridge/coco_fake_hsr" -a -x "$WS/install/lib/coco_ros1_bridge/coco_boxes_to_detections"
  check "install: launch files" test -f "$WS/install/share/coco_ros1_bridge/launch/fake_hsr.launch"
  check "install: message headers" test -f "$WS/install/include/coco_ros_msgs/DetectionArray.h"
  check "install: test tools stay out" test ! -e "$WS/install/lib/coco_ros1_bridge/coco_hsr_lcm_client"
else
  echo "FAIL catkin_make install"; tail -n 20 "$WORK/catkin_install.log"; FAILS=$((FAILS + 1))
fi

# 8. System paths.
check "no hard-coded gencpp / std_msgs paths in ros1_bridge/" bash -c \
  "! grep -rn '/usr/lib/gencpp\|/usr/share/std_msgs' '$SRC/ros1_bridge'"
finish
