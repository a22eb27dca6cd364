# Simulator and household generator (issue: simulator). Visibility and the renderer are
# deployed code and live in modules/ (modules/visibility, modules/render).
#
#   coco_generator   household generator (on coco_housekeep's placement model); tool coco_generate
#   coco_simulator   ground-truth world, robot, time model, detection; node coco_sim
#   coco_stack       the whole stack in one process against the simulator (benchmark harness)
#   colocation_fit   coco_fit_colocation: fits the co-location map on generated households
add_subdirectory(generator)
add_subdirectory(simulator)
add_subdirectory(stack)
if(TARGET coco_llm AND TARGET coco_estimator)
  add_subdirectory(colocation_fit)
endif()

# The node: message side in coco_sim_node_lib (links coco_transport; tested over memq://),
# main() in coco_sim_node.cpp.
coco_library(NAME coco_sim_node_lib
  SOURCES node/src/sim_node.cpp node/src/sim_node_scenarios.cpp node/src/scenario_state.cpp
  DEPS coco_simulator coco_transport spdlog::spdlog nlohmann_json::nlohmann_json)
target_include_directories(coco_sim_node_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/node/include>)
install(DIRECTORY node/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
coco_executable(NAME coco_sim SOURCES coco_sim_node.cpp
  DEPS coco_sim_node_lib CLI11::CLI11 spdlog::spdlog)
coco_gtest(NAME sim_node_test
  SOURCES node/test/sim_node_test.cpp
  DEPS coco_sim_node_lib)

# The real-world scene of Sec. IV-B (config/scenarios/hsr_apartment.yaml) checked with real
# ray casts.
coco_gtest(NAME sim_scenario_test
  SOURCES scenario_test/hsr_apartment_test.cpp
  DEPS coco_simulator coco_visibility)

# coco_sim as a process on udpm inside a private network namespace (needs coco_ping).
coco_script_test(NAME sim_process_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/node/test/coco_sim_process_test.sh
  LABELS integration TIMEOUT 60)
