#!/usr/bin/env bash
# Starts the offline model servers the LLM gateway talks to, on loopback only:
#   llama-server (completions/chat, the GGUF model)   on 127.0.0.1:${COCO_LLM_PORT:-18081}
#   embed_server.py (all-MiniLM-L6-v2 /v1/embeddings)  on 127.0.0.1:${COCO_EMBED_PORT:-18082}
# and waits. SIGTERM/SIGINT stop them all (the real llama-server binary is started directly,
# not through the llama-cpp-server wrapper, whose child would outlive it). If any server dies,
# the others are stopped and the script exits non-zero, so a supervisor can restart them.
#
# --only standin starts instead (--with-standin: as well) the stand-in for a hosted model (a REFERENCE, never a default;
# docs/llm.md): standin_server.py, the paper's MCQA prior answered from the Housekeep
# annotations at quality Q, on 127.0.0.1:${COCO_STANDIN_PORT:-18085} (model names
# annotator-standin, annotator-standin-q<Q>). Its table, $BUILD/standin/annotations.json
# ($BUILD = ${COCO_BUILD_DIR:-<repo>/build}), is (re)written by $BUILD/bin/coco_annotations
# when missing or older than the CSV (or the tool). It needs no venv (/usr/bin/python3).
#
#   modules/llm/model_servers/run_model_servers.sh [--llm-port P] [--embed-port P] [--model FILE]
#                                           [--only llm|embed|standin] [--with-standin] [--wait-ready]
#                                           [--standin-quality Q] [--standin-port P]
#                                           [--standin-seed S] [--housekeep CSV]
# Environment: COCO_VENV (default <repo>/.venv; installed: ~/.local/share/coco/venv), COCO_LLM_MODEL (GGUF file),
# COCO_LLM_THREADS (default 2), COCO_LLM_CTX (default 2048), COCO_BUILD_DIR (default
# <repo>/build), COCO_STANDIN_PORT (default 18085), COCO_HOUSEKEEP_CSV (default
# <repo>/../shared/housekeep/housekeep_rankings.csv).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
. "$ROOT/scripts/lib/coco_paths.sh"  # a build tree or an install (share/coco)
VENV="${COCO_VENV:-$(coco_default_venv "$ROOT")}"
LLM_PORT="${COCO_LLM_PORT:-18081}"
EMBED_PORT="${COCO_EMBED_PORT:-18082}"
MODEL="${COCO_LLM_MODEL:-$VENV/models/gemma-3-270m-q4_k_m.gguf}"
THREADS="${COCO_LLM_THREADS:-2}"
CTX="${COCO_LLM_CTX:-2048}"
STANDIN_PORT="${COCO_STANDIN_PORT:-18085}"
STANDIN_QUALITY=1.0
STANDIN_SEED=1
HOUSEKEEP_CSV="${COCO_HOUSEKEEP_CSV:-$ROOT/../shared/housekeep/housekeep_rankings.csv}"
BUILD="${COCO_BUILD_DIR:-$(coco_default_build "$ROOT")}"
ONLY=""
WITH_STANDIN=0  # --with-standin: the stand-in as well as the llm and embed servers
WAIT_READY=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --llm-port) LLM_PORT="$2"; shift 2 ;;
    --embed-port) EMBED_PORT="$2"; shift 2 ;;
    --model) MODEL="$2"; shift 2 ;;
    --only) ONLY="$2"; shift 2 ;;
    --with-standin) WITH_STANDIN=1; shift ;;
    "") shift ;;  # an empty launch-file substitution (${env:COCO_MODEL_SERVER_ARGS:-})
    --standin-quality) STANDIN_QUALITY="$2"; shift 2 ;;
    --standin-port) STANDIN_PORT="$2"; shift 2 ;;
    --standin-seed) STANDIN_SEED="$2"; shift 2 ;;
    --housekeep) HOUSEKEEP_CSV="$2"; shift 2 ;;
    --wait-ready) WAIT_READY=1; shift ;;
    *) echo "run_model_servers: unknown argument '$1'" >&2; exit 2 ;;
  esac
done
case "$ONLY" in
  ""|llm|embed|standin) ;;
  *) echo "run_model_servers: --only '$ONLY': expected llm, embed or standin" >&2; exit 2 ;;
esac

# Never reach out for weights or tokenizers at run time.
export HF_HUB_OFFLINE=1 TRANSFORMERS_OFFLINE=1 HF_DATASETS_OFFLINE=1

PY="$VENV/bin/python"
if [[ "$ONLY" == "standin" ]]; then
  [[ -x "$PY" ]] || PY=/usr/bin/python3  # the stand-in is standard-library Python
