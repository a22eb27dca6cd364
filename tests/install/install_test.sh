#!/usr/bin/env bash
# Install the runtime into a temporary prefix, build a project against it with
# find_package(coco), run it, and run an installed binary on the installed config.
set -euo pipefail
SRC="${COCO_SOURCE_DIR:?}"
BUILD="${COCO_BUILD_DIR:?}"
TMP="$(mktemp -d /tmp/coco_install.XXXXXX)"
trap '[ -n "${KEEP:-}" ] || rm -rf "$TMP"' EXIT
cmake --install "$BUILD" --prefix "$TMP/prefix" --strip >"$TMP/install.log"
for f in lib/cmake/coco/cocoConfig.cmake lib/libcoco_estimator.a include/coco/estimator/session.h \
         include/coco_lcm/belief_t.hpp bin/coco_estimator bin/coco_planner share/coco/config/coco.yaml \
         share/coco/config/launch/sim.yaml share/coco/lcmtypes/belief_t.lcm share/coco/scripts/coco-launch \
         share/doc/coco-tamp/LICENSE share/doc/coco-tamp/THIRD_PARTY_NOTICES.md; do
  [ -e "$TMP/prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
for t in planner_node_probe coco_hsr_lcm_client; do
  [ ! -e "$TMP/prefix/bin/$t" ] || { echo "FAIL: test tool $t installed"; exit 1; }
done
cmake -S "$SRC/tests/install/consumer" -B "$TMP/consumer" -G Ninja \
  -DCMAKE_PREFIX_PATH="$TMP/prefix" -DCMAKE_BUILD_TYPE=Release >"$TMP/configure.log" 2>&1 ||
  { cat "$TMP/configure.log"; echo "FAIL: find_package(coco) consumer did not configure"; exit 1; }
cmake --build "$TMP/consumer" >"$TMP/build.log" 2>&1 || { tail -40 "$TMP/build.log"; echo "FAIL: consumer build"; exit 1; }
out="$("$TMP/consumer/coco_consumer")"
echo "consumer: $out"
# By hand: uniform rooms 1/2 each; the kitchen has one surface (table: 1/2 x 1 = 0.5), the
# living room two (bench: 1/2 x 1/2 = 0.25); DetectCost(0.5) with c_a = 8 is 16.
expect="rooms=2 surfaces=3 bel_table=0.5000 bel_bench=0.2500 detect_cost_table=16.0000 objects_on_wire=1"
[ "$out" = "$expect" ] || { echo "FAIL: expected '$expect'"; exit 1; }
# An installed binary on the installed data (paths in the config are relative to share/coco).
(cd "$TMP/prefix/share/coco" && "$TMP/prefix/bin/coco_render" --config config/coco.yaml \
   --layout config/scenarios/hsr_apartment.yaml --out "$TMP/apartment.png" 2>"$TMP/render.log") ||
  { cat "$TMP/render.log"; echo "FAIL: installed coco_render"; exit 1; }
[ -s "$TMP/apartment.png" ] || { echo "FAIL: no PNG from the installed coco_render"; exit 1; }
"$TMP/prefix/bin/coco_planner" --version
echo "install_test: ok"
