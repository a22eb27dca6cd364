#!/usr/bin/env bash
# Starts the offline model servers the LLM gateway talks to, on loopback only:
#   llama-server (completions/chat, the GGUF model)   on 127.0.0.1:${COCO_LLM_PORT:-18081}
#   embed_server.py (all-MiniLM-L6-v2 /v1/embeddings)  on 127.0.0.1:${COCO_EMBED_PORT:-18082}
# and waits. SIGTERM/SIGINT stop both (the real llama-server binary is started directly, not
# through the llama-cpp-server wrapper, whose child would outlive it). If either server dies,
# the other is stopped and the script exits non-zero, so a supervisor can restart the pair.
#
#   modules/llm/server/run_model_servers.sh [--llm-port P] [--embed-port P] [--model FILE]
#                                           [--only llm|embed] [--wait-ready]
# Environment: COCO_VENV (default <repo>/.venv), COCO_LLM_MODEL (GGUF file),
# COCO_LLM_THREADS (default 2), COCO_LLM_CTX (default 2048).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)"
VENV="${COCO_VENV:-$ROOT/.venv}"
LLM_PORT="${COCO_LLM_PORT:-18081}"
EMBED_PORT="${COCO_EMBED_PORT:-18082}"
MODEL="${COCO_LLM_MODEL:-$VENV/models/gemma-3-270m-q4_k_m.gguf}"
THREADS="${COCO_LLM_THREADS:-2}"
CTX="${COCO_LLM_CTX:-2048}"
ONLY=""
WAIT_READY=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --llm-port) LLM_PORT="$2"; shift 2 ;;
    --embed-port) EMBED_PORT="$2"; shift 2 ;;
    --model) MODEL="$2"; shift 2 ;;
    --only) ONLY="$2"; shift 2 ;;
    --wait-ready) WAIT_READY=1; shift ;;
    *) echo "run_model_servers: unknown argument '$1'" >&2; exit 2 ;;
  esac
done

# Never reach out for weights or tokenizers at run time.
export HF_HUB_OFFLINE=1 TRANSFORMERS_OFFLINE=1 HF_DATASETS_OFFLINE=1

PY="$VENV/bin/python"
[[ -x "$PY" ]] || { echo "run_model_servers: no venv at $VENV (run scripts/setup-llm.sh)" >&2; exit 1; }

pids=()
stop_all() {
  for p in "${pids[@]}"; do kill -TERM "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
}
trap 'stop_all; exit 0' TERM INT
trap 'stop_all' EXIT

if [[ "$ONLY" != "embed" ]]; then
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
if [[ "$ONLY" != "llm" ]]; then
  echo "run_model_servers: embed_server on 127.0.0.1:$EMBED_PORT"
  "$PY" "$ROOT/modules/llm/server/embed_server.py" --host 127.0.0.1 --port "$EMBED_PORT" &
  pids+=($!)
fi

if [[ $WAIT_READY -eq 1 ]]; then
  for _ in $(seq 1 300); do
    ok=1
    [[ "$ONLY" == "embed" ]] || curl -sf "http://127.0.0.1:$LLM_PORT/health" >/dev/null || ok=0
    [[ "$ONLY" == "llm" ]] || curl -sf "http://127.0.0.1:$EMBED_PORT/health" >/dev/null || ok=0
    [[ $ok -eq 1 ]] && { echo "run_model_servers: ready"; break; }
    for p in "${pids[@]}"; do
      kill -0 "$p" 2>/dev/null || { echo "run_model_servers: a server died while starting" >&2; exit 1; }
    done
    sleep 0.2
  done
fi

# Exit (and stop the other) as soon as either server exits.
set +e
wait -n "${pids[@]}"
rc=$?
echo "run_model_servers: a server exited (status $rc); stopping the other" >&2
exit $(( rc == 0 ? 1 : rc ))
