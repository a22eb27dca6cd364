#!/usr/bin/env bash
#SBATCH --job-name=coco_bench_merge
#SBATCH --cpus-per-task=1
#SBATCH --time=00:30:00
# The merge job of a coco_bench array (submitted by bench/slurm/submit.sh with
# --dependency=afterok:<array>): the shards' episodes into $COCO_SWEEP_OUT/merged (summary.md,
# summary.csv, paired.csv, figures) and their LLM caches into $COCO_SWEEP_OUT/cache/merged.sqlite
# (coco_llm_cache export / import), which the next sweep can start from.
set -euo pipefail
: "${COCO_REPO:?}" "${COCO_SWEEP_OUT:?}"
cd "$COCO_REPO"
BIN="${COCO_BUILD_DIR:-$COCO_REPO/build}/bin"
OUT="$COCO_SWEEP_OUT"
shopt -s nullglob
shards=("$OUT"/shard_*)
(( ${#shards[@]} > 0 )) || { echo "coco_bench_merge: no shard_* in $OUT" >&2; exit 1; }
"$BIN"/coco_bench merge "${shards[@]}" --out "$OUT/merged"
for db in "$OUT"/cache/shard_*.sqlite; do
  "$BIN"/coco_llm_cache --db "$db" export "$OUT/cache/export.jsonl"
  "$BIN"/coco_llm_cache --db "$OUT/cache/merged.sqlite" import "$OUT/cache/export.jsonl"
done
rm -f "$OUT/cache/export.jsonl"
echo "coco_bench_merge: $OUT/merged/summary.md; cache $OUT/cache/merged.sqlite"
