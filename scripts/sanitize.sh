#!/usr/bin/env bash
# Sanitizer check for CI: configures and builds an ASan + UBSan tree (default build-asan/)
# and runs the unit tests of a subset of the tree in it; any sanitizer report fails the run.
#
#   scripts/sanitize.sh                      # the CI subset (below)
#   scripts/sanitize.sh --all                # the whole tree, ctest -L 'unit|integration'
#                                            # (local: ~25 min of build on 2 cores)
#   scripts/sanitize.sh --build-dir DIR --jobs N
#
# The subset, and why. CI gives this step about 8 minutes on a cold 2-core machine, build
# included; a sanitizer build of the whole tree (nodes, tools, bench, sim) takes ~25 min there.
# The unit-test binaries are what fits: each links its module's library, so the build is the
# libraries plus 14 test mains, and the tests run in ~8 s:
#   core_test, housekeep_test   config loader, layout parser, Housekeep CSV: every input file
#   transport_test              LCM codecs and the hardened decoders: every message
#   estimator_test              the Bayes filter, particles, session and snapshots
#   planner_test                PDDL parsers, search, streams, OMPL/FCL motion
#   llm_unit_test               prompts, reply parsing, scoring, the SQLite cache
#   llm_failure_test            libcurl client against a misbehaving server (label integration,
#   llm_node_test               but in-process: no namespace, ~2 s); the gateway's LCM side
#   executor_test               the episode state machine and narrator
#   simulator_test, visibility_test, generator_test, render_test, sim_scenario_test   the sim
# Left out: the node processes and the integration/e2e scripts (namespaces, supervisors); run
# them with --all. Every run writes DIR/sanitize_run.csv (build / test / CPU seconds, load,
# compiler) and DIR/sanitize_binaries.csv (per binary); a committed cold run is in
# docs/data/sanitize_subset, rendered in docs/reliability.md, "Sanitizers".
#
# Compiler: clang when installed and CXX is unset (scripts/setup.sh installs clang for the
# fuzzers), else gcc / $CXX; clang 14 builds this subset with 25% less CPU than gcc 12. The
# compiler is chosen when DIR is first configured. Flags: the project's
# COCO_SANITIZE=address,undefined (-fno-sanitize-recover=all; no vptr check: LCM's own header)
# at -O1 -g1 (line tables are enough for file:line stacks; clang's runtime needs llvm-symbolizer,
# Debian package llvm-14, for them). Warnings are not errors in this tree (-DCOCO_WERROR=OFF;
# clang warns where gcc does not): the warning gate is the main build.
# Run time: ASAN_OPTIONS / UBSAN_OPTIONS below make the first report fatal (halt_on_error=1,
# exit non-zero) with a stack trace; LeakSanitizer is on (ASan's default on Linux). Extra
# options in the caller's ASAN_OPTIONS / UBSAN_OPTIONS are appended.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
B="${COCO_SANITIZE_BUILD_DIR:-$ROOT/build-asan}"
JOBS="${COCO_JOBS:-2}"
ALL=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) B="$2"; shift 2 ;;
    --jobs) JOBS="$2"; shift 2 ;;
    --all) ALL=1; shift ;;
    -h|--help) sed -n '2,37p' "$0"; exit 0 ;;
    *) echo "sanitize.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
SUBSET=(core_test transport_test housekeep_test estimator_test planner_test llm_unit_test llm_failure_test llm_node_test
        executor_test simulator_test visibility_test generator_test render_test sim_scenario_test)

start=$(date +%s)
fresh=0
[ -f "$B/build.ninja" ] || fresh=1
load_start=$(cut -d' ' -f1 /proc/loadavg)
if [ ! -f "$B/build.ninja" ]; then
  if [ -z "${CXX:-}" ] && command -v clang++ >/dev/null; then export CC=clang CXX=clang++; fi
  cmake -S "$ROOT" -B "$B" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1 -g1" -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
    -DCOCO_SANITIZE=address,undefined -DCOCO_WERROR=OFF -DCOCO_BUILD_ROS=OFF \
    -DCOCO_UNITY_BUILD=OFF >/dev/null  # file by file: each compiles on its own (issue 27)
fi
grep -q "^COCO_SANITIZE:STRING=.*address" "$B/CMakeCache.txt" ||
  { echo "sanitize.sh: $B is not a sanitizer build (COCO_SANITIZE); use another --build-dir" >&2; exit 2; }

