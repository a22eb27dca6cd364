# The stack on a Toyota HSR through ROS 1: the same processes as config/launch/sim.yaml with
# coco_ros1_bridge in place of coco_sim (the other processes cannot tell them apart).
# ROS_MASTER_URI / ROS_IP come from the environment (docs/hsr.md); LCM stays on this
# machine's loopback inside the private namespace of --isolated, while ROS traffic uses the
# robot network, so run this one WITHOUT --isolated on the robot's PC only if LCM is set to
# a loopback-only URL (see docs/hsr.md), or isolated when roscore runs in the same namespace
# (the tests do that: tests/ros/).
#   scripts/coco-launch config/launch/hsr.yaml --isolated
name: hsr
config: [config/coco.yaml, "${STATE_CONFIG}", "${env:COCO_CONFIG:-}"]   # then the overlays in COCO_CONFIG (a:b)
env:
  LCM_DEFAULT_URL: "udpm://239.255.76.67:7667?ttl=0"
grace_s: 5.0
defaults:
  # A service of the stack never ends by itself while the set runs: whatever stops it (a crash,
  # a signal, a SIGTERM from outside the supervisor, after which it exits 0) it is restarted.
  # With on-failure a clean exit was final: a stray SIGTERM left the chaos soak without its
  # model servers for 150 tasks (docs/reliability.md, "Chaos").
  restart: always
  max_restarts: 5
  backoff: {initial_s: 0.5, max_s: 5.0, reset_after_s: 30.0}
  required: true
processes:
  # The recording: FILE is this run; a restart moves the earlier runs to FILE.1 .. FILE.4
  # (scripts/lib/coco_record.sh; lcm-logger --force overwrote them).
  - name: logger
    command: ${ROOT}/scripts/lib/coco_record.sh --keep 4 ${env:COCO_LCM_LOG:-${STATE}/state/hsr/run.lcmlog}
    required: false
    ready: {after_s: 0.2}
  - name: models
    command: ${ROOT}/modules/llm/model_servers/run_model_servers.sh --wait-ready
    ready: {log: "run_model_servers: ready", timeout_s: 180}
  - name: gateway
    command: ${BUILD}/bin/coco_llm_gateway ${CONFIG}
    ready: {heartbeat: true, timeout_s: 30}
  # Optional rosbag of the bridge's ROS topics (docs/hsr.md, "Recording and replaying a run"):
  # off unless COCO_ROSBAG=FILE.bag is set (the script then exits 0 at once);
  # COCO_ROSBAG_IMAGES=1 adds the depth image and camera_info. Before the bridge, so it is
  # stopped after it (the bridge's last commands are in the bag). SIGINT: the recorder closes
  # the bag only on SIGINT.
  - name: rosbag
    command: ${ROOT}/ros1_bridge/scripts/coco_rosbag_record.sh --build-dir ${BUILD} --hsr-config ${ROOT}/config/hsr.yaml
    required: false
    restart: on-failure           # off (no COCO_ROSBAG) it exits 0 at once: not restarted
    stop_signal: SIGINT
    grace_s: 10.0
  - name: bridge
    command: ${BUILD}/bin/coco_ros1_bridge --hsr-config ${ROOT}/config/hsr.yaml ${CONFIG} --layout ${env:COCO_SCENARIO:-config/scenarios/hsr_apartment.yaml}
    ready: {heartbeat: true, timeout_s: 60}
  - name: estimator
    command: ${BUILD}/bin/coco_estimator ${CONFIG} --method ${env:COCO_METHOD:-mcqa_comodel} --snapshot ${env:COCO_STATE:-${STATE}/state/hsr}/estimator.snapshot
    ready: {heartbeat: true, timeout_s: 30}
  - name: planner
    command: ${BUILD}/bin/coco_planner ${CONFIG}
    ready: {heartbeat: true, timeout_s: 30}
  - name: executor
    command: ${BUILD}/bin/coco_executor ${CONFIG} --state ${env:COCO_STATE:-${STATE}/state/hsr}/executor.json
    ready: {heartbeat: true, timeout_s: 30}
  - name: task
    command: ${BUILD}/bin/coco_run_task --layout ${env:COCO_SCENARIO:-config/scenarios/hsr_apartment.yaml} --artifacts ${env:COCO_ARTIFACTS:-${STATE}/artifacts/hsr} --timeout-s 1800
    oneshot: true
