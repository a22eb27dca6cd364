# Prior candidates compared by coco_prior_eval --candidates (docs/priors.md): each row is the
# configured llm and prior sections with these overrides. Model servers: Gemma-3-270M (the
# offline default, 127.0.0.1:18081) and SmolLM2-135M (18084), both installed by setup, the
# second started with modules/llm/model_servers/run_model_servers.sh --only llm --model
# .venv/models/SmolLM2-135M-Instruct.Q4_1.gguf --llm-port 18084. (Qwen2.5-Coder-1.5B, measured
# once, comes only in an anonymous 1.1 GB package without a licence: setup does not install
# it, shared/docs/stack-notes.md.)
candidates:
  - name: base rate (train objects, no model)
    prior: {source: base_rate}
  - name: Gemma-270M cloze, zero-shot, calibrated
    llm: {prior_examples: 0, cloze_calibrate: true}
    prior: {source: model}
  - name: Gemma-270M cloze, zero-shot, uncalibrated
    llm: {prior_examples: 0, cloze_calibrate: false}
    prior: {source: model}
  - name: Gemma-270M cloze, 4 examples, calibrated
    llm: {prior_examples: 4, cloze_calibrate: true}
    prior: {source: model}
  - name: Gemma-270M cloze, 4 examples, uncalibrated
    llm: {prior_examples: 4, cloze_calibrate: false}
    prior: {source: model}
  - name: Gemma-270M lettered MCQA, 4 orders
    llm: {prior_mode: mcqa, mcqa_endpoint: completions, mcqa_orders: 4}
    prior: {source: model}
  - name: SmolLM2-135M cloze, 4 examples, uncalibrated
    llm: {completions_base_url: "http://127.0.0.1:18084/v1", model: smollm2-135m-instruct-q4_1, prior_examples: 4, cloze_calibrate: false}
    prior: {source: model}
  - name: Gemma-270M cloze, 4 examples, uncalibrated, x base rate (the earlier default)
    llm: {prior_examples: 4, cloze_calibrate: false}
    prior: {source: model_x_base_rate}