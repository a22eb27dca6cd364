# The LCM side of the stack on a Toyota HSR when the ROS side runs from roslaunch
# (ros1_bridge/launch/hsr.launch or fake_hsr.launch, docs/hsr.md "roslaunch"): the processes of
# config/launch/hsr.yaml without the bridge and the rosbag recorder, which roslaunch starts.
# Start roslaunch first (the bridge then publishes the world and robot state on LCM):
#   roslaunch coco_ros1_bridge hsr.launch &        # LCM: in the same network namespace
#   scripts/coco-launch config/launch/hsr_lcm.yaml
# Keep the entries in step with config/launch/hsr.yaml.
name: hsr_lcm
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
