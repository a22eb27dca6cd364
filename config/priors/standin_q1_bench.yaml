# Prior calibration (docs/priors.md): p ~ model^a base^b within a group of options,
# mixed with uniform by w. Written by the fitting tool; `fit` says on what.
room:
  model_exponent: 0.215        # a: 0 ignores the model
  base_rate_exponent: -0.506    # b: < 0 divides by the train-split base rate
  uniform_weight: 0        # w: share of uniform
surface:
  model_exponent: 1.711        # a: 0 ignores the model
  base_rate_exponent: -1.004    # b: < 0 divides by the train-split base rate
  uniform_weight: 0        # w: share of uniform
shrink: 0   # lambda: final mix with uniform, chosen on val episodes
shrink_note: "chosen on val episodes: 20 households x 6 layouts, seed 2002, methods mcqa,mcqa_comodel; mean reduction 43.2 % against the methods without a prior (bench/quality/choose_shrink.py, levels 0,0.25,0.5,0.75,1)"
fit:
  world: benchmark
  split: "val"
  model: "annotator-standin-q1.00 (mcqa, examples 0)"
  command: "coco_bench --housekeep ../shared/housekeep/housekeep_rankings.csv --config config/standin.yaml --seed 1001 --problems 200 --fit-calibration config/priors/standin_q1_bench.yaml"
  room_questions: 1200
  surface_questions: 1200
  # mean log-likelihood of the true location per question [nats]
  room_ll: -1.099
  room_ll_model: -1.183
  room_ll_uniform: -1.108
  surface_ll: -1.399
  surface_ll_model: -1.944
  surface_ll_uniform: -2.792
