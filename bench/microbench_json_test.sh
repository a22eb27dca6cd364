#!/bin/bash
# microbench_json (label unit): coco_microbench --benchmark_format=json writes valid JSON on
# stdout, with the benchmark in it. Logs (spdlog) must go to stderr: they used to be printed on
# stdout, in the middle of the JSON (the estimator logs while it is benchmarked).
#
#   COCO_BUILD_DIR=build bench/microbench_json_test.sh
#
# --benchmark_min_time takes plain seconds in the Debian Google Benchmark (1.7.1); 1.8 also
# accepts "0.01s".
set -u
: "${COCO_BUILD_DIR:=build}"
BIN="$COCO_BUILD_DIR/bin/coco_microbench"
if [[ ! -x "$BIN" ]]; then
  echo "missing $BIN: ninja -C $COCO_BUILD_DIR coco_microbench"
  exit 1
fi
cd "${COCO_SOURCE_DIR:-$(dirname "$0")/..}" || exit 1
OUT="$(mktemp)" ERR="$(mktemp)"
trap 'rm -f "$OUT" "$ERR"' EXIT
"$BIN" --benchmark_filter=EstimatorUpdate --benchmark_format=json --benchmark_min_time=0.01 \
  >"$OUT" 2>"$ERR"
rc=$?
echo "coco_microbench exit $rc: $(wc -c <"$OUT") bytes on stdout, $(wc -l <"$ERR") lines on stderr"
head -n 3 "$ERR" | sed 's/^/    [stderr] /'
if ((rc != 0)); then
  cat "$ERR"
  echo "FAIL: coco_microbench exited with $rc"
  exit 1
fi
/usr/bin/python3 - "$OUT" <<'PY'
import json, sys
text = open(sys.argv[1]).read()
try:
    doc = json.loads(text)
except json.JSONDecodeError as e:
    lines = text.splitlines()
    bad = lines[e.lineno - 1] if 0 < e.lineno <= len(lines) else ""
    print(f"FAIL: stdout is not JSON ({e}); line {e.lineno}: {bad[:160]}")
    sys.exit(1)
names = [b.get("name", "") for b in doc.get("benchmarks", [])]
print("benchmarks: " + ", ".join(names))
if not any(n.startswith("BM_EstimatorUpdate") for n in names):
    print("FAIL: BM_EstimatorUpdate is not in the JSON")
    sys.exit(1)
for b in doc["benchmarks"]:
    if b.get("name", "").startswith("BM_EstimatorUpdate"):
        print(f"  {b['name']}: {b.get('real_time', 0):.1f} {b.get('time_unit', '')} real, "
              f"{b.get('iterations', 0)} iterations")
print("PASS")
PY
