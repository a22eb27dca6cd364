#!/usr/bin/env bash
# record_test.sh: scripts/lib/coco_record.sh, the recorder, bounds what it leaves on disk
# however often it is killed (label integration; docs/reliability.md, "Chaos").
#
# Part 1 (no traffic, memq://): what a killed logger wrote is never appended to; after many
#   restarts at most --keep files are left, the newest run's file is the fresh one, and the
#   older runs are kept in order (without --split-mb: FILE, FILE.1 ..; with it: FILE.0 ..).
# Part 2 (real udpm traffic in a private network namespace, coco_ping publishing fast): a
#   recorder SIGKILLed every 0.15 s, each run too short to reach its split size, leaves at
#   most --keep files and about keep x split MB (lcm-logger --rotate alone appended every run
#   to FILE.0: the chaos run's 132 MB past a 4 x 32 MB bound).
# Bad usage exits 2 naming the option.
# Needs: lcm-logger, $COCO_BUILD_DIR/bin/coco_ping, root (unshare -n), iproute2.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
BUILD=${COCO_BUILD_DIR:-$ROOT/build}
REC=$ROOT/scripts/lib/coco_record.sh
WORK=$(mktemp -d "${TMPDIR:-/tmp}/record_test.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; ls -la "$WORK"/* >&2 || true; exit 1; }
size() { stat -c %s "$1"; }

# run_once DIR ARGS...: start the recorder, let it open its file, SIGKILL it.
run_once() {
  local dir="$1"; shift
  (cd "$dir" && exec "$REC" "$@") &
  local pid=$!
  for _ in $(seq 1 50); do
    if compgen -G "$dir/run.lcmlog*" >/dev/null && [[ -n "$(find "$dir" -newer "$dir/.stamp" -name 'run.lcmlog*' 2>/dev/null)" ]]; then break; fi
    sleep 0.02
  done
  kill -9 "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
}

echo "== part 1: restarts never append to a killed run's file"
for mode in nosplit split; do
  d=$WORK/$mode; mkdir -p "$d"
  if [[ $mode == split ]]; then args=(--keep 3 --split-mb 1 run.lcmlog --quiet --lcm-url memq://); cur=run.lcmlog.0
  else args=(--keep 2 run.lcmlog --quiet --lcm-url memq://); cur=run.lcmlog; fi
  for i in 1 2 3 4 5 6; do
    touch "$d/.stamp"; sleep 0.01
    run_once "$d" "${args[@]}"
    [[ -f "$d/$cur" ]] || fail "$mode: run $i left no $cur"
    [[ $(size "$d/$cur") -eq 0 ]] || fail "$mode: run $i appended to the previous run's $cur ($(size "$d/$cur") bytes)"
    head -c $((i * 100)) /dev/urandom >> "$d/$cur"  # what this run "recorded" before its kill
  done
  n=$(find "$d" -name 'run.lcmlog*' | wc -l)
  if [[ $mode == split ]]; then
    [[ $n -eq 3 ]] || fail "split: $n files after 6 runs, --keep 3"
    [[ $(size "$d/run.lcmlog.0") -eq 600 && $(size "$d/run.lcmlog.1") -eq 500 && $(size "$d/run.lcmlog.2") -eq 400 ]] \
      || fail "split: the newest three runs are not FILE.0, .1, .2 in order"
  else
    [[ $n -eq 3 ]] || fail "nosplit: $n files after 6 runs, --keep 2 (FILE and two older)"
    [[ $(size "$d/run.lcmlog") -eq 600 && $(size "$d/run.lcmlog.1") -eq 500 && $(size "$d/run.lcmlog.2") -eq 400 ]] \
      || fail "nosplit: the newest runs are not FILE, FILE.1, FILE.2 in order"
  fi
  echo "  $mode: $n files, newest first, each run in its own file"
done

echo "== bad usage"
set +e
out=$("$REC" --keep 0 x 2>&1); rc=$?
set -e
[[ $rc -eq 2 && $out == *"--keep"* ]] || fail "--keep 0: exit $rc, '$out'"
set +e
out=$("$REC" --split-mb lots x 2>&1); rc=$?
set -e
[[ $rc -eq 2 && $out == *"--split-mb"* ]] || fail "--split-mb lots: exit $rc, '$out'"
echo "  exit 2, naming the option"

echo "== part 2: real traffic, a kill every 0.15 s"
[[ -x $BUILD/bin/coco_ping ]] || fail "no $BUILD/bin/coco_ping (build first)"
d=$WORK/traffic; mkdir -p "$d"
export REC BUILD d
unshare -n bash -c '
  set -euo pipefail
  ip link set lo up && ip route add 224.0.0.0/4 dev lo
  export LCM_DEFAULT_URL="udpm://239.255.76.67:7667?ttl=0"
  "$BUILD/bin/coco_ping" --mode pub --channel RECORD_TEST --period 0.0002 --name rec >/dev/null 2>&1 &
  pub=$!
  trap "kill $pub 2>/dev/null || true" EXIT
  sleep 0.3
  for i in $(seq 1 12); do
    (cd "$d" && exec "$REC" --keep 3 --split-mb 0.05 run.lcmlog --quiet) &
    p=$!
    sleep 0.15
    kill -9 $p 2>/dev/null || true
    wait $p 2>/dev/null || true
  done
'
n=$(find "$d" -name 'run.lcmlog*' | wc -l)
total=$(du -cb "$d"/run.lcmlog* | tail -1 | cut -f1)
echo "  $n files, $total bytes after 12 kills (bound: 3 files of at most 0.05 MB and a message)"
[[ $n -le 3 ]] || fail "$n files left, --keep 3"
[[ $total -gt 0 ]] || fail "nothing recorded: no traffic reached the recorder"
# Each file holds one run (shorter than the split here) or one split (0.05 MB plus a message).
split_bytes=$((50 * 1048576 / 1000 + 4096))
largest=$(du -b "$d"/run.lcmlog* | sort -n | tail -1 | cut -f1)
[[ $largest -le $split_bytes ]] || fail "a file of $largest bytes (> 0.05 MB split + a message): the runs were appended, the recording is not bounded"
[[ $total -le $((3 * split_bytes)) ]] || fail "$total bytes left: the recording is not bounded"
echo "PASS"
