#!/usr/bin/env bash
# launch_test.sh: scripts/coco-launch with real processes (label integration).
#
# Part 1, config/launch/demo_ping.yaml --isolated (coco_ping pub/sub over udpm in a private
# network namespace, plus a COCO_HEARTBEAT publisher):
#   - the subscriber's prefixed output shows coco_lcm.heartbeat_t received from pub;
#   - the heartbeat monitor reports an age for `beat` (ready: {heartbeat: true} passed);
#   - SIGUSR1 prints the status table;
#   - SIGKILL to pub (pid from the status file): pub comes back with a new pid, restarts 1,
#     and sub receives from the new pid;
#   - SIGINT to the supervisor: exit code 0, and no pid it ever started is still alive.
# Part 2, small generated launch files:
#   - a oneshot (coco_ping --count 5, isolated) ends the set with its exit code 0, and a
#     oneshot exiting 7 makes coco-launch exit 7 with its sibling stopped;
#   - a required process that keeps crashing gives up after max_restarts: exit code 3;
#   - a bad key in a launch file is rejected naming file, line and key: exit code 2.
# Part 3: a process killed again and again, each time after a run of reset_after_s, is never
#   given up on; the heartbeat watchdog SIGKILLs and restarts a SIGSTOPped process.
# Needs: $COCO_BUILD_DIR/bin/coco_ping, root (unshare -n), iproute2.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD=${COCO_BUILD_DIR:-$ROOT/build}
LAUNCH=$ROOT/scripts/coco-launch
PING=$BUILD/bin/coco_ping
WORK=$(mktemp -d "$BUILD/launch_test.XXXXXX")
STATUS=$WORK/demo.status.json
LOG=$WORK/demo.out
SUP=""

