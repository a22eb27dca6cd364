# coco_executor: the episode state machine and the episode manager (no LCM). The node wires
# the manager to LCM; the in-process harness (sim/stack) drives the same manager.
coco_library(NAME coco_executor
  SOURCES src/episode.cpp src/episode_manager.cpp src/narrator.cpp
  DEPS coco_core PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog)

coco_gtest(NAME executor_test
  SOURCES test/episode_test.cpp test/episode_manager_test.cpp test/narrator_test.cpp
  DEPS coco_executor)

coco_node(NAME coco_executor SOURCES executor_node.cpp
  DEPS coco_executor coco_transport CLI11::CLI11 spdlog::spdlog)

coco_executable(NAME coco_run_task SOURCES tools/run_task.cpp
  DEPS coco_executor coco_transport coco_render CLI11::CLI11 spdlog::spdlog)
