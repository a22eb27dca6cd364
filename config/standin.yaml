# config/standin.yaml: the stand-in for a hosted model (THE ANNOTATORS BEHIND THE OPENAI API: a
# reference, never a default; docs/llm.md), an overlay of config/coco.yaml. The paper's
# lettered MCQA and LGBU through the real protocol. Start the server with
#   modules/llm/model_servers/run_model_servers.sh --only standin
# The model name carries the quality (annotator-standin-q0.50 asks one server for 0.5), so
# cached answers never mix; a calibration is checked against it when loaded.
llm:
  completions_base_url: "http://127.0.0.1:18085/v1"
  model: "annotator-standin-q1.00"   # quality 1: the annotators themselves
  prior_examples: 0                  # the paper: zero-shot
  prior_mode: mcqa                   # the paper: lettered options, letter logprobs
  mcqa_orders: 4                     # cyclic option orders averaged (Sec. III-A)
  mcqa_top_logprobs: 20              # OpenAI allows <= 20
  mcqa_endpoint: chat
  lgbu_mode: mcqa                    # the paper; answered from the annotators and the observation
prior:
  calibration:
    housekeep: config/priors/standin_q1_housekeep.yaml
    benchmark: config/priors/standin_q1_bench.yaml
