# Housekeep placement annotations (housekeep_rankings.csv, docs/simulator.md): the one reader
# and the paper's scoring (coco/housekeep/placement_model.h), plus the prior-vs-human metrics
# (coco/housekeep/metrics.h). No LCM, no node.
#
#   coco_housekeep  used by sim/generator (coco_generator, coco_generate, coco_bench) and by
#                   modules/llm's coco_prior_eval
coco_library(NAME coco_housekeep
  SOURCES
    src/placement_model.cpp
    src/metrics.cpp
    src/splits.cpp
  DEPS coco_core)

coco_gtest(NAME housekeep_test
  SOURCES test/placement_model_test.cpp test/reference_test.cpp test/metrics_test.cpp
  DEPS coco_housekeep
  LABELS unit)

# The placement weights as JSON: the table of the stand-in for a hosted model
# (modules/llm/model_servers/standin_server.py, docs/llm.md).
coco_executable(NAME coco_annotations
  SOURCES tools/annotations_export.cpp
  DEPS coco_housekeep CLI11::CLI11 nlohmann_json::nlohmann_json)
