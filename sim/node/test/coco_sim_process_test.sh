#!/bin/bash
# coco_sim as a real process on real LCM (udpm on loopback, private network namespace):
# it must start, publish its heartbeat, and stop cleanly on SIGTERM.
set -uo pipefail
B=${COCO_BUILD_DIR:?set by ctest}
exec unshare -n bash -c '
  ip link set lo up; ip route add 224.0.0.0/4 dev lo
  "$0"/bin/coco_sim --config config/coco.yaml --layout config/scenarios/hsr_apartment.yaml &
  SIM=$!
  timeout 10 "$0"/bin/coco_ping --mode sub --channel COCO_HEARTBEAT --count 2
  rc=$?
  kill -TERM $SIM; wait $SIM; rc_sim=$?
  echo "coco_ping rc=$rc coco_sim rc=$rc_sim"
  [ $rc -eq 0 ] && [ $rc_sim -eq 0 ]' "$B"
