# config/standin_q05.yaml: the stand-in at quality 0.5 (a reference, never a default), an
# overlay stacked after config/standin.yaml: half the answers are the annotators', half a
# random class's (docs/llm.md). Its calibration is fitted for generated households only
# (bench/sweep/fit_standin_q05.sh), so it serves coco_bench (config/bench.yaml), not a home.
llm:
  model: "annotator-standin-q0.50"
prior:
  calibration:
    benchmark: config/priors/standin_q05_bench.yaml
