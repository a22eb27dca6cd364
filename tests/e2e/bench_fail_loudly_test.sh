#!/usr/bin/env bash
# e2e: the benchmark fails loudly. With its model servers down (a closed loopback port) and no
# cache, `coco_bench --max-fallbacks 0` stops with exit 1 and a message naming the server URL
# instead of writing plausible rows of fallback answers; `--version` prints the build's git
# description; a value out of range is a one-line usage error with exit 2.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
SRC="${COCO_SOURCE_DIR:-$ROOT}"
HK="$SRC/../shared/housekeep/housekeep_rankings.csv"
BIN="$BUILD/bin/coco_bench"
T="$(mktemp -d)"; trap 'rm -rf "$T"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
cd "$ROOT"
DOWN="http://127.0.0.1:9/v1"   # the discard port: nothing listens on loopback
sed -e "s#^  completions_base_url: .*#  completions_base_url: \"$DOWN\"#" \
    -e "s#^  embeddings_base_url: .*#  embeddings_base_url: \"$DOWN\"#" \
    -e "s#^  cache_path: .*#  cache_path: \"\"#" -e "s#^  max_retries: .*#  max_retries: 0#" \
    config/coco.yaml >"$T/down.yaml"
rc=0
"$BIN" --housekeep "$HK" --config "$T/down.yaml" --layouts 4r8s --problems 2 --methods mcqa \
  --max-fallbacks 0 --out "$T/run" >"$T/out" 2>"$T/err" || rc=$?
cat "$T/err"
(( rc == 1 )) || fail "exit $rc, expected 1"
grep -q "more than --max-fallbacks 0" "$T/err" || fail "no fallback message"
grep -qF "$DOWN" "$T/err" || fail "the message does not name the server URL"
rows=$(( $(wc -l <"$T/run/episodes.csv") - 1 ))
(( rows == 0 )) || fail "$rows rows written from fallback answers"
v="$("$BIN" --version)"
[[ "$v" =~ ^coco_bench\ [0-9a-f]{7,}|^coco_bench\ v ]] || fail "--version printed '$v'"
git -C "$SRC" rev-parse --short=7 HEAD >/dev/null 2>&1 && { [[ "$v" == *"$(git -C "$SRC" rev-parse --short=7 HEAD)"* ]] || fail "--version '$v' is not HEAD"; }
rc=0; "$BIN" --housekeep "$HK" --jobs 0 --out "$T/x" 2>"$T/jobs" || rc=$?
(( rc == 2 )) || fail "--jobs 0: exit $rc, expected 2"
[[ $(wc -l <"$T/jobs") == 1 ]] || { cat "$T/jobs"; fail "--jobs 0: not one line"; }
grep -q -- "--jobs: must be >= 1, got 0" "$T/jobs" || { cat "$T/jobs"; fail "--jobs 0 message"; }
echo "PASS: --max-fallbacks 0 stops naming $DOWN (exit 1), --version '$v', --jobs 0 exit 2 in one line"
