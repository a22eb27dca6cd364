# State estimation: the hierarchical Bayes filter of Sec. III-B (docs/estimator.md).
#
#   coco_estimator       library (no LCM): discrete room/surface filters, co-location model,
#                        pose particle filters, LGBU, snapshot
#   coco_estimator node  modules/estimator/estimator_node.cpp (needs transport codec.h)
coco_library(NAME coco_estimator
  SOURCES
    src/config.cpp
    src/models.cpp
    src/particle_filter.cpp
    src/semantic_inputs.cpp
    src/estimator.cpp
    src/estimator_lgbu.cpp
    src/estimator_update.cpp
    src/snapshot.cpp
    src/session.cpp
    src/memory.cpp
    src/memory_json.cpp
    src/colocation_map.cpp
  DEPS coco_core Eigen3::Eigen spdlog::spdlog nlohmann_json::nlohmann_json)

# The tests and the node use the real Bullet visibility (modules/visibility).
set(est_test_deps coco_estimator coco_visibility)

coco_gtest(NAME estimator_test
  SOURCES
    test/models_test.cpp
    test/hand_worked_test.cpp
    test/property_test.cpp
    test/particle_filter_test.cpp
    test/semantic_inputs_test.cpp
    test/session_test.cpp
    test/scenario_test.cpp
    test/colocation_map_test.cpp
    test/memory_test.cpp
  DEPS ${est_test_deps})

coco_gtest(NAME estimator_snapshot_test
  SOURCES test/snapshot_test.cpp
  DEPS coco_estimator
  LABELS integration)

coco_library(NAME coco_estimator_bench_support
  SOURCES bench/bench_visibility.cpp
  DEPS ${est_test_deps})
coco_microbench_add(SOURCES bench/estimator_bench.cpp
  DEPS coco_estimator coco_estimator_bench_support)

if(EXISTS ${CMAKE_SOURCE_DIR}/modules/transport/include/coco/transport/codec.h
   AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/estimator_node.cpp)
  # The LCM side of the node (lcm/estimator_server.h), a library so tests can drive it.
  coco_library(NAME coco_estimator_lcm
    SOURCES lcm/estimator_server.cpp
    DEPS coco_estimator coco_transport
    PRIVATE_DEPS spdlog::spdlog)
  target_include_directories(coco_estimator_lcm PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)
  coco_executable(NAME coco_estimator_node SOURCES estimator_node.cpp
    DEPS coco_estimator_lcm coco_visibility CLI11::CLI11 spdlog::spdlog)
  set_target_properties(coco_estimator_node PROPERTIES OUTPUT_NAME coco_estimator)

  # The LCM side when the snapshot cannot be written (a full disk), over memq://.
  coco_gtest(NAME estimator_server_test
    SOURCES test/server_durability_test.cpp
    DEPS coco_estimator_lcm coco_visibility
    LABELS unit)
  target_include_directories(estimator_server_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/test)

  # Restart of the real process on udpm inside a private network namespace.
  coco_gtest(NAME estimator_node_test
    SOURCES test/node_restart_test.cpp
    DEPS coco_estimator coco_transport
    LABELS integration TIMEOUT 120)
  add_dependencies(estimator_node_test coco_estimator_node)
endif()

# Replays a recorded run (lcm-logger file) into a fresh estimator: tests/e2e/log_replay_test.sh.
if(TARGET coco_transport)
  coco_executable(NAME coco_replay_check SOURCES tools/replay_check.cpp
    DEPS coco_estimator coco_transport coco_visibility CLI11::CLI11 spdlog::spdlog)
endif()
