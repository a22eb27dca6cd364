#!/usr/bin/env bash
# e2e model-server faults: three episodes of the sim launch set (config/launch/sim.yaml, HSR
# apartment, method mcqa_comodel, so the gateway is asked for room/surface priors and for the
# embeddings of the co-location similarity), each with the gateway pointed at a misbehaving
# OpenAI-protocol server on 127.0.0.1 inside the launch's private network namespace instead of
# the real model servers, and the LLM cache off (llm.cache_path ""):
#
#   slow     tests/e2e/bad_model_server.py --mode slow: answers after 3 s; request_timeout_s 1
#   down     nothing listens on the port (the `models` process is left out)
#   garbage  tests/e2e/bad_model_server.py --mode garbage: HTTP 200, non-JSON completions and
#            wrong-shape JSON embeddings
#
# Each episode must end success=1 on the fallback priors (uniform) and similarity (0); the
# gateway's replies on COCO_LLM_REPLY (recorded by the set's lcm-logger) must be FALLBACK with
# the cause as reason, the gateway's log must have a "fallback: <reason>" line, its heartbeat
# must say so, and the episode report printed by the task runner must contain
# "fallback used:" with that reason.
#
#   tests/e2e/model_fault_test.sh [slow|down|garbage ...]     (default: all three)
# COCO_CONFIG: overlays (a:b) stacked before the test's own (e.g. config/standin.yaml).
# Prints one "model_fault: CASE ..." line per case, then PASS.
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
OUT="$BUILD/artifacts/e2e/model_fault"
PORT=18091          # inside the private namespace: its own loopback, nothing else there
DELAY_S=3           # slow server: seconds before it answers (> request_timeout_s)
cases=("$@"); [ ${#cases[@]} -gt 0 ] || cases=(slow down garbage)
rm -rf "$OUT"; mkdir -p "$OUT"
cd "$ROOT"
fail() { echo "FAIL: $*"; exit 1; }

# The gateway config: both base URLs at the bad server, short timeouts, no retries, no cache,
# a heartbeat every 0.25 s; the simulator paced (realtime_factor 0.02: a few wall seconds per
# episode) so the gateway's heartbeats report the fallbacks before the set stops.
# An overlay stacked on config/coco.yaml (COCO_CONFIG, after any overlays the caller gave).
cat >"$OUT/model_fault.yaml" <<YAML
# model_fault_test: an overlay stacked on config/coco.yaml
llm:
  completions_base_url: "http://127.0.0.1:$PORT/v1"
  embeddings_base_url: "http://127.0.0.1:$PORT/v1"
  connect_timeout_s: 1.0
  request_timeout_s: 1.0
  max_retries: 0
  cache_path: ""
  heartbeat_period_s: 0.25
sim:
  realtime_factor: 0.02
YAML

# The launch set: config/launch/sim.yaml with its `models` process replaced by the bad server
# (slow, garbage) or left out (down). Everything else is the real set.
write_launch() {  # CASE FILE
  /usr/bin/python3 - "$ROOT/config/launch/sim.yaml" "$1" "$2" "$PORT" "$DELAY_S" <<'EOF' || fail "cannot write the launch file for $1"
import sys, yaml
src, case, dst, port, delay = sys.argv[1:]
spec = yaml.safe_load(open(src))
spec["name"] = "model_fault_" + case
procs = spec["processes"]
i = next(k for k, p in enumerate(procs) if p["name"] == "models")
if case == "down":
    del procs[i]
else:
    procs[i] = {"name": "models",
                "command": ["/usr/bin/python3", "${ROOT}/tests/e2e/bad_model_server.py",
                            "--mode", case, "--port", port, "--delay-s", delay],
                "ready": {"log": "bad_model_server: ready", "timeout_s": 10}}
yaml.safe_dump(spec, open(dst, "w"), sort_keys=False)
EOF
}

# Number of events of CHANNEL in an LCM log whose payload matches every regex given
# (Python syntax; bytes, so the binary fields around the strings do not matter).
lcm_events() {  # LOG CHANNEL REGEX...
  /usr/bin/python3 - "$@" <<'EOF'
import re, struct, sys
log, channel = sys.argv[1], sys.argv[2].encode()
pats = [re.compile(s.encode()) for s in sys.argv[3:]]
data, pos, n = open(log, "rb").read(), 0, 0
while pos + 28 <= len(data):
    sync, _, _, clen, dlen = struct.unpack(">IqqII", data[pos:pos + 28])
    if sync != 0xEDA1DA01:
        break
    ch = data[pos + 28:pos + 28 + clen]
    body = data[pos + 28 + clen:pos + 28 + clen + dlen]
    pos += 28 + clen + dlen
    if ch == channel and all(p.search(body) for p in pats):
        n += 1
print(n)
EOF
}

# What each case must show: the gateway's reason, as a regex (grep -E and Python alike) over
# modules/llm's wording (src/http_client.cpp, src/gateway.cpp, src/openai.cpp).
URL="http://127\.0\.0\.1:$PORT/v1"
declare -A reason=(
  [slow]="timeout after [0-9.]+ s on $URL/(completions|embeddings)"
  [down]="cannot connect to $URL/(completions|embeddings) \(server down\?\)"
  [garbage]="malformed JSON in reply from $URL/completions"
)
# garbage: the wrong-shape embeddings reply has its own reason.
declare -A reason2=([garbage]="embedding of '[a-z_]+': reply has no 'data\[0\]'")

now_ms() { echo $(( $(date +%s%N) / 1000000 )); }
start=$(now_ms)
for c in "${cases[@]}"; do
  [ -n "${reason[$c]:-}" ] || fail "unknown case '$c' (slow, down, garbage)"
  d="$OUT/$c"; mkdir -p "$d/state"
  write_launch "$c" "$d/launch.yaml"
  t0=$(now_ms)
  COCO_CONFIG="${COCO_CONFIG:+$COCO_CONFIG:}$OUT/model_fault.yaml" COCO_METHOD=mcqa_comodel COCO_STATE="$d/state" \
    COCO_ARTIFACTS="$d/art" COCO_LCM_LOG="$d/run.lcmlog" COCO_SCENARIO=config/scenarios/hsr_apartment.yaml \
    timeout -k 10 120 "$ROOT/scripts/coco-launch" "$d/launch.yaml" --isolated --build-dir "$BUILD" \
    --status-file "$d/status.json" >"$d/launch.log" 2>&1
  code=$?
  wall=$(( ($(now_ms) - t0) / 1000 ))
  line="$(grep -oE 'episode: success=[0-9]+ replans=[0-9]+ detects=[0-9]+' "$d/launch.log" | tail -n 1)"
  why=()
  [ "$code" = 0 ] || why+=("coco-launch exit $code")
  [[ "$line" == *"success=1"* ]] || why+=("no 'episode: success=1' (${line:-no episode line})")
  # The gateway: its replies carry the cause, and its heartbeat reports the fallbacks.
  for r in "${reason[$c]}" ${reason2[$c]:+"${reason2[$c]}"}; do
    [ "$(lcm_events "$d/run.lcmlog" COCO_LLM_REPLY "$r")" -gt 0 ] ||
      why+=("no gateway reply on COCO_LLM_REPLY with reason '$r'")
    # The episode report, as printed by the task runner (coco_run_task's narrator).
    # (no grep -q after a pipe: it exits at the first match, the first grep dies of SIGPIPE and
    # pipefail turns the match into a failure)
    grep -E '^ *task +[|] fallback used: ' "$d/launch.log" | grep -E -- "$r" >/dev/null ||
      why+=("no 'fallback used: ... $r' in the task's episode report")
    grep -E '^ *gateway +[|] .*llm: request [0-9]+ \([a-z_]+ .*\): fallback: ' "$d/launch.log" |
      grep -E -- "$r" >/dev/null || why+=("no 'fallback: ... $r' line in the gateway's log")
  done
  [ "$(lcm_events "$d/run.lcmlog" COCO_HEARTBEAT coco_llm_gateway degraded fallbacks=)" -gt 0 ] ||
    why+=("the gateway's heartbeat never reported 'degraded' with fallbacks")
  # Nothing may have been answered by a real model or a cache.
  grep -qE '^ *gateway +[|] .*cache '"''" "$d/launch.log" || why+=("the gateway did not start with the cache off")
  nfb=$(grep -cE '^ *task +[|] fallback used: ' "$d/launch.log")
  if [ ${#why[@]} -eq 0 ]; then
    echo "model_fault: $c: ${line}; reason '$(grep -E '^ *task +[|] fallback used: ' "$d/launch.log" | grep -oE -- "${reason[$c]}" | head -n 1)'; fallbacks reported: $nfb; wall $wall s; ok"
  else
    echo "model_fault: $c: ${line:-no episode line}; wall $wall s; FAIL"
    for w in "${why[@]}"; do echo "  - $w"; done
    echo "  log: $d/launch.log"
    failed=1
  fi
done
echo "model_fault: ${#cases[@]} case(s) in $(( ($(now_ms) - start) / 1000 )) s"
[ -z "${failed:-}" ] || fail "an episode did not survive its model-server fault; logs in $OUT"
echo "PASS"
