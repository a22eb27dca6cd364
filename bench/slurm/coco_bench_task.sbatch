#!/usr/bin/env bash
#SBATCH --job-name=coco_bench
#SBATCH --cpus-per-task=2
#SBATCH --time=04:00:00
# One array task of a coco_bench sweep: shard $SLURM_ARRAY_TASK_ID of $SLURM_ARRAY_TASK_COUNT,
# into $COCO_SWEEP_OUT/shard_<i>, with an LLM cache of its own ($COCO_SWEEP_OUT/cache/shard_<i>.sqlite;
# the merge job joins them). Submitted by bench/slurm/submit.sh, which sets:
#   COCO_REPO        the repository (with .venv)
#   COCO_BUILD_DIR   its build directory (default $COCO_REPO/build)
#   COCO_SWEEP_OUT   the output root (on a file system every node sees)
#   COCO_BENCH_ARGS  the sweep's coco_bench arguments (--housekeep ... --methods ... --problems ...)
#   COCO_CONFIG      overlays stacked on config/coco.yaml, ':'-separated (e.g. config/standin.yaml)
#   COCO_SERVERS     where the models are: "node" (start modules/llm/model_servers/run_model_servers.sh
#                    on this node on ports of this task's own), "standin" (the same for the
#                    stand-in only), or "url" (use the config's URLs: a shared server)
#   COCO_MAX_FALLBACKS  coco_bench --max-fallbacks (default 0: a task whose server does not
#                    answer fails instead of writing fallback rows)
set -euo pipefail
: "${COCO_REPO:?}" "${COCO_SWEEP_OUT:?}" "${COCO_BENCH_ARGS:?}"
I="${SLURM_ARRAY_TASK_ID:?not an array task}"
N="${SLURM_ARRAY_TASK_COUNT:?}"
CONFIG_ARGS=(--config config/coco.yaml)
IFS=: read -r -a overlays <<<"${COCO_CONFIG:-}"
for f in "${overlays[@]}"; do [[ -z "$f" ]] || CONFIG_ARGS+=(--config "$f"); done
cd "$COCO_REPO"
BIN="${COCO_BUILD_DIR:-$COCO_REPO/build}/bin"
OUT="$COCO_SWEEP_OUT"
mkdir -p "$OUT/cache" "$OUT/configs" "$OUT/logs"
CFG="$OUT/configs/shard_$I.yaml"
# Ports of this task's own (two tasks on one node must not share a server).
BASEPORT=$(( 20000 + 10 * (I % 1000) ))
LLM_PORT=$BASEPORT EMBED_PORT=$((BASEPORT + 1)) STANDIN_PORT=$((BASEPORT + 2))
servers=""
# This task's own overlay, stacked last: its ports and its cache.
case "${COCO_SERVERS:-node}" in
  node)
    printf 'llm:\n  completions_base_url: "http://127.0.0.1:%d/v1"\n  embeddings_base_url: "http://127.0.0.1:%d/v1"\n  cache_path: "%s"\n' \
      $LLM_PORT $EMBED_PORT "$OUT/cache/shard_$I.sqlite" >"$CFG"
    modules/llm/model_servers/run_model_servers.sh --llm-port $LLM_PORT --embed-port $EMBED_PORT --wait-ready \
      >"$OUT/logs/servers_$I.log" 2>&1 &
    servers=$! ;;
  standin)
    printf 'llm:\n  completions_base_url: "http://127.0.0.1:%d/v1"\n  cache_path: "%s"\n' \
      $STANDIN_PORT "$OUT/cache/shard_$I.sqlite" >"$CFG"
    modules/llm/model_servers/run_model_servers.sh --only standin --standin-port $STANDIN_PORT --wait-ready \
      >"$OUT/logs/servers_$I.log" 2>&1 &
    servers=$! ;;
  url)
    printf 'llm:\n  cache_path: "%s"\n' "$OUT/cache/shard_$I.sqlite" >"$CFG" ;;
  *) echo "coco_bench_task: COCO_SERVERS must be node, standin or url" >&2; exit 2 ;;
esac
trap '[[ -n "$servers" ]] && kill -TERM "$servers" 2>/dev/null; wait 2>/dev/null || true' EXIT
if [[ -n "$servers" ]]; then  # wait (bounded) until the servers this task started answer
  ports=(); [[ "${COCO_SERVERS:-node}" == node ]] && ports=($LLM_PORT $EMBED_PORT) || ports=($STANDIN_PORT)
  for _ in $(seq 1 600); do
    ok=1; for p in "${ports[@]}"; do curl -sf "http://127.0.0.1:$p/health" >/dev/null || ok=0; done
    (( ok )) && break
    kill -0 "$servers" 2>/dev/null || { echo "coco_bench_task: the model servers died; $OUT/logs/servers_$I.log" >&2; exit 1; }
    sleep 0.5
  done
fi
# shellcheck disable=SC2086
"$BIN"/coco_bench $COCO_BENCH_ARGS "${CONFIG_ARGS[@]}" --config "$CFG" --shard "$I/$N" \
  --max-fallbacks "${COCO_MAX_FALLBACKS:-0}" --out "$OUT/shard_$I"
