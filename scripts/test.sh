#!/usr/bin/env bash
# The test command: builds if needed, then runs every ctest label that can run here
# (unit, integration, ros, e2e, llm). Exits non-zero on any failure.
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
if [ $# -gt 0 ]; then
  exec ctest --output-on-failure "$@"
fi
echo "==> [test] unit tests (parallel)"
ctest --output-on-failure -j"$JOBS" -L '^unit$'
echo "==> [test] integration, ros, e2e and llm tests (one at a time: they start processes)"
ctest --output-on-failure -L '^(integration|ros|e2e|llm)$'
