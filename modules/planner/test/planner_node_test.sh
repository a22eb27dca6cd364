#!/usr/bin/env bash
# planner_node_test.sh: coco_planner as a process (label integration). In a private network
# namespace (LCM udpm on loopback only), starts build/bin/coco_planner and runs
# planner_node_probe against it: world + late belief + plan request (the node waits for the
# requested belief seq), and an invalid request. The node is stopped by its PID.
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
BUILD=${COCO_BUILD_DIR:-$ROOT/build}
if [[ "${1:-}" != "--inside" ]]; then
  exec unshare -n bash -c 'ip link set lo up; ip route add 224.0.0.0/4 dev lo; exec "$0" --inside' "$0"
fi
cd "$ROOT"
URL="udpm://239.255.76.67:7667?ttl=0"
LOG=$(mktemp)
"$BUILD/bin/coco_planner" --config config/coco.yaml --lcm-url "$URL" >"$LOG" 2>&1 &
NODE=$!
trap 'kill -INT $NODE 2>/dev/null || true; wait $NODE 2>/dev/null || true; rm -f "$LOG"' EXIT
set +e
"$BUILD/bin/planner_node_probe" config/scenarios/hsr_apartment.yaml "$URL"
RC=$?
set -e
if [[ $RC -ne 0 ]]; then
  echo "--- coco_planner log" >&2
  cat "$LOG" >&2
fi
exit $RC
