# config/bench.yaml: what coco_bench changes on its generated Housekeep households, an overlay
# it stacks after the first --config file (docs/evaluation.md; --bench-config '' leaves it out).
estimator:
  # Co-location in these worlds is measured (coco_fit_colocation on households of train
  # objects): the fitted map, not the paper's transform (docs/estimator.md).
  similarity_transform: calibrated
  colocation_map: config/colocation/housekeep_name.yaml
detect_cost:
  c_a: 4.0                      # val households: insensitive to c_a within noise (docs/planner.md)
prior:
  world: benchmark              # the model's calibration fitted on val households of this generator
  room_from_surfaces: true      # one surface answer over the household also says which room
