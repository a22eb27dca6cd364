# Prior calibration (docs/priors.md): p ~ model^a base^b within a group of options,
# mixed with uniform by w. Written by the fitting tool; `fit` says on what.
room:
  model_exponent: 0.162        # a: 0 ignores the model
  base_rate_exponent: 0.85    # b: < 0 divides by the train-split base rate
  uniform_weight: 0        # w: share of uniform
surface:
  model_exponent: 0.045        # a: 0 ignores the model
  base_rate_exponent: 1.023    # b: < 0 divides by the train-split base rate
  uniform_weight: 0.194        # w: share of uniform
shrink: 0   # lambda: final mix with uniform, chosen on val episodes
shrink_note: "deployment: 0 (no val episodes of real homes exist to choose it on; the likelihood fit alone)"
fit:
  world: housekeep
  split: "val"
  model: "gemma-3-270m-q4_k_m (cloze, examples 4)"
  command: "coco_prior_eval --housekeep ../shared/housekeep/housekeep_rankings.csv --config config/coco.yaml --split val --surface-rooms 0 --skip-toggle --source model --fit-calibration config/priors/gemma_housekeep.yaml"
  room_questions: 27
  surface_questions: 432
  # mean log-likelihood of the true location per question [nats]
  room_ll: -2.724
  room_ll_model: -2.813
  room_ll_uniform: -2.833
  surface_ll: -1.482
  surface_ll_model: -1.713
  surface_ll_uniform: -1.917
