#!/usr/bin/env bash
# The test command: builds if needed, then runs every ctest label that can run here
# (unit, integration, ros, e2e, llm). Exits non-zero on any failure, and on any skipped test
# unless COCO_ALLOW_SKIPS=1.
#
#   scripts/test.sh              # everything
#   scripts/test.sh -L unit      # extra arguments go to ctest
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
JOBS="${COCO_JOBS:-2}"
cd "$ROOT"
# ccache keys relative to the checkout, so every clone of the repository shares one cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$ROOT}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-true}"
if [ ! -f "$BUILD/build.ninja" ]; then
  cmake -S "$ROOT" -B "$BUILD" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
echo "==> [test] build"
cmake --build "$BUILD" -- -j"$JOBS"
cd "$BUILD"
# A skipped test (GTEST_SKIP: no .venv, no python3, no network namespace, ...) is a ctest
# "Skipped", which exits 0: a machine that lacks a dependency would pass in silence. Every
# ctest run here therefore fails on a skip unless the user allows them (COCO_ALLOW_SKIPS=1;
# CI never does).
LOGDIR="$BUILD/artifacts/test"; mkdir -p "$LOGDIR"
run_ctest() {  # run_ctest NAME ctest-args...: ctest, then fail on any skipped test
  local name="$1"; shift
  local log="$LOGDIR/$name.log" code=0
  ctest --output-on-failure "$@" 2>&1 | tee "$log" || code=$?
  [ "$code" = 0 ] || return "$code"
  local skipped
  skipped="$(grep -E '\*\*\*Skipped|\*\*\*Not Run' "$log" || true)"
  if [ -n "$skipped" ]; then
    echo "==> [test] skipped tests (a missing dependency on this machine):"
    echo "$skipped" | sed 's/^/    /'
    if [ "${COCO_ALLOW_SKIPS:-0}" = 1 ]; then
      echo "==> [test] COCO_ALLOW_SKIPS=1: skips allowed"
    else
      echo "!!! [test] FAILED: tests were skipped; install what they need (scripts/setup.sh) or" \
           "rerun with COCO_ALLOW_SKIPS=1 to allow skips" >&2
      return 1
    fi
  fi
}
if [ $# -gt 0 ]; then
  run_ctest custom "$@"
  exit $?
fi
echo "==> [test] unit tests (parallel)"
run_ctest unit -j"$JOBS" -L '^unit$'
echo "==> [test] integration, ros, e2e and llm tests (one at a time: they start processes)"
run_ctest processes -L '^(integration|ros|e2e|llm)$'
