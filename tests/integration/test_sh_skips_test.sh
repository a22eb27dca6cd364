#!/usr/bin/env bash
# scripts/test.sh fails when ctest skips a test (a skip is a missing dependency: CI must not
# pass in silence), and passes with COCO_ALLOW_SKIPS=1. Runs the real scripts/test.sh on a
# tiny CMake project of its own whose only test reports a skip (ctest SKIP_RETURN_CODE, the
# mechanism GTEST_SKIP also ends in).
set -uo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
mkdir -p "$TMP/src"
cat >"$TMP/src/CMakeLists.txt" <<'CM'
cmake_minimum_required(VERSION 3.16)
project(skips NONE)
enable_testing()
add_test(NAME needs_a_missing_tool COMMAND sh -c "echo 'no such tool here: skip'; exit 77")
set_tests_properties(needs_a_missing_tool PROPERTIES SKIP_RETURN_CODE 77)
add_test(NAME passes COMMAND sh -c "exit 0")
CM
cmake -S "$TMP/src" -B "$TMP/build" -G Ninja >/dev/null || { echo "FAIL: cmake"; exit 1; }
fail() { echo "FAIL: $*"; exit 1; }
out="$(COCO_BUILD_DIR="$TMP/build" COCO_ALLOW_SKIPS=0 "$ROOT/scripts/test.sh" -R 'needs_a_missing_tool|passes' 2>&1)"
code=$?
echo "$out" | tail -n 8
[ "$code" != 0 ] || fail "scripts/test.sh exited 0 although a test was skipped"
echo "$out" | grep -q "needs_a_missing_tool" || fail "the skipped test is not named"
out="$(COCO_BUILD_DIR="$TMP/build" COCO_ALLOW_SKIPS=1 "$ROOT/scripts/test.sh" -R 'needs_a_missing_tool|passes' 2>&1)"
code=$?
[ "$code" = 0 ] || { echo "$out" | tail -n 8; fail "COCO_ALLOW_SKIPS=1 did not allow the skip (exit $code)"; }
out="$(COCO_BUILD_DIR="$TMP/build" "$ROOT/scripts/test.sh" -R '^passes$' 2>&1)"
[ $? = 0 ] || { echo "$out" | tail -n 8; fail "a run without skips failed"; }
echo PASS
