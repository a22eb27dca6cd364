#!/usr/bin/env bash
# lcm_spy_test.sh: lcm-spy decodes the project's types in an isolated launch set (label
# integration).
#
# Starts config/launch/demo_ping.yaml under coco-launch --isolated, runs scripts/spy.sh in the
# supervisor's network namespace under Xvfb and saves $COCO_BUILD_DIR/artifacts/lcm-spy.png.
# What lcm-spy shows is read from lcm-spy itself, not from the picture: spy.sh runs lcm-spy
# through scripts/lib/SpyTableDump.java, which reads lcm-spy's channel table (the cells on
# screen) and its per-channel records (the class it decoded the channel with, looked up by
# the fingerprint in each message). Checks:
#   - COCO_PING is listed with Type heartbeat_t, class coco_lcm.heartbeat_t, > 0 messages and
#     0 undecodable ones, and the same for COCO_HEARTBEAT;
#   - lcm-spy ran in the launch set's namespace;
#   - the screenshot is an 800x600 PNG that is not blank;
#   - spy.sh refuses udpm on the host network;
#   - afterwards no process of the launch set, lcm-spy or Xvfb is left.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD=${COCO_BUILD_DIR:-$ROOT/build}
WORK=$(mktemp -d "$BUILD/lcm_spy_test.XXXXXX")
STATUS=$WORK/demo.status.json
LOG=$WORK/demo.out
SPYLOG=$WORK/spy.out
TABLE=$WORK/table.tsv
SHOT=$BUILD/artifacts/lcm-spy.png
SUP=""

