# Prior calibration (docs/priors.md): p ~ model^a base^b within a group of options,
# mixed with uniform by w. Written by the fitting tool; `fit` says on what.
room:
  model_exponent: 1.021        # a: 0 ignores the model
  base_rate_exponent: 0    # b: < 0 divides by the train-split base rate
  uniform_weight: 0        # w: share of uniform
surface:
  model_exponent: 1.074        # a: 0 ignores the model
  base_rate_exponent: -0.002    # b: < 0 divides by the train-split base rate
  uniform_weight: 0        # w: share of uniform
shrink: 0   # lambda: final mix with uniform, chosen on val episodes
shrink_note: "deployment: 0 (no val episodes of real homes exist to choose it on; the likelihood fit alone)"
fit:
  world: housekeep
  split: "val"
  model: "annotator-standin-q1.00 (mcqa, examples 0)"
  command: "coco_prior_eval --housekeep ../shared/housekeep/housekeep_rankings.csv --config config/standin.yaml --split val --surface-rooms 0 --skip-toggle --source model --fit-calibration config/priors/standin_q1_housekeep.yaml"
  room_questions: 27
  surface_questions: 432
  # mean log-likelihood of the true location per question [nats]
  room_ll: -2.522
  room_ll_model: -2.522
  room_ll_uniform: -2.833
  surface_ll: -0.7699
  surface_ll_model: -0.7704
  surface_ll_uniform: -1.917
