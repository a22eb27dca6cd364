# Prior calibration (docs/priors.md): p ~ model^a base^b within a group of options,
# mixed with uniform by w. Written by the fitting tool; `fit` says on what.
room:
  model_exponent: 8        # a: 0 ignores the model
  base_rate_exponent: -4    # b: < 0 divides by the train-split base rate
  uniform_weight: 0.929        # w: share of uniform
surface:
  model_exponent: 1.424        # a: 0 ignores the model
  base_rate_exponent: -1.07    # b: < 0 divides by the train-split base rate
  uniform_weight: 0.62        # w: share of uniform
shrink: 1   # lambda: final mix with uniform, chosen on val episodes
shrink_note: "chosen on val episodes: 20 households x 6 layouts, seed 2002, methods mcqa,mcqa_comodel; mean reduction 0.0 % against the methods without a prior (bench/quality/choose_shrink.py, levels 0,0.25,0.5,0.75,1)"
fit:
  world: benchmark
  split: "val"
  model: "annotator-standin-q0.50 (mcqa, examples 0)"
  command: "coco_bench --housekeep ../shared/housekeep/housekeep_rankings.csv --config build/artifacts/sweep/standin_q05.yaml --seed 1001 --problems 200 --fit-calibration config/priors/standin_q05_bench.yaml"
  room_questions: 1200
  surface_questions: 1200
  # mean log-likelihood of the true location per question [nats]
  room_ll: -1.689
  room_ll_model: -1.763
  room_ll_uniform: -1.694
  surface_ll: -2.643
  surface_ll_model: -3.139
  surface_ll_uniform: -2.792
