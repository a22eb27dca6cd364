# coco_fit_colocation: fits the calibrated co-location map (estimator.similarity_transform:
# calibrated) on generated households of train objects and measures each similarity source.
coco_library(NAME coco_colocation_fit
  SOURCES src/colocation_pairs.cpp
  DEPS coco_core coco_generator coco_estimator)
coco_executable(NAME coco_fit_colocation SOURCES coco_fit_colocation.cpp
  DEPS coco_colocation_fit coco_llm CLI11::CLI11 spdlog::spdlog)
coco_gtest(NAME colocation_fit_test SOURCES test/colocation_pairs_test.cpp
  DEPS coco_colocation_fit)
