# Shell functions that start a ROS 1 test stack: roscore, the fake HSR and the bridge, inside
# a private network namespace, so ROS and LCM traffic stays on loopback.
#
#   source "$(dirname "$0")/ros_stack.sh"
#   ros_test_enter "$0" "$@"                    # into the namespace, the source root, and an
#                                               # absolute COCO_BUILD_DIR
#   ros_stack_init "$COCO_BUILD_DIR/ros_test"   # env, log dir, trap that stops everything
#   ros_start_roscore                           # waits until the master answers
#   ros_start_fake_hsr config/scenarios/hsr_apartment.yaml
#   ros_start_bridge --layout config/scenarios/hsr_apartment.yaml
#   ros_start_proc NAME CMD...                  # anything else (e.g. more coco nodes)
#   wait_log FILE PATTERN [TIMEOUT_S]
#
# Every process started through these functions is stopped by ros_stack_stop (run by the
# trap on EXIT), and ros_stack_stop fails if one of them outlives SIGTERM + SIGKILL.

: "${COCO_BUILD_DIR:=build}"
: "${COCO_SOURCE_DIR:=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)}"
ROS_STACK_PIDS=()
ROS_STACK_NAMES=()

# ros_test_enter SCRIPT ARGS...: the start of every ros test. Runs SCRIPT again inside a
# private network namespace with loopback multicast (once: COCO_IN_NETNS), then goes to the
# source root and makes COCO_BUILD_DIR absolute (or fails naming it).
ros_test_enter() {
  local script="$1"
  shift
  if [[ -z "${COCO_IN_NETNS:-}" ]]; then
    exec unshare -n bash -c 'ip link set lo up && ip route add 224.0.0.0/4 dev lo &&
      COCO_IN_NETNS=1 exec "$0" "$@"' "$script" "$@"
  fi
  cd "$COCO_SOURCE_DIR" || exit 1
  local abs
  if ! abs="$(cd "$COCO_BUILD_DIR" 2>/dev/null && pwd)"; then
    echo "build directory '$COCO_BUILD_DIR' not found (set COCO_BUILD_DIR)"
    exit 1
  fi
  COCO_BUILD_DIR="$abs"
}

ros_stack_init() {
  ROS_STACK_DIR="$1"
  rm -rf "$ROS_STACK_DIR"
  mkdir -p "$ROS_STACK_DIR"
  export ROS_MASTER_URI=http://127.0.0.1:11311
  export ROS_IP=127.0.0.1
  export ROS_HOME="$COCO_BUILD_DIR/ros_home"
  export ROS_LOG_DIR="$ROS_STACK_DIR/ros_log"
  export LCM_DEFAULT_URL="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}"
  mkdir -p "$ROS_HOME"
  trap 'ros_stack_stop' EXIT
}

# ros_start_proc NAME CMD... : starts CMD in the background, logs to $ROS_STACK_DIR/NAME.log.
ros_start_proc() {
  local name="$1"
  shift
  "$@" >"$ROS_STACK_DIR/$name.log" 2>&1 &
  ROS_STACK_PIDS+=($!)
  ROS_STACK_NAMES+=("$name")
  echo "started $name (pid $!): $*"
}

# wait_log FILE PATTERN [TIMEOUT_S]: waits until FILE contains PATTERN (grep -E).
wait_log() {
  local file="$1" pattern="$2" timeout="${3:-20}"
  local deadline=$((SECONDS + timeout))
  while ((SECONDS < deadline)); do
    if grep -qE "$pattern" "$file" 2>/dev/null; then return 0; fi
    sleep 0.1
  done
  echo "timeout after ${timeout}s waiting for '$pattern' in $file; it has:"
  tail -n 20 "$file" 2>/dev/null
  return 1
}

ros_start_roscore() {
  ros_start_proc roscore roscore -p 11311
  local deadline=$((SECONDS + 20))
  until rosnode list >/dev/null 2>&1; do
    if ((SECONDS >= deadline)); then
      echo "roscore did not come up:"
      tail -n 20 "$ROS_STACK_DIR/roscore.log"
      return 1
    fi
    sleep 0.2
  done
  echo "roscore ready"
}

# ros_start_fake_hsr SCENARIO [extra flags]
ros_start_fake_hsr() {
  local scenario="$1"
  shift
  ros_start_proc fake_hsr "$COCO_BUILD_DIR/bin/coco_fake_hsr" --scenario "$scenario" \
    --hsr-config "${HSR_CONFIG:-config/hsr.yaml}" "$@"
  wait_log "$ROS_STACK_DIR/fake_hsr.log" "fake HSR .* serving" 20
}

# ros_start_bridge [extra flags]: does not wait (the bridge also runs without a master).
ros_start_bridge() {
  ros_start_proc bridge "$COCO_BUILD_DIR/bin/coco_ros1_bridge" \
    --hsr-config "${HSR_CONFIG:-config/hsr.yaml}" "$@"
}

# Stops one process by name: SIGTERM, then SIGKILL after 5 s. rosmaster ignores SIGINT when
# started from a script, so SIGTERM is what stops roscore (it then stops rosmaster/rosout).
ros_stop_proc() {
  local want="$1" i
  for i in "${!ROS_STACK_NAMES[@]}"; do
    [[ "${ROS_STACK_NAMES[$i]}" == "$want" ]] || continue
    local pid="${ROS_STACK_PIDS[$i]}"
    kill -TERM "$pid" 2>/dev/null || true
    local n=0
    while kill -0 "$pid" 2>/dev/null && ((n < 50)); do
      sleep 0.1
      n=$((n + 1))
    done
    if kill -0 "$pid" 2>/dev/null; then
      echo "$want (pid $pid) ignored SIGTERM for 5 s: SIGKILL"
      kill -KILL "$pid" 2>/dev/null || true
    fi
    wait "$pid" 2>/dev/null
    ROS_STACK_RC["$want"]=$?
  done
}
declare -A ROS_STACK_RC

ros_stack_stop() {
  local rc=$?
  local i leftovers=""
  # Reverse start order: clients first, roscore last.
  for ((i = ${#ROS_STACK_NAMES[@]} - 1; i >= 0; i--)); do
    ros_stop_proc "${ROS_STACK_NAMES[$i]}"
  done
  # roscore's children (rosmaster, rosout) must be gone too.
  sleep 0.3
  for p in $(pgrep -f "rosmaster --core -p 11311" 2>/dev/null) $(pgrep -x rosout 2>/dev/null); do
    # Only processes of this network namespace are ours.
    if [[ "$(readlink /proc/$p/ns/net 2>/dev/null)" == "$(readlink /proc/$$/ns/net)" ]]; then
      leftovers+=" $p"
    fi
  done
  for pid in "${ROS_STACK_PIDS[@]}"; do
    if kill -0 "$pid" 2>/dev/null; then leftovers+=" $pid"; fi
  done
  if [[ -n "$leftovers" ]]; then
    echo "FAIL: leftover processes:$leftovers"
    ps -o pid,cmd -p ${leftovers// /,} 2>/dev/null
    rc=1
  else
    echo "all stack processes stopped"
  fi
  exit $rc
}
