# demo_ping: the smallest real launch set. Two coco_ping processes exchange
# coco_lcm::heartbeat_t on COCO_PING over udpm, and a third publishes COCO_HEARTBEAT so the
# supervisor's heartbeat ages and `ready: {heartbeat: true}` have something to watch.
# Run it isolated (udpm may only run in a private network namespace here):
#   scripts/coco-launch config/launch/demo_ping.yaml --isolated --status-period 5
# Used by tests/integration/launch_test.sh and lcm_spy_test.sh. Format: docs/supervisor.md.
name: demo_ping
env:
  LCM_DEFAULT_URL: "udpm://239.255.76.67:7667?ttl=0"
grace_s: 3.0
defaults:
  restart: on-failure
  max_restarts: 5
  backoff: {initial_s: 0.2, max_s: 2.0, reset_after_s: 5.0}
processes:
  - name: sub
    command: ${BUILD}/bin/coco_ping --mode sub --channel COCO_PING
    args: [--name, "${NAME}"]
    ready: {log: "sub on COCO_PING", timeout_s: 20}
  - name: pub
    command: ["${BUILD}/bin/coco_ping", --mode, pub, --channel, COCO_PING, --period, 0.1]
    args: [--name, "${NAME}"]
    restart: always
    ready: {after_s: 0.2}
  - name: beat
    command: ${BUILD}/bin/coco_ping --mode pub --channel COCO_HEARTBEAT --period 0.2 --name beat
    ready: {heartbeat: true, timeout_s: 20}