fail() {
  echo "FAIL: $*" >&2
  if [[ -f "$LOG" ]]; then echo "--- last lines of $LOG" >&2; tail -n 40 "$LOG" >&2; fi
  exit 1
}
# Every pid any supervisor of this test recorded (children, heartbeat monitor).
all_pids() {
  for f in "$WORK"/*.status.json; do
    [[ -f "$f" ]] && jq -r '(.processes[].pids[]), (.heartbeat_monitor_pids[]?)' "$f"
  done
}
# True if pid is alive and is one of ours (not a recycled pid of something else).
ours_alive() {
  [[ -r /proc/$1/cmdline ]] && tr '\0' ' ' <"/proc/$1/cmdline" | grep -qE 'coco_ping|sleep|/bin/sh'
}
cleanup() {
  set +e
  [[ -n "$SUP" ]] && kill -KILL "$SUP" 2>/dev/null
  for p in $(all_pids 2>/dev/null); do ours_alive "$p" && kill -KILL "$p" 2>/dev/null; done
  rm -rf "$WORK"
}
trap cleanup EXIT

[[ -x "$PING" ]] || fail "$PING missing: ninja -C $BUILD coco_ping"
[[ $(id -u) == 0 ]] || fail "needs root for unshare -n (network namespace)"

# wait_for SECONDS WHAT CMD...: poll CMD every 0.2 s (generous limits for a loaded machine).
wait_for() {
  local limit=$1 what=$2
  shift 2
  local end=$(( $(date +%s) + limit ))
  until "$@"; do
    (( $(date +%s) < end )) || fail "timed out after ${limit}s waiting for: $what"
    [[ -z "$SUP" ]] || kill -0 "$SUP" 2>/dev/null || fail "coco-launch died waiting for: $what"
    sleep 0.2
  done
}
jqs() { jq -r "$1" "$STATUS" 2>/dev/null; }
proc() { jqs ".processes[] | select(.name == \"$1\") | .$2"; }
all_running() { [[ "$(jqs '[.processes[].state] | unique | join(",")')" == running ]]; }
received_from() { (( $(grep -cE "^sub +\| received COCO_PING coco_lcm\.heartbeat_t from pub pid=$1 " "$LOG") >= $2 )); }
beat_heartbeat() { [[ "$(proc beat heartbeat_seq)" =~ ^[0-9]+$ ]]; }

echo "== part 1: demo_ping --isolated"
"$LAUNCH" "$ROOT/config/launch/demo_ping.yaml" --isolated --build-dir "$BUILD" \
  --status-file "$STATUS" >"$LOG" 2>&1 &
SUP=$!
wait_for 40 "all demo_ping processes running" all_running
[[ "$(jqs .isolated)" == true ]] || fail "status file says not isolated"
[[ "$(jqs .supervisor_pid)" == "$SUP" ]] || fail "supervisor_pid $(jqs .supervisor_pid) != $SUP"
[[ "$(readlink /proc/$SUP/ns/net)" != "$(readlink /proc/self/ns/net)" ]] \
  || fail "supervisor is in the test's network namespace"
PUB=$(proc pub pid)
wait_for 20 "sub to receive 3 heartbeat_t from pub pid $PUB" received_from "$PUB" 3
echo "ok: sub received from pub pid $PUB"
[[ "$(jqs .heartbeat_monitor)" == running ]] || fail "heartbeat monitor $(jqs .heartbeat_monitor)"
wait_for 20 "a heartbeat age for beat" beat_heartbeat
grep -qE '^coco-launch +\| beat ready \(heartbeat from beat pid' "$LOG" || fail "beat not ready by heartbeat"
echo "ok: heartbeat monitor sees beat (seq $(proc beat heartbeat_seq))"

kill -USR1 "$SUP"
table_printed() { grep -qE '^coco-launch +\|   NAME +STATE +PID +RESTARTS' "$LOG"; }
wait_for 10 "the SIGUSR1 status table" table_printed
grep -qE '^coco-launch +\|   pub +running +'"$PUB"' +0 \(0/5 in a row\)' "$LOG" || fail "status table has no running pub row"
echo "ok: SIGUSR1 status table"

kill -KILL "$PUB"
pub_restarted() { [[ "$(proc pub restarts)" == 1 && "$(proc pub state)" == running \
                    && "$(proc pub pid)" =~ ^[0-9]+$ && "$(proc pub pid)" != "$PUB" ]]; }
wait_for 20 "pub restarted after SIGKILL" pub_restarted
NEWPUB=$(proc pub pid)
grep -qE '^coco-launch +\| pub exited \(SIGKILL\)' "$LOG" || fail "no 'pub exited (SIGKILL)' line"
[[ "$(proc pub last_exit.signal)" == SIGKILL ]] || fail "last_exit.signal $(proc pub last_exit.signal)"
[[ "$(proc sub restarts)" == 0 && "$(proc beat restarts)" == 0 ]] || fail "others restarted too"
wait_for 20 "sub to receive from the new pub pid $NEWPUB" received_from "$NEWPUB" 2
echo "ok: pub restarted: pid $PUB -> $NEWPUB, restarts 1, sub receives again"

PIDS=$(all_pids | sort -u | tr '\n' ' ')
[[ $(wc -w <<<"$PIDS") -ge 5 ]] || fail "expected >= 5 pids (3 + restart + monitor), got: $PIDS"
kill -INT "$SUP"
sup_gone() { ! kill -0 "$SUP" 2>/dev/null; }
wait_for 30 "coco-launch to stop after SIGINT" sup_gone
rc=0
wait "$SUP" || rc=$?
SUP=""
[[ $rc == 0 ]] || fail "coco-launch exit code $rc after SIGINT, expected 0"
for p in $PIDS; do
  ! ours_alive "$p" || fail "pid $p still alive after stop: $(tr '\0' ' ' </proc/$p/cmdline)"
done
[[ "$(jqs .state)" == stopped && "$(jqs .exit_code)" == 0 ]] || fail "final status $(jqs .state) $(jqs .exit_code)"
grep -qE '^coco-launch +\| stopping beat, pub, sub$' "$LOG" || fail "not stopped in reverse order"
echo "ok: SIGINT: exit 0, none of the pids $PIDS is alive"

echo "== part 2: oneshot, required, bad key"
# run_launch NAME ISOLATED_FLAG: runs $WORK/NAME.yaml to completion, sets RC.
run_launch() {
  LOG=$WORK/$1.out
  STATUS=$WORK/$1.status.json
  RC=0
  timeout -s KILL 40 "$LAUNCH" "$WORK/$1.yaml" ${2:+"$2"} --build-dir "$BUILD" \
    --status-file "$STATUS" >"$LOG" 2>&1 || RC=$?
}

cat >"$WORK/oneshot_ok.yaml" <<'EOF'
processes:
  - name: pub
    command: ${BUILD}/bin/coco_ping --mode pub --channel COCO_PING --period 0.05 --name pub
  - name: task
    command: ${BUILD}/bin/coco_ping --mode sub --channel COCO_PING --count 5 --name task
    oneshot: true
EOF
run_launch oneshot_ok --isolated
[[ $RC == 0 ]] || fail "oneshot coco_ping --count 5: exit code $RC, expected 0"
(( $(grep -cE '^task +\| received COCO_PING coco_lcm.heartbeat_t from pub' "$LOG") == 5 )) \
  || fail "task did not print exactly 5 messages"
[[ "$(proc pub state)" == stopped ]] || fail "pub not stopped after the oneshot: $(proc pub state)"
echo "ok: oneshot coco_ping sub --count 5 ends the set, exit 0"

cat >"$WORK/oneshot_7.yaml" <<'EOF'
processes:
  - name: idle
    command: sleep 60
  - name: task
    command: [/bin/sh, -c, "sleep 0.2; echo task done; exit 7"]
    oneshot: true
EOF
run_launch oneshot_7
[[ $RC == 7 ]] || fail "oneshot exiting 7: coco-launch exit code $RC, expected 7"
grep -qE '^task +\| task done$' "$LOG" || fail "task output not prefixed"
[[ "$(proc idle state)" == stopped ]] || fail "idle not stopped: $(proc idle state)"
echo "ok: oneshot exit 7 -> coco-launch exit 7"

cat >"$WORK/required.yaml" <<'EOF'
grace_s: 1
processes:
  - name: idle
    command: sleep 60
  - name: crash
    command: [/bin/sh, -c, "sleep 0.1; exit 4"]
    required: true
    max_restarts: 2
    backoff: {initial_s: 0.1, max_s: 0.2}
EOF
run_launch required
[[ $RC == 3 ]] || fail "required process gave up: exit code $RC, expected 3"
grep -qE '^coco-launch +\| crash: gave up after 2 restart\(s\) in a row' "$LOG" || fail "no 'gave up' line"
[[ "$(proc crash restarts)" == 2 && "$(proc crash gave_up)" == true ]] || fail "crash restarts/gave_up"
[[ "$(proc crash starts)" == 3 ]] || fail "crash started $(proc crash starts) times, expected 3"
echo "ok: required process gives up after 2 restarts, exit 3"

cat >"$WORK/badkey.yaml" <<'EOF'
processes:
  - name: idle
    command: sleep 60
    restrat: always
EOF
run_launch badkey
[[ $RC == 2 ]] || fail "bad key: exit code $RC, expected 2"
grep -qF "badkey.yaml:4: processes[0] (idle).restrat: unknown key 'restrat'" "$LOG" \
  || fail "bad key message does not name file:line and key"
echo "ok: unknown key rejected with file:line"

# The config stack: `config:` items are substituted and split on ':'; ${CONFIG} is one
# --config FILE per file; a missing file stops the launch before anything starts.
cat >"$WORK/stack.yaml" <<'EOF'
config: [config/coco.yaml, "${env:COCO_TEST_OVERLAYS:-}"]
processes:
  - name: show
    command: echo ${CONFIG} --layout x
EOF
out="$(COCO_TEST_OVERLAYS=config/standin.yaml:config/bench.yaml "$ROOT/scripts/coco-launch" "$WORK/stack.yaml" --check)"
grep -qF "show: echo --config $ROOT/config/coco.yaml --config $ROOT/config/standin.yaml --config $ROOT/config/bench.yaml --layout x" <<<"$out" \
  || fail "\${CONFIG} did not expand to the three files: $out"
out="$(env -u COCO_TEST_OVERLAYS "$ROOT/scripts/coco-launch" "$WORK/stack.yaml" --check)"
grep -qF "show: echo --config $ROOT/config/coco.yaml --layout x" <<<"$out" || fail "unset overlays: $out"
RC=0; err="$(COCO_TEST_OVERLAYS=config/nope.yaml "$ROOT/scripts/coco-launch" "$WORK/stack.yaml" --check 2>&1)" || RC=$?
[[ $RC == 2 ]] || fail "missing overlay: exit code $RC, expected 2"
grep -qF "stack.yaml:1: config: config file $ROOT/config/nope.yaml does not exist" <<<"$err" || fail "missing overlay message: $err"
echo "ok: config stack expands and checks its files"

# ${STATE} (--state-dir), a default that substitutes (${env:X:-${STATE}/...}), ${STATE_CONFIG}
# (the overlay pointing llm.cache_path into the state dir), and an install's defaults: BUILD
# the prefix, STATE ~/.local/state/coco (the marker share/coco/.coco-installed).
cat >"$WORK/state.yaml" <<'EOF'
name: st
config: [config/coco.yaml, "${STATE_CONFIG}"]
processes:
  - name: show
    command: echo ${CONFIG} --snapshot ${env:COCO_TEST_SNAP:-${STATE}/state/x}/e.snapshot
EOF
out="$(env -u COCO_TEST_SNAP "$ROOT/scripts/coco-launch" "$WORK/state.yaml" --check --state-dir "$WORK/st")"
grep -qF "show: echo --config $ROOT/config/coco.yaml --config $WORK/st/run/st.state.yaml --snapshot $WORK/st/state/x/e.snapshot" <<<"$out" \
  || fail "\${STATE} / nested default / \${STATE_CONFIG}: $out"
grep -qxF "  cache_path: \"$WORK/st/llm_cache.sqlite\"" "$WORK/st/run/st.state.yaml" \
  || fail "state overlay: $(cat "$WORK/st/run/st.state.yaml")"
out="$(COCO_TEST_SNAP=/elsewhere "$ROOT/scripts/coco-launch" "$WORK/state.yaml" --check --state-dir "$WORK/st")"
grep -qF -- "--snapshot /elsewhere/e.snapshot" <<<"$out" || fail "a set variable must win over the default: $out"
mkdir -p "$WORK/inst/share/coco/scripts" "$WORK/inst/bin"
cp -r "$ROOT/scripts/coco-launch" "$ROOT/scripts/lib" "$WORK/inst/share/coco/scripts/"
cp -r "$ROOT/config" "$WORK/inst/share/coco/"
touch "$WORK/inst/share/coco/.coco-installed"
out="$(env -u COCO_BUILD_DIR -u COCO_STATE_DIR -u COCO_TEST_SNAP HOME="$WORK/home" XDG_STATE_HOME= \
  "$WORK/inst/share/coco/scripts/coco-launch" "$WORK/state.yaml" --check)"
grep -qF "ROOT=$WORK/inst/share/coco BUILD=$WORK/inst STATE=$WORK/home/.local/state/coco " <<<"$out" \
  || fail "installed defaults: $out"
[[ ! -e "$WORK/inst/share/coco/build" ]] || fail "an installed --check wrote under the prefix"
echo "ok: \${STATE}, nested defaults, \${STATE_CONFIG}; installed: BUILD = prefix, STATE = ~/.local/state/coco"

for p in $(all_pids | sort -u); do
  ! ours_alive "$p" || fail "pid $p still alive after part 2"
done

echo "== part 3: a long day of kills, and the heartbeat watchdog"
# A process that runs for a while between kills is restarted every time, however many kills
# (max_restarts counts restarts in a row that ran less than reset_after_s; it used to count
# every restart, so a long soak with a kill a minute gave up on the simulator).
# The watchdog: a process whose heartbeats stop for heartbeat_timeout_s (SIGSTOP here, a
# hang in real life) is SIGKILLed and restarted.
cat >"$WORK/longday.yaml" <<'EOF'
env:
  LCM_DEFAULT_URL: "udpm://239.255.76.67:7667?ttl=0"
grace_s: 1
processes:
  - name: lives
    command: sleep 600
    required: true
    max_restarts: 1
    backoff: {initial_s: 0.1, max_s: 0.2, reset_after_s: 1.0}
  - name: beat
    command: ${BUILD}/bin/coco_ping --mode pub --channel COCO_HEARTBEAT --period 0.2 --name beat
    ready: {heartbeat: true, timeout_s: 20}
    heartbeat_timeout_s: 2.0
    max_restarts: 1
    backoff: {initial_s: 0.1, max_s: 0.2, reset_after_s: 1.0}
EOF
LOG=$WORK/longday.out
STATUS=$WORK/longday.status.json
"$LAUNCH" "$WORK/longday.yaml" --isolated --build-dir "$BUILD" --status-file "$STATUS" >"$LOG" 2>&1 &
SUP=$!
wait_for 40 "longday running" all_running
for k in 1 2 3; do
  sleep 1.5  # a run longer than reset_after_s
  OLD=$(proc lives pid)
  kill -KILL "$OLD"
  lives_back() { [[ "$(proc lives restarts)" == "$k" && "$(proc lives state)" == running && "$(proc lives pid)" != "$OLD" ]]; }
  wait_for 20 "lives restarted after kill $k" lives_back
done
[[ "$(proc lives gave_up)" == false ]] || fail "gave up on a process that runs between kills"
echo "ok: 3 kills of a process with max_restarts 1, each after a run of 1.5 s: restarted every time"
BEAT=$(proc beat pid)
kill -STOP "$BEAT"
beat_back() { [[ "$(proc beat state)" == running && "$(proc beat pid)" != "$BEAT" && "$(proc beat watchdog_kills)" == 1 ]]; }
wait_for 20 "the watchdog to restart the paused beat" beat_back
grep -qE '^coco-launch +\| beat: no heartbeat for [0-9.]+ s \(heartbeat_timeout_s 2\): hung or paused; SIGKILL pid '"$BEAT" "$LOG" \
  || fail "no watchdog line for beat"
grep -qE '^coco-launch +\| beat exited \(SIGKILL, by the heartbeat watchdog\)' "$LOG" || fail "no watchdog exit line"
! kill -0 "$BEAT" 2>/dev/null || fail "the paused beat pid $BEAT is still alive"
[[ "$(proc lives restarts)" == 3 ]] || fail "the watchdog touched lives"
echo "ok: SIGSTOPped beat killed by the watchdog after 2 s without heartbeats and restarted"
kill -INT "$SUP"
wait_for 30 "coco-launch to stop" sup_gone
wait "$SUP" || true
SUP=""
for p in $(all_pids | sort -u); do
  ! ours_alive "$p" || fail "pid $p still alive after part 3"
done
echo "== part 4: the stack's launch files restart a service whatever ended it"
# A service that exits 0 (run_model_servers.sh and the nodes on a SIGTERM from outside the
# supervisor) was not restarted under on-failure: the chaos soak ran 150 tasks without its
# model servers. Every process of sim/hsr/hsr_lcm but the oneshot task and the rosbag
# recorder (off, it exits 0 at once) must be restart=always.
for f in sim hsr hsr_lcm; do
  out="$("$ROOT/scripts/coco-launch" "$ROOT/config/launch/$f.yaml" --check)" || fail "$f.yaml --check failed"
  bad="$(grep -E '^  [a-z_]+: ' <<<"$out" | grep -vE '^  (task|rosbag): ' | grep -v 'restart=always' | cut -d: -f1 | tr -d ' ' | tr '\n' ' ' || true)"
  [[ -z "$bad" ]] || fail "config/launch/$f.yaml: not restart=always: $bad"
done
echo "ok: every service of sim, hsr and hsr_lcm is restart=always"
echo "PASS launch_test"
