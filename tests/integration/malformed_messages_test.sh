#!/usr/bin/env bash
# integration: malformed and wrong-type messages on every channel must not crash any node;
# each node counts them in its heartbeat (decode_errors) and keeps running.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="${COCO_BUILD_DIR:-$ROOT/build}"
rm -rf "$BUILD/state/garbage"; mkdir -p "$BUILD/state/garbage"
out="$BUILD/artifacts/malformed_messages.log"
mkdir -p "$(dirname "$out")"
set +e
"$ROOT/scripts/coco-launch" "$ROOT/config/launch/garbage.yaml" --isolated --build-dir "$BUILD" >"$out" 2>&1
code=$?
set -e
grep -E '^ *garbage +[|]' "$out" | sed -E 's/^ *garbage +[|] //'
grep -E 'exited|gave up|signal' "$out" | grep -v "garbage" || true
if [ "$code" != 0 ]; then echo "FAIL (exit $code); see $out"; exit 1; fi
echo "PASS"