if grep -q "^CMAKE_CXX_COMPILER:FILEPATH=.*clang" "$B/CMakeCache.txt" && ! command -v llvm-symbolizer >/dev/null; then
  echo "sanitize.sh: llvm-symbolizer not found (Debian: llvm-14): reports will show addresses, not file:line" >&2
fi
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:check_initialization_order=1:strict_init_order=1:detect_stack_use_after_return=1:print_summary=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:print_summary=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"

if [ "$ALL" = 1 ]; then
  # Integration tests start node processes, which a supervisor may restart after a report:
  # ASan reports also go to files, and every output is searched for reports afterwards (gcc's
  # UBSan ignores log_path and writes to stderr, which the tests keep in their logs).
  reports="$B/sanitizer-reports"
  rm -rf "$reports"; mkdir -p "$reports"; touch "$reports/.start"
  export ASAN_OPTIONS="$ASAN_OPTIONS:log_path=$reports/asan" UBSAN_OPTIONS="$UBSAN_OPTIONS:log_path=$reports/ubsan"
  ninja -C "$B" -j"$JOBS"
  echo "==> [sanitize] build took $(( $(date +%s) - start )) s"
  status=0
  ctest --test-dir "$B" -L 'unit|integration' --output-on-failure -j1 || status=1
  found=$(find "$reports" "$B/Testing/Temporary" "$B/artifacts" -type f -newer "$reports/.start" \
            -exec grep -lE "ERROR: (Address|Leak)Sanitizer|runtime error:" {} + 2>/dev/null || true)
  if [ -n "$found" ]; then
    echo "!!! [sanitize] sanitizer reports in:"; echo "$found"; status=1
  fi
  echo "==> [sanitize] total $(( $(date +%s) - start )) s"
  exit $status
fi

ninja -C "$B" -j"$JOBS" "${SUBSET[@]}"
built=$(date +%s)
echo "==> [sanitize] build of ${SUBSET[*]} took $(( built - start )) s"
cd "$ROOT"  # the tests name config/ files relative to the source root
status=0
# The run as data (docs/reliability.md, "Sanitizers", renders a committed copy): one row per
# binary, and the run's build / test / CPU times.
rows="$B/sanitize_binaries.csv"
echo "binary,tests_passed,result,seconds" >"$rows"
clean=0
for t in "${SUBSET[@]}"; do
  log="$B/sanitize-$t.log"
  t0=$(date +%s.%N)
  if "$B/bin/$t" --gtest_brief=1 >"$log" 2>&1; then
    echo "==> [sanitize] $t: $(grep -E '^\[  PASSED  \]' "$log" | head -n 1)"
    result=clean
    clean=$((clean + 1))
  else
    echo "!!! [sanitize] $t failed (sanitizer report or test failure): $log"
    grep -E "ERROR: (Address|Leak)Sanitizer|runtime error:|SUMMARY:|\[  FAILED  \]" "$log" | head -n 20
    result=failed
    status=1
  fi
  passed=$(sed -nE 's/^\[  PASSED  \] ([0-9]+) tests?\.$/\1/p' "$log" | head -n 1)
  printf '%s,%s,%s,%s\n' "$t" "${passed:-0}" "$result" \
    "$(awk -v a="$t0" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')" >>"$rows"
done
end=$(date +%s)
echo "==> [sanitize] tests took $(( end - built )) s; total $(( end - start )) s"
# CPU of everything this script started (the compiler and the tests): bash's children times.
# (times in this shell, not in a $( ) subshell, which has no children of its own).
times >"$B/sanitize.times"
cpu=$(sed -n 2p "$B/sanitize.times" | awk '{ split($1, u, /[ms]/); split($2, s, /[ms]/); printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }')
compiler=$(sed -nE 's/^CMAKE_CXX_COMPILER:FILEPATH=(.*)$/\1/p' "$B/CMakeCache.txt")
version=$("$compiler" --version | head -n 1)
{
  echo "compiler,fresh_build_dir,ccache_disabled,load_avg_at_start,build_s,tests_s,total_s,cpu_s,binaries,clean"
  printf '"%s",%d,%d,%s,%d,%d,%d,%s,%d,%d\n' "$version" "$fresh" "$([ -n "${CCACHE_DISABLE:-}" ] && echo 1 || echo 0)" \
    "$load_start" $((built - start)) $((end - built)) $((end - start)) "$cpu" "${#SUBSET[@]}" "$clean"
} >"$B/sanitize_run.csv"
echo "==> [sanitize] $B/sanitize_run.csv and $B/sanitize_binaries.csv"
exit $status
