# Prior calibration (docs/priors.md): p ~ model^a base^b within a group of options,
# mixed with uniform by w. Written by the fitting tool; `fit` says on what.
room:
  model_exponent: 0.131        # a: 0 ignores the model
  base_rate_exponent: 0.025    # b: < 0 divides by the train-split base rate
  uniform_weight: 0        # w: share of uniform
surface:
  model_exponent: 2.525        # a: 0 ignores the model
  base_rate_exponent: -1.338    # b: < 0 divides by the train-split base rate
  uniform_weight: 0.777        # w: share of uniform
fit:
  world: benchmark
  split: "val"
  model: "gemma-3-270m-q4_k_m (cloze, examples 4)"
  command: "coco_bench --housekeep ../shared/housekeep/housekeep_rankings.csv --seed 1001 --problems 500 --fit-calibration config/priors/gemma_bench.yaml"
  room_questions: 3000
  surface_questions: 3000
  # mean log-likelihood of the true location per question [nats]
  room_ll: -1.751
  room_ll_model: -1.794
  room_ll_uniform: -1.752
  surface_ll: -1.024
  surface_ll_model: -1.092
  surface_ll_uniform: -1.04
