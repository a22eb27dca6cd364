#!/usr/bin/env bash
# The planner against Fast Downward on the tasks it searched (docs/planner.md, "Measured
# against Fast Downward"): runs benchmark episodes that export every plan request's task
# (coco_bench --export-tasks), then this planner's search, Fast Downward (A* + LM-cut and
# LAMA-first) and unified-planning's validator on each task (anchor.py).
#
#   bench/planner_anchor/run.sh --layouts 4r8s,6r12s --households 20 --seed 1 --out DIR
#
# Writes DIR/planner_anchor.csv (one row per task), DIR/planner_anchor_summary.csv,
# DIR/summary.md, DIR/planner_anchor.png; the tasks in DIR/tasks, the episodes in DIR/bench.
# Needs build/bin/coco_bench and coco_plan_task, and .venv with up-fast-downward and
# unified-planning (scripts/setup.sh). Exit 2 on bad usage, 1 if a step failed.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
usage() {
  echo "usage: $0 --layouts L[,L...] --households N --seed S --out DIR [--methods M,...]" \
       "[--jobs J] [--build DIR] [--config FILE] [--housekeep CSV]" >&2
  exit 2
}
LAYOUTS="" HOUSEHOLDS="" SEED="" OUT="" METHODS="baseline,mcqa_comodel" JOBS=2
BUILD="${COCO_BUILD_DIR:-$ROOT/build}" CONFIG="$ROOT/config/coco.yaml"
HOUSEKEEP="$ROOT/../shared/housekeep/housekeep_rankings.csv"
while [ $# -gt 0 ]; do
  case "$1" in
    --layouts) LAYOUTS="$2"; shift 2 ;;
    --households) HOUSEHOLDS="$2"; shift 2 ;;
    --seed) SEED="$2"; shift 2 ;;
    --out) OUT="$2"; shift 2 ;;
    --methods) METHODS="$2"; shift 2 ;;
    --jobs) JOBS="$2"; shift 2 ;;
    --build) BUILD="$2"; shift 2 ;;
    --config) CONFIG="$2"; shift 2 ;;
    --housekeep) HOUSEKEEP="$2"; shift 2 ;;
    -h|--help) usage ;;
    *) echo "$0: unknown argument '$1'" >&2; usage ;;
  esac
done
[ -n "$LAYOUTS" ] && [ -n "$HOUSEHOLDS" ] && [ -n "$SEED" ] && [ -n "$OUT" ] || usage
PY="$ROOT/.venv/bin/python"
"$PY" -c "import up_fast_downward, unified_planning" 2>/dev/null ||
  { echo "$0: .venv lacks up-fast-downward / unified-planning: run scripts/setup.sh" >&2; exit 1; }
for b in coco_bench coco_plan_task; do
  [ -x "$BUILD/bin/$b" ] || { echo "$0: $BUILD/bin/$b missing: ninja -C $BUILD $b" >&2; exit 1; }
done
if [ -e "$OUT/tasks" ]; then
  echo "$0: $OUT/tasks exists: give a new --out (the export does not resume)" >&2; exit 1
fi
mkdir -p "$OUT"
cd "$ROOT"  # config paths (domain, cache) are relative to the repository
t0=$SECONDS
# --jobs 1: the whole-request times (planning_s) are not shared with a second episode.
"$BUILD/bin/coco_bench" --housekeep "$HOUSEKEEP" --config "$CONFIG" --layouts "$LAYOUTS" \
  --problems "$HOUSEHOLDS" --seed "$SEED" --methods "$METHODS" --jobs 1 \
  --out "$OUT/bench" --export-tasks "$OUT/tasks" >"$OUT/bench.log" 2>&1 ||
  { tail -5 "$OUT/bench.log" >&2; echo "$0: coco_bench failed (log $OUT/bench.log)" >&2; exit 1; }
echo "run.sh: episodes exported in $(( SECONDS - t0 )) s" >&2
"$PY" "$ROOT/bench/planner_anchor/anchor.py" --tasks "$OUT/tasks" --out "$OUT" --build "$BUILD" \
  --config "$CONFIG" --jobs "$JOBS"
echo "run.sh: done in $(( SECONDS - t0 )) s" >&2
