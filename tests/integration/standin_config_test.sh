#!/usr/bin/env bash
# config/standin.yaml is config/coco.yaml with another llm section: every other top-level
# section must be identical (so a stand-in row differs from a default row only in its model),
# and its llm section must select the paper's lettered MCQA on the stand-in.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
/usr/bin/python3 - "$ROOT/config/coco.yaml" "$ROOT/config/standin.yaml" <<'PY'
import sys, yaml
a = yaml.safe_load(open(sys.argv[1])); b = yaml.safe_load(open(sys.argv[2]))
bad = [k for k in sorted(set(a) | set(b)) if k != "llm" and a.get(k) != b.get(k)]
assert not bad, f"config/standin.yaml differs from config/coco.yaml outside llm: {bad}"
llm = b["llm"]
for key, want in [("prior_mode", "mcqa"), ("prior_examples", 0), ("mcqa_endpoint", "chat")]:
    assert llm[key] == want, f"standin llm.{key} = {llm[key]!r}, expected {want!r}"
assert llm["model"].startswith("annotator-standin"), llm["model"]
assert llm["mcqa_top_logprobs"] <= 20, "OpenAI allows top_logprobs <= 20"
print("PASS: config/standin.yaml = config/coco.yaml outside llm; llm selects the stand-in's MCQA")
PY
