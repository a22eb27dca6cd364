#!/usr/bin/env bash
# The short chaos soak (ctest e2e_chaos): scripts/soak.sh --chaos with a few tasks on generated
# households under 10 % packet loss, 50 +- 20 ms delay, 1 % duplication and reordering for the
# whole run, one SIGKILL of the estimator mid-run once it holds a belief (a set time would
# find none on a slow machine and prove no restore), the state disk full for 20 s from the middle
# task on and the gateway SIGKILLed as it fills (it must come back up on the full disk).
# Passes when every task succeeds, none hangs, no acknowledged state is lost
# (restored beliefs and command ids against what was published before each kill; the
# snapshot and episode files whole after the full disk), the kill was restarted, the loss
# measured is about what was asked, somebody reported the full disk, fds stay flat, and the
# CSVs (tasks, faults) are written. Root (netfilter in the namespace, the tmpfs).
#   tests/e2e/chaos_test.sh [TASKS]        (default 6)
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
N="${1:-6}"
STATE="$BUILD/state/chaos-ctest"
OUT="$BUILD/artifacts/e2e/chaos"
fail() { echo "FAIL: $*"; [ -f "$OUT/summary.txt" ] && sed 's/^/  /' "$OUT/summary.txt"; [ -f "$OUT/launch.log" ] && tail -n 30 "$OUT/launch.log"; exit 1; }
[ "$(id -u)" = 0 ] || fail "needs root (iptables and NFQUEUE in the namespace, a tmpfs for the state disk)"
start=$(date +%s)
out="$(COCO_BUILD_DIR="$BUILD" "$ROOT/scripts/soak.sh" --tasks "$N" --households 3 --targets-per-household 2 \
  --chaos --loss-pct 10 --delay-ms 50 --jitter-ms 20 --duplicate-pct 1 --reorder-pct 1 \
  --kill-every-s 0 --kill-at 12:estimator:with-state --disk-mb 64 --disk-full-at-task $((N / 2)) --disk-full-s 20 \
  --disk-full-kill gateway \
  --sample-period-s 2 --task-timeout-s 240 --baseline-task 1 --state "$STATE" --out "$OUT")"
code=$?
echo "$out"
[ "$code" = 0 ] || fail "soak.sh --chaos exited $code"
line="$(grep '^chaos: ' <<<"$out" | tail -n 1)"
[[ "$line" =~ ^chaos:\ tasks=$N\ success=([0-9]+)\ kills=([0-9]+)\ restarts=([0-9]+)\ loss_pct=([0-9.]+)\ snapshots_lost=([0-9]+)\ p99_task_s=([0-9.]+)\ hangs=([0-9]+)\ pauses=[0-9]+\ gave_up=([0-9]+)\ rss_growth_pct=([-0-9.]+|nan)\ fd_growth=(-?[0-9]+)\ thread_growth=(-?[0-9]+)$ ]] ||
  fail "unexpected summary line '$line'"
ok="${BASH_REMATCH[1]}"; kills="${BASH_REMATCH[2]}"; restarts="${BASH_REMATCH[3]}"; loss="${BASH_REMATCH[4]}"
lost="${BASH_REMATCH[5]}"; hangs="${BASH_REMATCH[7]}"; gave="${BASH_REMATCH[8]}"; fds="${BASH_REMATCH[10]}"
threads="${BASH_REMATCH[11]}"
[ "$ok" = "$N" ] || fail "$ok of $N tasks succeeded"
[ "$hangs" = 0 ] || fail "$hangs task(s) hung"
[ "$lost" = 0 ] || fail "acknowledged state lost $lost time(s)"
[ "$gave" = 0 ] || fail "the supervisor gave up $gave time(s)"
[ "$kills" = 2 ] || fail "kills=$kills (two were planned: the estimator once it held a belief (a kill_deferred row in faults.csv says it never did), the gateway on the full disk)"
[ "$restarts" -ge 2 ] || fail "the killed estimator and gateway were not both restarted"
sed -n '/chaos: disk_full /,/chaos: disk_free /p' "$OUT/launch.log" | grep -qE '^coco-launch +\| gateway ready' ||
  fail "the gateway did not come back up on the full disk"
awk -v l="$loss" 'BEGIN { exit !(l >= 6 && l <= 14) }' || fail "measured loss $loss % (asked 10 %)"
[ "$fds" = 0 ] || fail "fd growth $fds (must be 0)"
[ "$threads" = 0 ] || fail "thread growth $threads (must be 0)"
for f in tasks faults samples; do [ -s "$OUT/$f.csv" ] || fail "$OUT/$f.csv missing"; done
grep -q ',kill,estimator,' "$OUT/faults.csv" || fail "no kill in faults.csv"
grep -q ',disk_full,' "$OUT/faults.csv" && grep -q ',disk_free,' "$OUT/faults.csv" || fail "no full disk in faults.csv"
grep -q "restored belief seq=" "$OUT/launch.log" || fail "the restarted estimator restored no belief"
grep -qE "^disk-full errors reported by: .*(estimator|executor|sim|gateway)" "$OUT/summary.txt" ||
  fail "nobody reported the full disk"
grep -qE "^state file problem" "$OUT/summary.txt" && fail "a state file was not whole"
echo "chaos_test: $N tasks in $(( $(date +%s) - start )) s"
echo "PASS"
