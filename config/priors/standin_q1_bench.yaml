# Placeholder: the model's answer as it is; refitted.
room:
  model_exponent: 1
  base_rate_exponent: 0
  uniform_weight: 0
surface:
  model_exponent: 1
  base_rate_exponent: 0
  uniform_weight: 0
