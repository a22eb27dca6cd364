# coco_executor: the episode state machine and the episode manager (no LCM). The node wires
# the manager to LCM; the in-process harness (sim/stack) drives the same manager.
coco_library(NAME coco_executor
  SOURCES src/episode.cpp src/episode_manager.cpp src/narrator.cpp
  DEPS coco_core PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog)

coco_gtest(NAME executor_test
  SOURCES test/episode_test.cpp test/episode_manager_test.cpp test/narrator_test.cpp
  DEPS coco_executor)

# The LCM side of the node (lcm/executor_lcm.h), a library like the other nodes' lcm/ code.
coco_library(NAME coco_executor_lcm
  SOURCES lcm/executor_lcm.cpp
  DEPS coco_executor coco_transport
  PRIVATE_DEPS spdlog::spdlog)
target_include_directories(coco_executor_lcm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>)

coco_node(NAME coco_executor SOURCES executor_node.cpp
  DEPS coco_executor_lcm CLI11::CLI11 spdlog::spdlog)

coco_executable(NAME coco_run_task SOURCES tools/run_task.cpp
  DEPS coco_executor coco_transport coco_render CLI11::CLI11 spdlog::spdlog)
