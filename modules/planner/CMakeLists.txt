# Belief-space TAMP planner: PDDL parser, STRIPS+costs search, focused stream solver,
# streams (FCL collisions, OMPL base motion), and the coco_planner node.
coco_library(NAME coco_planner
  SOURCES
    src/pddl.cpp
    src/strips.cpp
    src/focused.cpp
    src/collision.cpp
    src/geodesic.cpp
    src/motion.cpp
    src/planner.cpp
  DEPS coco_core fcl coco::ompl Eigen3::Eigen spdlog::spdlog)

coco_gtest(NAME planner_test
  SOURCES
    test/pddl_test.cpp
    test/strips_test.cpp
    test/focused_test.cpp
    test/planner_test.cpp
  DEPS coco_planner $<$<TARGET_EXISTS:coco_visibility>:coco_visibility>
  LABELS unit)
target_compile_definitions(planner_test PRIVATE
  COCO_HAVE_VISIBILITY=$<TARGET_EXISTS:coco_visibility>)

if(TARGET coco_transport)
  coco_executable(NAME coco_planner_node
    SOURCES planner_node.cpp
    DEPS coco_planner coco_transport CLI11::CLI11 spdlog::spdlog)
  set_target_properties(coco_planner_node PROPERTIES OUTPUT_NAME coco_planner)
  # The Bullet visibility model lives in sim/ (added after modules/): link it when present.
  target_link_libraries(coco_planner_node PRIVATE $<$<TARGET_EXISTS:coco_visibility>:coco_visibility>)
  target_compile_definitions(coco_planner_node PRIVATE
    COCO_HAVE_VISIBILITY=$<TARGET_EXISTS:coco_visibility>)
  coco_executable(NAME planner_node_probe
    SOURCES test/planner_node_probe.cpp
    DEPS coco_transport spdlog::spdlog)
  coco_script_test(NAME planner_node
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/test/planner_node_test.sh
    LABELS integration TIMEOUT 120)
endif()

coco_microbench_add(SOURCES bench/replan_bench.cpp DEPS coco_planner)
