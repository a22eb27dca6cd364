# Belief-space TAMP planner: PDDL parser, STRIPS+costs search, focused stream solver,
# streams (FCL collisions, OMPL base motion), and the coco_planner node.
coco_library(NAME coco_planner
  SOURCES
    src/pddl.cpp
    src/strips.cpp
    src/search.cpp
    src/focused.cpp
    src/collision.cpp
    src/geodesic.cpp
    src/motion.cpp
    src/config.cpp
    src/streams.cpp
    src/planner.cpp
    src/plan_actions.cpp
    src/task_export.cpp
    src/service.cpp
  DEPS coco_core fcl coco::ompl Eigen3::Eigen spdlog::spdlog)

coco_gtest(NAME planner_test
  SOURCES
    test/pddl_test.cpp
    test/strips_test.cpp
    test/focused_test.cpp
    test/planner_test.cpp
    test/planner_geometry_test.cpp
    test/task_export_test.cpp
  DEPS coco_planner coco_visibility
  LABELS unit)

if(TARGET coco_transport)
  coco_executable(NAME coco_planner_node
    SOURCES planner_node.cpp
    DEPS coco_planner coco_transport coco_visibility CLI11::CLI11 spdlog::spdlog)
  set_target_properties(coco_planner_node PROPERTIES OUTPUT_NAME coco_planner)
  coco_executable(NAME planner_node_probe
    SOURCES test/planner_node_probe.cpp
    DEPS coco_transport spdlog::spdlog)
  coco_script_test(NAME planner_node
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/planner_node_test.sh
    LABELS integration TIMEOUT 120)
endif()

coco_microbench_add(SOURCES bench/replan_bench.cpp DEPS coco_planner)
