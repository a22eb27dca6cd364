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
echo "PASS"
