#!/usr/bin/env bash
# The short soak (ctest e2e_soak): scripts/soak.sh with a few tasks over three generated
# households loaded by the running simulator, and two floods of a few seconds (coco_flood on
# COCO_OBSERVATION, the estimator's input, and COCO_PLAN_REQUEST, the planner's) while tasks
# run. Passes when every task succeeds (those during a flood too), nothing restarted, fds do
# not grow, RSS grows at most 50 % (from half-way: a short run sees its households' sizes and
# the household memory filling up, the long run's 300 tasks are the leak check), the
# belief-update p99 stays under 1 s, the household
# memory reports its size, CSVs are written, and the nodes logged the flood in bounded lines.
#   tests/e2e/soak_test.sh [TASKS]        (default 6)
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
N="${1:-6}"
STATE="$BUILD/state/soak-ctest"
OUT="$BUILD/artifacts/e2e/soak"
fail() { echo "FAIL: $*"; [ -f "$OUT/launch.log" ] && tail -n 40 "$OUT/launch.log"; exit 1; }
start=$(date +%s)
line="$(COCO_BUILD_DIR="$BUILD" "$ROOT/scripts/soak.sh" --tasks "$N" --households 3 \
  --targets-per-household 2 --flood COCO_OBSERVATION,COCO_PLAN_REQUEST --flood-s 4 \
  --flood-after 1 --sample-period-s 2 --task-timeout-s 120 --state "$STATE" --out "$OUT")"
code=$?
cat "$OUT/summary.txt" 2>/dev/null | sed 's/^/  /'
echo "$line"
[ "$code" = 0 ] || fail "soak.sh exited $code"
[[ "$line" =~ ^soak:\ tasks=$N\ success=$N\ restarts=0\ rss_growth_pct=([-0-9.]+)\ fd_growth=(-?[0-9]+)\ p99_belief_ms=([0-9.]+)\ memory_entries=([0-9]+)\ memory_kb=([0-9.]+)$ ]] ||
  fail "unexpected summary line '$line'"
rss="${BASH_REMATCH[1]}"; fds="${BASH_REMATCH[2]}"; p99="${BASH_REMATCH[3]}"; mem="${BASH_REMATCH[4]}"
# Bounds (measured: fds flat, RSS within 6 % over 300 tasks, belief p99 5-36 ms; this short
# run measures growth from task 3 (the estimator +26 % on 2026-12-22: its household memory
# and a larger household), and CI shares the cores): a gross leak or a stall fails them.
[ "$fds" = 0 ] || fail "fd growth $fds (must be 0)"
awk -v r="$rss" 'BEGIN { exit !(r <= 50.0) }' || fail "RSS growth $rss % (bound 50 %)"
awk -v p="$p99" 'BEGIN { exit !(p <= 1000.0) }' || fail "belief-update p99 $p99 ms (bound 1000 ms)"
[ "$mem" -gt 0 ] || fail "the household memory reported no entries (memory on is the default)"
for f in tasks samples rates disk latency; do
  [ -s "$OUT/$f.csv" ] || fail "$OUT/$f.csv missing"
done
for ch in COCO_OBSERVATION COCO_PLAN_REQUEST; do
  grep -qE "^flood $ch: [1-9][0-9]* task\(s\) during it, ([0-9]+) succeeded" "$OUT/summary.txt" ||
    fail "no task ran during the $ch flood"
  n=$(grep -oE "^flood $ch: [0-9]+ task" "$OUT/summary.txt" | grep -oE '[0-9]+ task' | grep -oE '[0-9]+')
  grep -qE "^flood $ch: $n task\(s\) during it, $n succeeded" "$OUT/summary.txt" || fail "a task failed during the $ch flood"
  grep -q "FLOOD start: channel $ch" "$OUT/launch.log" || fail "no FLOOD line for $ch"
  grep -qE "channel $ch: flood of bad messages: [0-9]+ more" "$OUT/launch.log" ||
    fail "no node logged the $ch flood in a summary line"
done
echo "soak_test: $N tasks in $(( $(date +%s) - start )) s"

# Part 2: a stopped soak stops its stack. SIGTERM to soak.sh while a task runs: it exits 143
# within a minute, no process of its stack is left (each has STATE2 on its command line), and
# the tasks done so far are written. An --out folder that a soak did not write is refused and
# its files are left alone.
STATE2="$BUILD/state/soak-ctest-stop"
OUT2="$BUILD/artifacts/e2e/soak-stop"
mkdir -p "$OUT2" && rm -f "$OUT2/launch.log" && echo keep > "$OUT2/user_file.txt"
COCO_BUILD_DIR="$BUILD" "$ROOT/scripts/soak.sh" --tasks 3 --state "$STATE2" --out "$OUT2" \
  >/dev/null 2>"$OUT2.err" && fail "soak.sh --out over a folder with a user's file ran"
grep -q "is not a soak's output" "$OUT2.err" || fail "no error naming the --out folder: $(cat "$OUT2.err")"
[ "$(cat "$OUT2/user_file.txt" 2>/dev/null)" = keep ] || fail "soak.sh deleted a file of --out"
rm -rf "$OUT2"
COCO_BUILD_DIR="$BUILD" "$ROOT/scripts/soak.sh" --tasks 50 --households 2 --state "$STATE2" \
  --out "$OUT2" >/dev/null 2>"$OUT2.err" &
soak_pid=$!
for _ in $(seq 1 240); do
  grep -q "stack ready" "$OUT2/launch.log" 2>/dev/null && break
  sleep 0.5
done
grep -q "stack ready" "$OUT2/launch.log" 2>/dev/null || { kill -TERM $soak_pid; fail "the second soak never got ready"; }
sleep 3
kill -TERM $soak_pid
for _ in $(seq 1 120); do kill -0 $soak_pid 2>/dev/null || break; sleep 0.5; done
kill -0 $soak_pid 2>/dev/null && { kill -KILL $soak_pid; fail "soak.sh still running 60 s after SIGTERM"; }
wait $soak_pid; stop_code=$?
[ "$stop_code" = 143 ] || fail "soak.sh exited $stop_code after SIGTERM (want 143)"
sleep 1
left="$(pgrep -af -- "$STATE2" | grep -v pgrep || true)"
[ -z "$left" ] || { pkill -KILL -f -- "$STATE2"; fail "processes of the stopped soak left running: $left"; }
[ -s "$OUT2/summary.txt" ] || fail "the stopped soak wrote no summary"
echo "soak_test: SIGTERM stopped the soak and its stack"
echo "PASS"
