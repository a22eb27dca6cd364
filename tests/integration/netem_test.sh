#!/usr/bin/env bash
# The chaos soak's bad network, measured: in a private network namespace (root), the rules
# scripts/lib/coco_chaos.py installs (iptables statistic loss, then an NFQUEUE served by
# coco_netem) and tests/integration/netem_probe.py's numbered multicast datagrams. Checks that
# the namespace gets what was asked (10 % loss, 50 +- 20 ms, 1 % duplicates, 1 % reordered),
# that a parameter change on coco_netem's stdin takes effect, and that nothing is left behind.
#   tests/integration/netem_test.sh
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
fail() { echo "FAIL: $*"; exit 1; }
[ "$(id -u)" = 0 ] || fail "needs root (iptables and NFQUEUE in a private network namespace)"
[ -x "$BUILD/bin/coco_netem" ] || fail "$BUILD/bin/coco_netem missing: apt-get install libnetfilter-queue-dev (scripts/apt-packages.txt), re-run cmake, ninja coco_netem"
command -v iptables >/dev/null || fail "iptables missing: apt-get install iptables (scripts/apt-packages.txt)"
OUT="$BUILD/artifacts/integration/netem"; rm -rf "$OUT"; mkdir -p "$OUT"
unshare -n -- /bin/bash -c '
  set -e
  ip link set lo up; ip route add 224.0.0.0/4 dev lo
  python3 "$1/tests/integration/netem_probe.py" --count 1500 >"$3/clean.txt"
  iptables -w -A INPUT -i lo -m statistic --mode random --probability 0.10 -j DROP
  iptables -w -A INPUT -i lo -j NFQUEUE --queue-num 0 --queue-bypass
  mkfifo "$3/ctl"
  "$2/bin/coco_netem" --queue 0 --delay-ms 50 --jitter-ms 20 --duplicate-pct 1 --reorder-pct 1 \
    --seed 5 --stats-period-s 1 <"$3/ctl" >"$3/netem.txt" 2>"$3/netem.err" &
  NETEM=$!
  exec 7>"$3/ctl"
  sleep 0.5
  python3 "$1/tests/integration/netem_probe.py" --count 4000 >"$3/chaos.txt"
  echo "delay_ms=200 jitter_ms=0 duplicate_pct=0 reorder_pct=0" >&7
  sleep 0.3
  python3 "$1/tests/integration/netem_probe.py" --count 500 >"$3/changed.txt"
  iptables -w -L INPUT -v -x -n >"$3/rules.txt"
  kill -TERM $NETEM; wait $NETEM
  echo "netem exit $?" >>"$3/netem.err"
' sh "$ROOT" "$BUILD" "$OUT" || fail "the namespace script failed: $(cat "$OUT"/netem.err 2>/dev/null)"
cat "$OUT/clean.txt" "$OUT/chaos.txt" "$OUT/changed.txt"; tail -n 1 "$OUT/netem.txt"
val() { grep -oE "$2=[-0-9.]+" "$OUT/$1.txt" | head -n 1 | cut -d= -f2; }
within() { awk -v v="$1" -v lo="$2" -v hi="$3" 'BEGIN { exit !(v >= lo && v <= hi) }'; }
within "$(val clean loss_pct)" 0 0 || fail "loss on the clean namespace"
within "$(val clean delay_mean_ms)" 0 5 || fail "delay on the clean namespace"
within "$(val chaos loss_pct)" 7 13 || fail "loss $(val chaos loss_pct) % (asked 10 %)"
within "$(val chaos delay_mean_ms)" 45 60 || fail "mean delay $(val chaos delay_mean_ms) ms (asked 50)"
within "$(val chaos delay_p1_ms)" 0 35 || fail "delay p1 $(val chaos delay_p1_ms) ms (uniform from 30 ms; reordered at once)"
within "$(val chaos delay_p99_ms)" 60 90 || fail "delay p99 $(val chaos delay_p99_ms) ms (uniform to 70 ms)"
within "$(val chaos dup_pct)" 0.4 1.8 || fail "duplicates $(val chaos dup_pct) % (asked 1 %)"
within "$(val chaos reorder_pct)" 0.4 1.8 || fail "reordered $(val chaos reorder_pct) % (asked 1 %)"
within "$(val changed delay_mean_ms)" 190 215 || fail "the stdin change to 200 ms did not take (mean $(val changed delay_mean_ms) ms)"
within "$(val changed dup_pct)" 0 0 || fail "duplicates after duplicate_pct=0"
grep -q "netem exit 0" "$OUT/netem.err" || fail "coco_netem did not stop cleanly on SIGTERM"
grep -qE "^netem: .* held=0 " "$OUT/netem.txt" || fail "coco_netem kept packets at the end"
echo PASS
