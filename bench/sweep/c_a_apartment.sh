#!/usr/bin/env bash
# The detect cost scale c_a on the HSR apartment scene (docs/planner.md, "The detect cost scale
# c_a"): the four methods of the paper's Sec. IV-B at every c_a, default config otherwise.
# Writes OUT/apartment_c_a/ca<N>/ (coco_bench's --out) with ca<N>.cmd, .commit and .log beside
# it, the layout of bench/sweep/rerun.sh's steps; --collect copies them with
# scripts/docs/collect_data.sh into docs/data/apartment_c_a/ca<N>/ (episodes.csv.gz and
# README.md). Seconds per value.
#
#   bench/sweep/c_a_apartment.sh [OUT]             # default OUT build/artifacts
#   bench/sweep/c_a_apartment.sh --collect [OUT]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
COLLECT=0
if [ "${1:-}" = "--collect" ]; then COLLECT=1; shift; fi
O="${1:-build/artifacts}"
VALUES="${COCO_C_A_VALUES:-3 4 5 6 7 8 10 12}"
if [ "$COLLECT" = 1 ]; then
  rm -rf "$ROOT/docs/data/apartment_c_a"
  names=(); for v in $VALUES; do names+=("apartment_c_a/ca$v"); done
  COCO_COLLECT_BY="bench/sweep/c_a_apartment.sh" exec scripts/docs/collect_data.sh "$O" "${names[@]}"
fi
B="${COCO_BUILD_DIR:-build}/bin/coco_bench"
R="$O/apartment_c_a"; mkdir -p "$R"
for v in $VALUES; do
  printf 'detect_cost:\n  c_a: %s\n' "$v" > "$R/c_a_$v.yaml"
  rm -rf "$R/ca$v"
  args=(--config config/coco.yaml --config "$R/c_a_$v.yaml"
        --scenario config/scenarios/hsr_apartment.yaml --methods baseline,comodel,mcqa,mcqa_comodel)
  git rev-parse --short HEAD > "$R/ca$v.commit"
  echo "coco_bench ${args[*]} --out $R/ca$v  # c_a_$v.yaml: detect_cost.c_a = $v" > "$R/ca$v.cmd"
  "$B" "${args[@]}" --out "$R/ca$v" >/dev/null 2>"$R/ca$v.log" ||
    { echo "c_a_apartment: c_a = $v failed: $R/ca$v.log" >&2; exit 1; }
  echo "c_a_apartment: c_a = $v done" >&2
done
