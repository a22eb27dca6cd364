coco_library(NAME coco_core
  SOURCES
    src/config.cpp
    src/geometry.cpp
    src/household.cpp
    src/camera.cpp
    src/util.cpp
    src/robot.cpp
  DEPS Eigen3::Eigen yaml-cpp spdlog::spdlog)

coco_gtest(NAME core_test
  SOURCES
    test/config_test.cpp
    test/household_test.cpp
    test/camera_test.cpp
  DEPS coco_core)
