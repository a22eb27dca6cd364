#!/usr/bin/env bash
# e2e fault injection: N seeded episodes of the sim launch set; in each, one process is
# killed with SIGKILL mid-episode, cycling through estimator, planner, executor, gateway,
# sim and the model servers. The supervisor restarts it; the estimator restores its belief
# from its snapshot (required in the episode that killed it); the executor resumes (re-sends its in-flight command) or replans; every
# episode must still end in success.
#
#   tests/e2e/fault_injection_test.sh [N]      (default 20; CI runs 6: one per process)
#   COCO_FAULT_VICTIMS="executor" COCO_FAULT_STEP=3 tests/e2e/fault_injection_test.sh 10
#     (only these processes; kill after the STEP-th command, default 2)
# Prints: fault_episodes: N succeeded: S belief_restored: R
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
N="${1:-20}"
OUT="$BUILD/artifacts/e2e/fault_injection"
rm -rf "$OUT"; mkdir -p "$OUT"
cd "$ROOT"
# Slow the episode down (simulated seconds still count; wall time is what the kill needs) and
# make the executor re-ask quickly after a lost plan or status.
cat >"$OUT/fault.yaml" <<'YAML'
# fault_injection_test: an overlay stacked on config/coco.yaml (COCO_CONFIG)
sim:
  realtime_factor: 0.05
executor:
  plan_timeout_s: 6.0
  action_timeout_s: 6.0
  belief_timeout_s: 6.0
YAML
read -r -a victims <<<"${COCO_FAULT_VICTIMS:-estimator planner executor gateway sim models}"
step="${COCO_FAULT_STEP:-2}"
methods=(baseline comodel mcqa_comodel)
ok=0; restored=0
for ((i = 0; i < N; i++)); do
  v="${victims[$((i % ${#victims[@]}))]}"
  m="${methods[$((i % ${#methods[@]}))]}"
  d="$OUT/ep$i"; mkdir -p "$d/state"
  COCO_CONFIG="$OUT/fault.yaml" COCO_METHOD="$m" COCO_STATE="$d/state" COCO_ARTIFACTS="$d/art" \
    COCO_LCM_LOG="$d/run.lcmlog" COCO_SCENARIO=config/scenarios/hsr_apartment.yaml \
    "$ROOT/scripts/coco-launch" config/launch/sim.yaml --isolated --build-dir "$BUILD" \
    --status-file "$d/status.json" >"$d/launch.log" 2>&1 &
  launch=$!
  # Mid-episode: after the step-th command went out.
  for _ in $(seq 1 600); do
    grep -qE '^ *task +[|] \[step [0-9]+\] -> ' "$d/launch.log" 2>/dev/null &&
      [ "$(grep -cE '^ *task +[|] \[step [0-9]+\] -> ' "$d/launch.log")" -ge "$step" ] && break
    kill -0 $launch 2>/dev/null || break
    sleep 0.2
  done
  pid="$(jq -r --arg n "$v" '.processes[] | select(.name == $n) | .pid // empty' "$d/status.json" 2>/dev/null)"
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -KILL "$pid"; killed="killed $v (pid $pid)"
  else
    killed="could not kill $v (episode already over?)"
  fi
  wait $launch; code=$?
  line="$(grep -oE 'episode: success=[0-9]+ replans=[0-9]+ detects=[0-9]+' "$d/launch.log" | tail -n 1)"
  r=$(grep -c "restored belief" "$d/launch.log")
  [ "$r" -gt 0 ] && restored=$((restored + 1))
  # A killed estimator must come back from its snapshot in this episode, not from its prior
  # (an episode can still succeed after a restart from the prior, by searching again).
  restore_ok=1
  if [ "$v" = estimator ] && [[ "$killed" == killed* ]] && [ "$r" = 0 ]; then
    restore_ok=0; killed="$killed, but its belief was NOT restored from the snapshot"
  fi
  if [ "$code" = 0 ] && [[ "$line" == *"success=1"* ]] && [[ "$killed" == killed* ]] &&
     [ "$restore_ok" = 1 ]; then ok=$((ok + 1)); st=ok; else st=FAIL; fi
  echo "episode $i ($m): $killed; ${line:-no episode line}; exit $code; $st"
done
echo "fault_episodes: $N succeeded: $ok belief_restored: $restored"
[ "$ok" = "$N" ] || { echo "FAIL: $((N - ok)) episode(s) did not survive their fault; logs in $OUT"; exit 1; }
echo "PASS"
