#!/usr/bin/env bash
# The detect cost scale c_a on the HSR apartment scene (docs/planner.md, "The detect cost scale
# c_a"): the four methods of the paper's Sec. IV-B at every c_a, default config otherwise.
# Writes OUT/ca<N>/episodes.csv; then `scripts/docs/collect_data.sh` does not apply (nested
# sets): copy with `bench/sweep/c_a_apartment.sh --collect OUT`, which writes
# docs/data/apartment_c_a/ca<N>/episodes.csv.gz and its README.md. Seconds per value.
#
#   bench/sweep/c_a_apartment.sh [OUT]             # default OUT build/artifacts/apartment_c_a
#   bench/sweep/c_a_apartment.sh --collect [OUT]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
COLLECT=0
if [ "${1:-}" = "--collect" ]; then COLLECT=1; shift; fi
O="${1:-build/artifacts/apartment_c_a}"
VALUES="${COCO_C_A_VALUES:-3 4 5 6 7 8 10 12}"
D="$ROOT/docs/data/apartment_c_a"
if [ "$COLLECT" = 1 ]; then
  rm -rf "$D"; mkdir -p "$D"
  for v in $VALUES; do
    [ -f "$O/ca$v/episodes.csv" ] || { echo "c_a_apartment: $O/ca$v/episodes.csv missing" >&2; exit 1; }
    mkdir -p "$D/ca$v"; gzip -9 -n -c "$O/ca$v/episodes.csv" > "$D/ca$v/episodes.csv.gz"
  done
  cat > "$D/README.md" <<EOT
# docs/data/apartment_c_a

coco_bench's episodes.csv of the HSR apartment scene per detect cost scale c_a (ca<N>/, gzip -9).

- Made by: \`bench/sweep/c_a_apartment.sh\`, i.e. per c_a in $VALUES: \`$(cat "$O/command" 2>/dev/null || echo '?')\`
- Commit: $(cat "$O/commit" 2>/dev/null || echo '?')
- Date: $(date -u -r "$O/commit" +%Y-%m-%d 2>/dev/null || echo '?')
- Machine: $(nproc)-vCPU $(uname -m) VM, $(free -g | awk '/Mem:/ {print $2}') GiB, $(. /etc/os-release; echo "$PRETTY_NAME")

docs/planner.md's c_a table reads it (scripts/docs/gen_docs.py, block \`c_a apartment_c_a\`).
EOT
  echo "c_a_apartment: $D" >&2
  exit 0
fi
B="${COCO_BUILD_DIR:-build}/bin/coco_bench"
mkdir -p "$O"
git rev-parse --short HEAD > "$O/commit"
cmd='coco_bench --config config/coco.yaml --config OVERLAY(detect_cost.c_a) --scenario config/scenarios/hsr_apartment.yaml --methods baseline,comodel,mcqa,mcqa_comodel'
echo "$cmd" > "$O/command"
for v in $VALUES; do
  printf 'detect_cost:\n  c_a: %s\n' "$v" > "$O/c_a_$v.yaml"
  rm -rf "$O/ca$v"
  "$B" --config config/coco.yaml --config "$O/c_a_$v.yaml" \
    --scenario config/scenarios/hsr_apartment.yaml --methods baseline,comodel,mcqa,mcqa_comodel \
    --out "$O/ca$v" >/dev/null 2>"$O/ca$v.log" || { echo "c_a_apartment: c_a = $v failed: $O/ca$v.log" >&2; exit 1; }
  echo "c_a_apartment: c_a = $v done" >&2
done
