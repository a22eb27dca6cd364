coco_library(NAME coco_visibility
  SOURCES src/bullet_visibility.cpp
  DEPS coco_core coco::bullet)

coco_gtest(NAME visibility_test
  SOURCES test/bullet_visibility_test.cpp
  DEPS coco_visibility)

coco_microbench_add(SOURCES test/visibility_bench.cpp DEPS coco_visibility coco_generator)
