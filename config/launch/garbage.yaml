# Robustness: the nodes of the simulated stack (no model servers: the gateway answers with
# marked fallbacks) while coco_garbage floods every channel with malformed messages. Used by
# tests/integration/malformed_messages_test.sh.
name: garbage
config: [config/coco.yaml, "${STATE_CONFIG}", "${env:COCO_CONFIG:-}"]   # then the overlays in COCO_CONFIG (a:b)
env:
  LCM_DEFAULT_URL: "udpm://239.255.76.67:7667?ttl=0"
grace_s: 5.0
defaults:
  restart: never
  required: true
processes:
  - name: gateway
    command: ${BUILD}/bin/coco_llm_gateway ${CONFIG}
    ready: {heartbeat: true, timeout_s: 30}
  - name: sim
    command: ${BUILD}/bin/coco_sim ${CONFIG} --layout config/scenarios/hsr_apartment.yaml
    ready: {heartbeat: true, timeout_s: 30}
  - name: estimator
    command: ${BUILD}/bin/coco_estimator ${CONFIG} --method baseline --snapshot ${BUILD}/state/garbage/estimator.snapshot
    ready: {heartbeat: true, timeout_s: 30}
  - name: planner
    command: ${BUILD}/bin/coco_planner ${CONFIG}
    ready: {heartbeat: true, timeout_s: 30}
  - name: executor
    command: ${BUILD}/bin/coco_executor ${CONFIG} --state ${BUILD}/state/garbage/executor.json
    ready: {heartbeat: true, timeout_s: 30}
  - name: garbage
    command: ${BUILD}/bin/coco_garbage --expect coco_llm_gateway,coco_sim,coco_estimator,coco_planner,coco_executor --rounds 20
    oneshot: true
