# Prior candidates compared by coco_prior_eval --candidates (docs/priors.md): each row is the
# configured llm section with these overrides. Model servers: Gemma-3-270M (the offline
# default, 127.0.0.1:18081), Qwen2.5-Coder-1.5B-Instruct (18083) and SmolLM2-135M (18084), each
# started with modules/llm/model_servers/run_model_servers.sh --only llm --model FILE --llm-port P.
candidates:
  - name: base rate (train objects, no model)
    llm: {prior_source: base_rate}
  - name: Gemma-270M cloze, zero-shot, calibrated
    llm: {prior_source: model, prior_examples: 0, cloze_calibrate: true}
  - name: Gemma-270M cloze, zero-shot, uncalibrated
    llm: {prior_source: model, prior_examples: 0, cloze_calibrate: false}
  - name: Gemma-270M cloze, 4 examples, calibrated
    llm: {prior_source: model, prior_examples: 4, cloze_calibrate: true}
  - name: Gemma-270M cloze, 4 examples, uncalibrated
    llm: {prior_source: model, prior_examples: 4, cloze_calibrate: false}
  - name: Gemma-270M lettered MCQA, 4 orders
    llm: {prior_source: model, prior_mode: mcqa, mcqa_endpoint: completions, mcqa_orders: 4}
  - name: Qwen2.5-Coder-1.5B cloze, zero-shot, calibrated
    llm: {prior_source: model, completions_base_url: "http://127.0.0.1:18083/v1", model: qwen2.5-coder-1.5b-instruct-q4_k_m, prior_examples: 0, cloze_calibrate: true}
  - name: Qwen2.5-Coder-1.5B cloze, 4 examples, calibrated
    llm: {prior_source: model, completions_base_url: "http://127.0.0.1:18083/v1", model: qwen2.5-coder-1.5b-instruct-q4_k_m, prior_examples: 4, cloze_calibrate: true}
  - name: Qwen2.5-Coder-1.5B cloze, 4 examples, uncalibrated
    llm: {prior_source: model, completions_base_url: "http://127.0.0.1:18083/v1", model: qwen2.5-coder-1.5b-instruct-q4_k_m, prior_examples: 4, cloze_calibrate: false}
  - name: SmolLM2-135M cloze, 4 examples, uncalibrated
    llm: {prior_source: model, completions_base_url: "http://127.0.0.1:18084/v1", model: smollm2-135m-instruct-q4_1, prior_examples: 4, cloze_calibrate: false}
  - name: Gemma-270M cloze, 4 examples, uncalibrated, x base rate (the default)
    llm: {prior_source: model_x_base_rate, prior_examples: 4, cloze_calibrate: false}
  - name: Qwen2.5-Coder-1.5B cloze, 4 examples, uncalibrated, x base rate (weights fitted on val)
    llm: {prior_source: model_x_base_rate, completions_base_url: "http://127.0.0.1:18083/v1", model: qwen2.5-coder-1.5b-instruct-q4_k_m, prior_examples: 4, cloze_calibrate: false, prior_room_weights: [0.2, 0.8], prior_surface_weights: [0.0, 0.9]}
