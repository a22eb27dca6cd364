# Prior calibration (docs/priors.md): p ~ model^a base^b within a group of options,
# mixed with uniform by w. Written by the fitting tool; `fit` says on what.
room:
  model_exponent: 0.096        # a: 0 ignores the model
  base_rate_exponent: 0.027    # b: < 0 divides by the train-split base rate
  uniform_weight: 0        # w: share of uniform
surface:
  model_exponent: 2.236        # a: 0 ignores the model
  base_rate_exponent: -0.975    # b: < 0 divides by the train-split base rate
  uniform_weight: 0.771        # w: share of uniform
shrink: 1   # lambda: final mix with uniform, chosen on val episodes
shrink_note: "chosen on val episodes: 20 households x 6 layouts, seed 2002, methods mcqa,mcqa_comodel; mean reduction 0.0 % against the methods without a prior (bench/quality/choose_shrink.py, levels 0,0.25,0.5,0.75,0.9,1)"
fit:
  world: benchmark
  split: "val"
  model: "gemma-3-270m-q4_k_m (cloze, examples 4)"
  command: "coco_bench --housekeep ../shared/housekeep/housekeep_rankings.csv --seed 1001 --problems 500 --fit-calibration config/priors/gemma_bench.yaml"
  room_questions: 3000
  surface_questions: 3000
  # mean log-likelihood of the true location per question [nats]
  room_ll: -1.735
  room_ll_model: -1.778
  room_ll_uniform: -1.736
  surface_ll: -2.759
  surface_ll_model: -2.889
  surface_ll_uniform: -2.792