else
  [[ -x "$PY" ]] || { echo "run_model_servers: no venv at $VENV (run scripts/setup-llm.sh)" >&2; exit 1; }
fi

pids=()
stop_all() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap 'stop_all; exit 0' TERM INT
trap 'stop_all' EXIT

if [[ "$ONLY" == "" || "$ONLY" == "llm" ]]; then
  [[ -f "$MODEL" ]] || { echo "run_model_servers: model file $MODEL missing (run scripts/setup-llm.sh)" >&2; exit 1; }
  # Importing llama_cpp_bin also restores its shared-library symlinks.
  BIN="$("$PY" -c 'import llama_cpp_bin; print(llama_cpp_bin.get_binary_path())')"
  echo "run_model_servers: llama-server $MODEL on 127.0.0.1:$LLM_PORT"
  # --swa-full: Gemma 3 uses sliding-window attention, and without a full-size SWA cache
  # llama-server re-processes the whole prompt on every request; with it a request that shares
  # a prefix with the previous one (the LGBU system prompt, a cloze template) reuses the KV
  # cache: an LGBU prompt changed near its end went from 3.5 s to 0.35 s (docs/llm.md).
  "$BIN" --model "$MODEL" --host 127.0.0.1 --port "$LLM_PORT" --ctx-size "$CTX" \
    --threads "$THREADS" --parallel 1 --no-webui --log-disable --swa-full &
  pids+=($!)
fi
if [[ "$ONLY" == "" || "$ONLY" == "embed" ]]; then
  echo "run_model_servers: embed_server on 127.0.0.1:$EMBED_PORT"
  "$PY" "$ROOT/modules/llm/model_servers/embed_server.py" --host 127.0.0.1 --port "$EMBED_PORT" &
  pids+=($!)
fi
STANDIN=0
[[ "$ONLY" == "standin" || ( -z "$ONLY" && $WITH_STANDIN -eq 1 ) ]] && STANDIN=1
if [[ $STANDIN -eq 1 ]]; then
  TABLE="$BUILD/standin/annotations.json"
  TOOL="$BUILD/bin/coco_annotations"
  [[ -f "$HOUSEKEEP_CSV" ]] || { echo "run_model_servers: Housekeep CSV $HOUSEKEEP_CSV missing (--housekeep CSV)" >&2; exit 1; }
  if [[ ! -f "$TABLE" || "$TABLE" -ot "$HOUSEKEEP_CSV" || ( -x "$TOOL" && "$TABLE" -ot "$TOOL" ) ]]; then
    [[ -x "$TOOL" ]] || { echo "run_model_servers: $TOOL missing (cmake --build build --target coco_annotations)" >&2; exit 1; }
    mkdir -p "$BUILD/standin"
    "$TOOL" --housekeep "$HOUSEKEEP_CSV" --out "$TABLE" ||
      { echo "run_model_servers: coco_annotations failed for $HOUSEKEEP_CSV" >&2; exit 1; }
  fi
  echo "run_model_servers: standin_server (quality $STANDIN_QUALITY, seed $STANDIN_SEED, a reference) on 127.0.0.1:$STANDIN_PORT"
  "$PY" "$ROOT/modules/llm/model_servers/standin_server.py" --host 127.0.0.1 --port "$STANDIN_PORT" \
    --table "$TABLE" --quality "$STANDIN_QUALITY" --seed "$STANDIN_SEED" &
  pids+=($!)
fi

if [[ $WAIT_READY -eq 1 ]]; then
  for _ in $(seq 1 300); do
    ok=1
    if [[ "$ONLY" == "" || "$ONLY" == "llm" ]]; then
      curl -sf "http://127.0.0.1:$LLM_PORT/health" >/dev/null || ok=0
    fi
    if [[ "$ONLY" == "" || "$ONLY" == "embed" ]]; then
      curl -sf "http://127.0.0.1:$EMBED_PORT/health" >/dev/null || ok=0
    fi
    if [[ $STANDIN -eq 1 ]]; then
      curl -sf "http://127.0.0.1:$STANDIN_PORT/health" >/dev/null || ok=0
    fi
    [[ $ok -eq 1 ]] && { echo "run_model_servers: ready"; break; }
    for p in "${pids[@]}"; do
      kill -0 "$p" 2>/dev/null || { echo "run_model_servers: a server died while starting" >&2; exit 1; }
    done
    sleep 0.2
  done
fi

# Exit (and stop the others) as soon as any server exits.
set +e
wait -n "${pids[@]}"
rc=$?
echo "run_model_servers: a server exited (status $rc); stopping the others" >&2
exit $(( rc == 0 ? 1 : rc ))
