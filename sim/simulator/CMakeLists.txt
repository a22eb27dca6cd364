coco_library(NAME coco_simulator
  SOURCES src/sim_config.cpp src/simulator.cpp
  DEPS coco_core coco_visibility)

coco_gtest(NAME simulator_test
  SOURCES test/simulator_test.cpp
  DEPS coco_simulator)
