#!/usr/bin/env bash
# Cold LLM questions over a bad link: what a new home costs the robot when its model server sits
# behind a lossy, delayed network (the chaos soak's link, docs/reliability.md).
#
#   bench/network/llm_link.sh [--objects N] [--repeat R] [--loss-pct P] [--delay-ms D] [--jitter-ms J] [LABEL=]BUILD_DIR...
#
# For each link (clean, then the bad one) and each build, in a private network namespace (root;
# loopback only, nothing leaves the machine): Gemma's llama-server on the namespace's loopback,
# iptables loss and coco_netem delay on it, and `coco_prior_eval --split val --objects N
# --skip-toggle` with a fresh cache, so every question is an HTTP call; one warm-up run first
# (the model's first answers are slow), then R runs per build, the builds alternating. Prints
# one table row per (link, build) on stdout: HTTP calls per run, the median first-pass seconds
# per question as coco_prior_eval measures it (its start-up excluded), the runs' values, and
# fallbacks. Logs go to stderr. Give two builds (before / after a change) to compare them;
# LABEL names a build in the table (default: its folder).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
OBJECTS=10; REPEAT=3; LOSS=10; DELAY=50; JITTER=20; BUILDS=()
while [ $# -gt 0 ]; do
  case "$1" in
    --objects) OBJECTS="$2"; shift 2 ;;
    --repeat) REPEAT="$2"; shift 2 ;;
    --loss-pct) LOSS="$2"; shift 2 ;;
    --delay-ms) DELAY="$2"; shift 2 ;;
    --jitter-ms) JITTER="$2"; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    -*) echo "llm_link: unknown option $1" >&2; exit 2 ;;
    *=*) BUILDS+=("${1%%=*}=$(cd "${1#*=}" && pwd)"); shift ;;
    *) BUILDS+=("$(cd "$1" && pwd)"); shift ;;
  esac
done
[ "${#BUILDS[@]}" -gt 0 ] || BUILDS=("${COCO_BUILD_DIR:-$ROOT/build}")
for i in "${!BUILDS[@]}"; do case "${BUILDS[$i]}" in *=*) ;; *) BUILDS[$i]="${BUILDS[$i]}=${BUILDS[$i]}" ;; esac; done
[ "$(id -u)" = 0 ] || { echo "llm_link: needs root (a private network namespace with iptables)" >&2; exit 2; }
HK="${COCO_HOUSEKEEP_CSV:-$ROOT/../shared/housekeep/housekeep_rankings.csv}"
[ -f "$HK" ] || { echo "llm_link: no Housekeep CSV at $HK (COCO_HOUSEKEEP_CSV)" >&2; exit 2; }
for lb in "${BUILDS[@]}"; do
  b="${lb#*=}"
  for t in coco_prior_eval coco_netem; do
    [ -x "$b/bin/$t" ] || { echo "llm_link: $b/bin/$t not built" >&2; exit 2; }
  done
done
TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
echo "| link | build | HTTP calls per run | s / question (median) | runs | fallbacks |"
echo "|---|---|---|---|---|---|"
unshare -n -- /bin/bash -c '
  set -euo pipefail
  ROOT="$1" HK="$2" TMP="$3" OBJECTS="$4" LOSS="$5" DELAY="$6" JITTER="$7" REPEAT="$8"; shift 8
  ip link set lo up
  COCO_BUILD_DIR="${1#*=}" "$ROOT/modules/llm/model_servers/run_model_servers.sh" --only llm --wait-ready >&2 &
  SERVERS=$!
  trap "kill -TERM $SERVERS 2>/dev/null; wait $SERVERS 2>/dev/null || true" EXIT
  for _ in $(seq 600); do
    curl -s -o /dev/null --noproxy "*" http://127.0.0.1:18081/health && break; sleep 0.2
  done
  once() {  # LABEL=BUILD -> "seconds_per_question http_calls fallbacks"
    local out
    out="$("${1#*=}/bin/coco_prior_eval" --housekeep "$HK" --split val --objects "$OBJECTS" --skip-toggle \
           --cache "$TMP/cache_$RANDOM$RANDOM.sqlite" --config "$ROOT/config/coco.yaml" 2>"$TMP/eval.err")" ||
      { cat "$TMP/eval.err" >&2; exit 1; }
    sed -nE "s/^seconds_per_question: ([0-9.]+) first pass \(([0-9]+) HTTP calls\).*/\1 \2/p" <<<"$out" | head -n 1 | tr "\n" " "
    sed -nE "s/^fallbacks: ([0-9]+).*/\1/p" <<<"$out" | head -n 1
  }
  link() {  # LABEL BUILD...
    local label="$1"; shift
    declare -A runs calls fb
    for r in $(seq "$REPEAT"); do
      for b in "$@"; do
        read -r s c f < <(once "$b")
        echo "llm_link: $label, ${b%%=*}, run $r: $s s per question, $c calls, $f fallbacks" >&2
        runs[$b]="${runs[$b]:-} $s"; calls[$b]="$c"; fb[$b]=$(( ${fb[$b]:-0} + f ))
      done
    done
    for b in "$@"; do
      med=$(tr " " "\n" <<<"${runs[$b]}" | grep . | sort -g | awk "{ v[NR] = \$1 } END { print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2 }")
      echo "| $label | ${b%%=*} | ${calls[$b]} | $med |${runs[$b]} | ${fb[$b]} |"
    done
  }
  once "$1" >/dev/null  # warm-up
  link clean "$@"
  iptables -w -A INPUT -i lo -m statistic --mode random --probability "$(awk -v p="$LOSS" "BEGIN { print p / 100 }")" -j DROP
  iptables -w -A INPUT -i lo -j NFQUEUE --queue-num 0 --queue-bypass
  "${1#*=}/bin/coco_netem" --queue 0 --delay-ms "$DELAY" --jitter-ms "$JITTER" --seed 1 --stats-period-s 60 >"$TMP/netem.txt" 2>&2 &
  NETEM=$!
  trap "kill -TERM $NETEM $SERVERS 2>/dev/null; wait $SERVERS 2>/dev/null || true" EXIT
  sleep 0.5
  link "loss ${LOSS} %, ${DELAY} +- ${JITTER} ms" "$@"
' sh "$ROOT" "$HK" "$TMP" "$OBJECTS" "$LOSS" "$DELAY" "$JITTER" "$REPEAT" "${BUILDS[@]}"