fail() {
  echo "FAIL: $*" >&2
  for f in "$LOG" "$SPYLOG"; do
    [[ -f "$f" ]] && { echo "--- last lines of $f" >&2; tail -n 30 "$f" >&2; }
  done
  exit 1
}
cleanup() {
  set +e
  [[ -n "$SUP" ]] && kill -INT "$SUP" 2>/dev/null
  for _ in $(seq 1 50); do [[ -n "$SUP" ]] && kill -0 "$SUP" 2>/dev/null || break; sleep 0.2; done
  [[ -n "$SUP" ]] && kill -KILL "$SUP" 2>/dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT

[[ -x "$BUILD/bin/coco_ping" ]] || fail "$BUILD/bin/coco_ping missing: ninja -C $BUILD coco_ping"
[[ -r "$BUILD/lcmtypes/coco_lcmtypes.jar" ]] \
  || fail "$BUILD/lcmtypes/coco_lcmtypes.jar missing: ninja -C $BUILD coco_lcmtypes_jar"
for tool in java javac Xvfb import identify jq; do
  command -v "$tool" >/dev/null || fail "$tool missing (see scripts/apt-packages.txt)"
done

# On the host network spy.sh must refuse (udpm would leave through eth0).
rc=0
env -u LCM_DEFAULT_URL "$ROOT/scripts/spy.sh" --build-dir "$BUILD" --duration 1 \
  >"$WORK/host.out" 2>&1 || rc=$?
if [[ "$(awk -F: 'NR > 2 { gsub(/ /, "", $1); print $1 }' /proc/net/dev | tr '\n' ' ')" != "lo " ]]; then
  [[ $rc == 1 ]] && grep -q "refusing to run lcm-spy with udpm on the host network" "$WORK/host.out" \
    || fail "spy.sh did not refuse the host network (rc $rc): $(cat "$WORK/host.out")"
  echo "ok: spy.sh refuses udpm on the host network"
fi

"$ROOT/scripts/coco-launch" "$ROOT/config/launch/demo_ping.yaml" --isolated --build-dir "$BUILD" \
  --status-file "$STATUS" >"$LOG" 2>&1 &
SUP=$!
end=$(( $(date +%s) + 40 ))
until [[ "$(jq -r '[.processes[].state] | unique | join(",")' "$STATUS" 2>/dev/null)" == running ]]; do
  (( $(date +%s) < end )) || fail "demo_ping not running after 40 s"
  kill -0 "$SUP" 2>/dev/null || fail "coco-launch died"
  sleep 0.2
done
NETNS=$(jq -r .netns "$STATUS")
echo "ok: demo_ping running in $NETNS"

rm -f "$SHOT"
rc=0
timeout -s TERM 55 "$ROOT/scripts/spy.sh" --netns-of "$SUP" --build-dir "$BUILD" \
  --screenshot "$SHOT" --wait-channel COCO_PING --table "$TABLE" --duration 40 \
  >"$SPYLOG" 2>&1 || rc=$?
[[ $rc == 0 ]] || fail "spy.sh exit code $rc"

grep -qF "netns $NETNS" "$SPYLOG" || fail "lcm-spy did not run in the launch set's namespace $NETNS"
# The line SpyTableDump prints from lcm-spy's own table and records.
grep -qE '^lcm-spy: channel COCO_PING type heartbeat_t class coco_lcm\.heartbeat_t fingerprint 0x[0-9a-f]{16}$' \
  "$SPYLOG" || fail "lcm-spy did not list COCO_PING as coco_lcm.heartbeat_t"
# The full table: Channel Type NumMsgs Hz 1/Hz Jitter Bandwidth Undecodable Class Fingerprint.
head -n1 "$TABLE" | grep -qP '^Channel\tType\tNum Msgs\tHz\t' || fail "unexpected table header: $(head -n1 "$TABLE")"
for ch in COCO_PING COCO_HEARTBEAT; do
  row=$(awk -F'\t' -v ch="$ch" '$1 == ch' "$TABLE")
  [[ -n "$row" ]] || fail "lcm-spy table has no $ch row: $(cat "$TABLE")"
  IFS=$'\t' read -r c type n _hz _p _j _bw bad cls fp <<<"$row"
  [[ "$type" == heartbeat_t && "$cls" == coco_lcm.heartbeat_t ]] || fail "$ch decoded as $type / $cls"
  [[ "$n" =~ ^[0-9]+$ ]] && (( n > 0 )) || fail "$ch: $n messages"
  [[ "$bad" == 0 ]] || fail "$ch: $bad undecodable messages"
  echo "ok: lcm-spy lists $c as $type ($cls, fingerprint $fp): $n messages, $bad undecodable"
done

[[ -s "$SHOT" ]] || fail "no screenshot $SHOT"
read -r fmt w h colours < <(identify -format '%m %w %h %k\n' "$SHOT")
[[ "$fmt" == PNG && "$w" == 800 && "$h" == 600 ]] || fail "screenshot is $fmt ${w}x$h"
(( colours > 8 )) || fail "screenshot looks blank ($colours colours)"
echo "ok: screenshot $SHOT ($fmt ${w}x$h, $colours colours)"

SPY_PIDS=$(sed -nE 's/^spy\.sh: (lcm-spy|Xvfb on :[0-9]+) pid ([0-9]+).*/\2/p' "$SPYLOG")
[[ $(wc -w <<<"$SPY_PIDS") == 2 ]] || fail "spy.sh did not report lcm-spy and Xvfb pids"
for p in $SPY_PIDS; do
  ! kill -0 "$p" 2>/dev/null || fail "spy.sh left pid $p running: $(tr '\0' ' ' </proc/$p/cmdline)"
done

PIDS=$(jq -r '(.processes[].pids[]), (.heartbeat_monitor_pids[])' "$STATUS" | tr '\n' ' ')
kill -INT "$SUP"
end=$(( $(date +%s) + 30 ))
while kill -0 "$SUP" 2>/dev/null; do
  (( $(date +%s) < end )) || fail "coco-launch did not stop"
  sleep 0.2
done
rc=0
wait "$SUP" || rc=$?
SUP=""
[[ $rc == 0 ]] || fail "coco-launch exit code $rc"
for p in $PIDS; do
  ! kill -0 "$p" 2>/dev/null || ! grep -q coco_ping "/proc/$p/cmdline" 2>/dev/null \
    || fail "pid $p still alive after stop"
done
echo "ok: everything stopped"
echo "PASS lcm_spy_test"
