# The household generator samples from the Housekeep placement model of modules/housekeep.
if(NOT TARGET coco_housekeep)
  message(FATAL_ERROR "sim/generator needs coco_housekeep (modules/housekeep): take housekeep "
                      "out of COCO_SKIP, or add sim to it")
endif()

coco_library(NAME coco_generator
  SOURCES src/generator.cpp src/placement.cpp
  DEPS coco_core coco_housekeep)

coco_executable(NAME coco_generate SOURCES coco_generate.cpp
  DEPS coco_generator CLI11::CLI11 spdlog::spdlog)

coco_gtest(NAME generator_test
  SOURCES test/generator_test.cpp
  DEPS coco_generator coco_simulator)

coco_executable(NAME coco_world_stats SOURCES tools/world_stats.cpp
  DEPS coco_generator CLI11::CLI11 spdlog::spdlog)

# Visibility ray casts on generated households (the visibility library is modules/visibility).
coco_microbench_add(SOURCES bench/visibility_bench.cpp DEPS coco_visibility coco_generator)
