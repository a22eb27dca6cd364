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
    src/snapshot.cpp
    src/session.cpp
    src/colocation_map.cpp
  DEPS coco_core Eigen3::Eigen spdlog::spdlog nlohmann_json::nlohmann_json)

# The real Bullet visibility (sim/visibility) once its sources exist in this tree.
set(COCO_EST_HAVE_BULLET OFF)
if(NOT "sim" IN_LIST COCO_SKIP AND EXISTS ${CMAKE_SOURCE_DIR}/sim/visibility/src/bullet_visibility.cpp)
  set(COCO_EST_HAVE_BULLET ON)
endif()

set(est_test_deps coco_estimator)
set(est_test_defs "")
if(COCO_EST_HAVE_BULLET)
  list(APPEND est_test_deps coco_visibility)
  set(est_test_defs COCO_HAVE_BULLET_VISIBILITY=1)
endif()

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
  DEPS ${est_test_deps})
target_compile_definitions(estimator_test PRIVATE ${est_test_defs})

coco_gtest(NAME estimator_snapshot_test
  SOURCES test/snapshot_test.cpp
  DEPS coco_estimator
  LABELS integration)

coco_library(NAME coco_estimator_bench_support
  SOURCES bench/bench_visibility.cpp
  DEPS ${est_test_deps})
target_compile_definitions(coco_estimator_bench_support PRIVATE ${est_test_defs})
coco_microbench_add(SOURCES bench/estimator_bench.cpp
  DEPS coco_estimator coco_estimator_bench_support)

if(EXISTS ${CMAKE_SOURCE_DIR}/modules/transport/include/coco/transport/codec.h
   AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/estimator_node.cpp)
  set(est_node_deps coco_estimator coco_transport CLI11::CLI11 spdlog::spdlog)
  set(est_node_defs "")
  if(COCO_EST_HAVE_BULLET)
    list(APPEND est_node_deps coco_visibility)
    set(est_node_defs COCO_HAVE_BULLET_VISIBILITY=1)
  endif()
  coco_executable(NAME coco_estimator_node SOURCES estimator_node.cpp DEPS ${est_node_deps})
  set_target_properties(coco_estimator_node PROPERTIES OUTPUT_NAME coco_estimator)
  target_compile_definitions(coco_estimator_node PRIVATE ${est_node_defs})

  # Restart of the real process on udpm inside a private network namespace.
  coco_gtest(NAME estimator_node_test
    SOURCES test/node_restart_test.cpp
    DEPS coco_estimator coco_transport
    LABELS integration TIMEOUT 120)
  add_dependencies(estimator_node_test coco_estimator_node)
endif()

# Replays a recorded run (lcm-logger file) into a fresh estimator: tests/e2e/log_replay_test.sh.
if(COCO_EST_HAVE_BULLET)
  coco_executable(NAME coco_replay_check SOURCES tools/replay_check.cpp
    DEPS coco_estimator coco_transport coco_visibility CLI11::CLI11 spdlog::spdlog)
endif()
