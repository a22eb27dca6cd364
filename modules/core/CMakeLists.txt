coco_library(NAME coco_core
  SOURCES
    src/config.cpp
    src/config_get.cpp
    src/geometry.cpp
    src/household.cpp
    src/camera.cpp
    src/util.cpp
    src/robot.cpp
    src/actions.cpp
    src/cli.cpp
    src/llm_query.cpp
    src/shared_config.cpp
  DEPS Eigen3::Eigen yaml-cpp spdlog::spdlog CLI11::CLI11)

# The build's git description for --version (coco/core/cli.h), refreshed at every build.
set(COCO_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/coco/core/version_string.h)
add_custom_target(coco_version
  COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_SOURCE_DIR} -DOUT=${COCO_VERSION_HEADER}
          -P ${CMAKE_SOURCE_DIR}/cmake/WriteVersion.cmake
  BYPRODUCTS ${COCO_VERSION_HEADER}
  COMMENT "git describe for --version")
add_dependencies(coco_core coco_version)
target_include_directories(coco_core PRIVATE ${CMAKE_BINARY_DIR}/generated)

coco_gtest(NAME core_test
  SOURCES
    test/config_test.cpp
    test/household_test.cpp
    test/camera_test.cpp
    test/util_test.cpp
  DEPS coco_core)
