#!/usr/bin/env bash
# Builds the libFuzzer targets with clang in build-fuzz/ and runs each for a while on its
# seed corpus (tests/fuzz/corpus/<name>), keeping new inputs in build-fuzz/corpus/.
#
#   scripts/fuzz.sh                  # every target, 600 s each (the local soak)
#   scripts/fuzz.sh --seconds 20     # the CI smoke run
#   scripts/fuzz.sh --only fuzz_layout --seconds 60
# Exits non-zero if any target crashes; the crashing input is in build-fuzz/artifacts/.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
B="${COCO_FUZZ_BUILD_DIR:-$ROOT/build-fuzz}"
SECONDS_EACH=600
ONLY=""
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) SECONDS_EACH="$2"; shift 2 ;;
    --only) ONLY="$2"; shift 2 ;;
    *) echo "fuzz.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
command -v clang++ >/dev/null || { echo "fuzz.sh: clang++ not installed (scripts/setup.sh installs it)" >&2; exit 2; }
if [ ! -f "$B/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$ROOT" -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCOCO_FUZZ=ON -DCOCO_WERROR=OFF -DCOCO_BUILD_ROS=OFF -DCOCO_SKIP="executor;sim;estimator" >/dev/null
fi
targets=$(cd "$ROOT/tests/fuzz/corpus" && ls -d */ | tr -d / | sed 's/^/fuzz_/')
[ -n "$ONLY" ] && targets="$ONLY"
# shellcheck disable=SC2086
ninja -C "$B" -j"${COCO_JOBS:-2}" $targets
mkdir -p "$B/artifacts"
status=0
# The run as data (docs/reliability.md renders a committed copy): libFuzzer's final stats.
csv="$B/fuzz_run.csv"
echo "target,seconds,executions,new_units,peak_rss_mb,result" >"$csv"
final_stat() { sed -nE "s/^stat::$1: *([0-9]+).*/\1/p" "$2" | tail -n 1; }
for t in $targets; do
  name="${t#fuzz_}"
  mkdir -p "$B/corpus/$name"
  echo "==> [fuzz] $t for ${SECONDS_EACH}s"
  if ! "$B/bin/$t" -max_total_time="$SECONDS_EACH" -rss_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$B/artifacts/$t-" "$B/corpus/$name" "$ROOT/tests/fuzz/corpus/$name" \
      >"$B/artifacts/$t.log" 2>&1; then
    echo "!!! [fuzz] $t crashed: see $B/artifacts/$t.log"; tail -n 30 "$B/artifacts/$t.log"; status=1
    result=crashed
  else
    grep -E "stat::number_of_executed_units|stat::new_units_added" "$B/artifacts/$t.log" | tr '\n' ' '; echo
    result=ok
  fi
  log="$B/artifacts/$t.log"
  echo "$t,$SECONDS_EACH,$(final_stat number_of_executed_units "$log"),$(final_stat new_units_added "$log"),$(final_stat peak_rss_mb "$log"),$result" >>"$csv"
done
echo "==> [fuzz] $csv"
exit $status
