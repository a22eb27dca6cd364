coco_library(NAME coco_generator
  SOURCES src/placement_model.cpp src/generator.cpp
  DEPS coco_core)

coco_executable(NAME coco_generate SOURCES coco_generate.cpp
  DEPS coco_generator CLI11::CLI11 spdlog::spdlog)

coco_gtest(NAME generator_test
  SOURCES test/placement_model_test.cpp test/generator_test.cpp
  DEPS coco_generator coco_simulator)
