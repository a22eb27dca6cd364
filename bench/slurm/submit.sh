#!/usr/bin/env bash
# Submits a coco_bench sweep as a Slurm job array of N shards plus a merge job that runs
# after every shard succeeded (afterok). Prints "array=<id> merge=<id>" on stdout.
#
#   bench/slurm/submit.sh --shards N --out DIR [--servers node|standin|url] [--config OVERLAY]...
#       [--sbatch-args "..."] -- <coco_bench arguments: --housekeep CSV --methods ... --problems ...>
#
# --servers node (default): each task starts the offline model servers on its node on ports
# of its own; standin: the stand-in only (config/standin.yaml); url: the config's URLs (a shared
# server, e.g. a hosted model: set llm.completions_base_url and api_key_env). Every task runs
# with --max-fallbacks 0, so a task whose server does not answer fails and the merge does not
# run (afterok). --config stacks an overlay on config/coco.yaml (repeatable; docs/configuration.md).
# The binaries are COCO_BUILD_DIR's (default <repo>/build). docs/evaluation.md,
# "Slurm array job".
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
shards="" out="" servers="node" config="" extra=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --shards) shards="$2"; shift 2 ;;
    --out) out="$2"; shift 2 ;;
    --servers) servers="$2"; shift 2 ;;
    --config) config="${config:+$config:}$2"; shift 2 ;;
    --sbatch-args) extra="$2"; shift 2 ;;
    --) shift; break ;;
    *) echo "submit.sh: unknown argument '$1' (--shards N --out DIR [--servers ...] -- coco_bench args)" >&2; exit 2 ;;
  esac
done
[[ "$shards" =~ ^[1-9][0-9]*$ ]] || { echo "submit.sh: --shards must be >= 1" >&2; exit 2; }
[[ -n "$out" ]] || { echo "submit.sh: --out DIR is required" >&2; exit 2; }
[[ $# -gt 0 ]] || { echo "submit.sh: give the coco_bench arguments after --" >&2; exit 2; }
mkdir -p "$out/logs"
out="$(cd "$out" && pwd)"
BUILD="$(cd "${COCO_BUILD_DIR:-$ROOT/build}" 2>/dev/null && pwd)" ||
  { echo "submit.sh: no build directory ${COCO_BUILD_DIR:-$ROOT/build} (COCO_BUILD_DIR)" >&2; exit 2; }
[[ -x "$BUILD/bin/coco_bench" ]] || { echo "submit.sh: $BUILD/bin/coco_bench missing: build it first" >&2; exit 2; }
export COCO_REPO="$ROOT" COCO_BUILD_DIR="$BUILD" COCO_SWEEP_OUT="$out" COCO_BENCH_ARGS="$*" \
       COCO_CONFIG="$config" COCO_SERVERS="$servers"
# shellcheck disable=SC2086
array=$(sbatch --parsable --export=ALL --array=0-$((shards - 1)) $extra \
  --output="$out/logs/task_%a.log" "$ROOT/bench/slurm/coco_bench_task.sbatch")
array="${array%%;*}"
# shellcheck disable=SC2086
merge=$(sbatch --parsable --export=ALL --dependency=afterok:"$array" $extra \
  --output="$out/logs/merge.log" "$ROOT/bench/slurm/coco_bench_merge.sbatch")
echo "array=$array merge=${merge%%;*}"
