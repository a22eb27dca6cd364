#!/usr/bin/env bash
# config/standin.yaml and config/bench.yaml are overlays stacked on config/coco.yaml (issue 34):
# each at most 30 lines. The stand-in overlay sets only llm and prior keys (so a stand-in row
# differs from a default row only in its model) and selects the paper's lettered MCQA; the
# bench overlay only the keys the generated households need. Every key either sets must exist
# in config/coco.yaml (an overlay cannot invent one; the C++ reader rejects it too).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
/usr/bin/python3 - "$ROOT/config/coco.yaml" "$ROOT/config/standin.yaml" "$ROOT/config/bench.yaml" <<'PY'
import sys, yaml
base_path, standin_path, bench_path = sys.argv[1:4]
base = yaml.safe_load(open(base_path))

def leaves(d, prefix=""):
    for k, v in d.items():
        if isinstance(v, dict):
            yield from leaves(v, prefix + k + ".")
        else:
            yield prefix + k

def lookup(d, dotted):
    for part in dotted.split("."):
        if not isinstance(d, dict) or part not in d:
            return None
        d = d[part]
    return d

for path, allowed in [(standin_path, {"llm", "prior"}),
                      (bench_path, {"estimator", "detect_cost", "prior"})]:
    lines = open(path).read().splitlines()
    assert len(lines) <= 30, f"{path}: {len(lines)} lines, an overlay has at most 30"
    doc = yaml.safe_load("\n".join(lines))
    extra = sorted(set(doc) - allowed)
    assert not extra, f"{path}: sets sections {extra}; only {sorted(allowed)} belong here"
    for key in leaves(doc):
        assert lookup(base, key) is not None, f"{path}: {key} is not a key of {base_path}"

llm = yaml.safe_load(open(standin_path))["llm"]
for key, want in [("prior_mode", "mcqa"), ("prior_examples", 0), ("mcqa_endpoint", "chat")]:
    assert llm[key] == want, f"standin llm.{key} = {llm[key]!r}, expected {want!r}"
assert llm["model"].startswith("annotator-standin"), llm["model"]
assert llm["mcqa_top_logprobs"] <= 20, "OpenAI allows top_logprobs <= 20"
print("PASS: config/standin.yaml and config/bench.yaml are overlays of config/coco.yaml keys;"
      " standin selects the stand-in's MCQA")
PY
