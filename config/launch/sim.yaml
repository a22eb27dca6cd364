# The simulated stack: offline model servers, LLM gateway, simulator, estimator, planner,
# executor, and (for the demo) one oneshot task runner whose exit ends the set.
# Run isolated (udpm may only run inside a private network namespace here):
#   scripts/coco-launch config/launch/sim.yaml --isolated
# scripts/demo.sh sets COCO_SCENARIO, COCO_METHOD and COCO_STATE; the defaults below are
# the demo's. Format: docs/supervisor.md.
name: sim
# The stacked config: config/coco.yaml, then the overlays in COCO_CONFIG (':'-separated,
# e.g. COCO_CONFIG=config/standin.yaml); ${CONFIG} passes them as --config FILE each.
config: [config/coco.yaml, "${STATE_CONFIG}", "${env:COCO_CONFIG:-}"]
env:
  LCM_DEFAULT_URL: "udpm://239.255.76.67:7667?ttl=0"
grace_s: 5.0
defaults:
  # A service of the stack never ends by itself while the set runs: whatever stops it (a crash,
  # a signal, a SIGTERM from outside the supervisor, after which it exits 0) it is restarted.
  # With on-failure a clean exit was final: a stray SIGTERM left the chaos soak without its
  # model servers for 150 tasks (docs/reliability.md, "Chaos").
  restart: always
  max_restarts: 5               # restarts in a row that ran less than reset_after_s
  backoff: {initial_s: 0.5, max_s: 5.0, reset_after_s: 30.0}
  required: true
  # The watchdog (LCM nodes heartbeat every second): silent this long = hung or paused, so
  # SIGKILL and restart. Above the longest blocking call (a plan: planner.plan_budget_s 5 s).
  heartbeat_timeout_s: 20.0
processes:
  # Records every channel of the run (replay with lcm-logplayer, or tests/e2e/log_replay_test.sh).
  # The recording: FILE is this run; a restart moves the earlier runs to FILE.1 .. FILE.4
  # (scripts/lib/coco_record.sh; lcm-logger --force overwrote them).
  - name: logger
    command: ${ROOT}/scripts/lib/coco_record.sh --keep 4 ${env:COCO_LCM_LOG:-${STATE}/state/sim/run.lcmlog}
    required: false
    ready: {after_s: 0.2}
    # lcm-logger exits (code 1) when its disk is full, and at once again on a restart until
    # there is room: never give up on it, try every 30 s at most (docs/reliability.md, "Chaos").
    max_restarts: -1
    backoff: {initial_s: 1.0, max_s: 30.0, reset_after_s: 30.0}
  - name: models
    # COCO_MODEL_SERVER_ARGS=--with-standin adds the stand-in for a hosted model (with
    # COCO_CONFIG=config/standin.yaml: the stack on the paper's lettered MCQA, a reference).
    command: ${ROOT}/modules/llm/model_servers/run_model_servers.sh --wait-ready ${env:COCO_MODEL_SERVER_ARGS:-}
    ready: {log: "run_model_servers: ready", timeout_s: 180}
  - name: gateway
    command: ${BUILD}/bin/coco_llm_gateway ${CONFIG}
    ready: {heartbeat: true, timeout_s: 30}
  - name: sim
    command: ${BUILD}/bin/coco_sim ${CONFIG} --layout ${env:COCO_SCENARIO:-config/scenarios/hsr_apartment.yaml} --state ${env:COCO_STATE:-${STATE}/state/sim}/sim.json
    ready: {heartbeat: true, timeout_s: 30}
    heartbeat_timeout_s: 40.0   # a paced action (sim.realtime_factor) blocks its loop up to 30 s
  - name: estimator
    command: ${BUILD}/bin/coco_estimator ${CONFIG} --method ${env:COCO_METHOD:-mcqa_comodel} --snapshot ${env:COCO_STATE:-${STATE}/state/sim}/estimator.snapshot
    ready: {heartbeat: true, timeout_s: 30}
  - name: planner
    command: ${BUILD}/bin/coco_planner ${CONFIG}
    ready: {heartbeat: true, timeout_s: 30}
  - name: executor
    command: ${BUILD}/bin/coco_executor ${CONFIG} --state ${env:COCO_STATE:-${STATE}/state/sim}/executor.json
    ready: {heartbeat: true, timeout_s: 30}
  - name: task
    command: ${BUILD}/bin/coco_run_task --layout ${env:COCO_SCENARIO:-config/scenarios/hsr_apartment.yaml} --artifacts ${env:COCO_ARTIFACTS:-${STATE}/artifacts/demo} --timeout-s 900
    oneshot: true
