# The action table (coco/core/actions.h) read together by the codec, the planner's plan
# extraction and the narrator: the test built as the product (the dummy row absent) and once
# more from the same sources with COCO_TEST_DUMMY_ACTION (the row present). The second build
# compiles the sources that read the table itself (no unity batches, none of the product's
# libraries that hold them), so the enum and the table are one in it.
if(TARGET coco_transport AND TARGET coco_executor AND TARGET coco_planner)
  set(planner_src ${CMAKE_SOURCE_DIR}/modules/planner/src)
  coco_gtest(NAME action_table_test SOURCES action_table_test.cpp
    DEPS coco_transport coco_executor coco_planner coco_core)
  target_include_directories(action_table_test PRIVATE ${planner_src})

  file(GLOB core_sources ${CMAKE_SOURCE_DIR}/modules/core/src/*.cpp)
  coco_gtest(NAME action_table_dummy_test
    SOURCES action_table_test.cpp ${core_sources}
      ${CMAKE_SOURCE_DIR}/modules/transport/src/codec.cpp
      ${CMAKE_SOURCE_DIR}/modules/executor/src/narrator.cpp
      ${planner_src}/plan_actions.cpp ${planner_src}/pddl.cpp
    DEPS coco_lcmtypes PkgConfig::LCM Eigen3::Eigen yaml-cpp spdlog::spdlog CLI11::CLI11)
  set_target_properties(action_table_dummy_test PROPERTIES UNITY_BUILD OFF)
  target_compile_definitions(action_table_dummy_test PRIVATE COCO_TEST_DUMMY_ACTION=1)
  target_include_directories(action_table_dummy_test PRIVATE ${planner_src}
    ${CMAKE_SOURCE_DIR}/modules/core/include ${CMAKE_SOURCE_DIR}/modules/transport/include
    ${CMAKE_SOURCE_DIR}/modules/executor/include ${CMAKE_SOURCE_DIR}/modules/planner/include
    ${CMAKE_BINARY_DIR}/generated)
  add_dependencies(action_table_dummy_test coco_version)
endif()
