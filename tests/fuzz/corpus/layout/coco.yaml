# CoCo-TAMP runtime configuration: one section per module. Every key is optional; the
# defaults (in each module's config struct, with units) are what is written here.
# Unknown keys are errors. Units are in the key names (_m, _s, _deg, _rad, _mps).
seed: 1

camera:
  hfov_deg: 58.0      # HSR head Xtion horizontal field of view
  vfov_deg: 45.0
  min_range_m: 0.8
  max_range_m: 3.5
  height_m: 1.1
  forward_m: 0.05

robot:
  base_radius_m: 0.22
  reach_m: 0.9
