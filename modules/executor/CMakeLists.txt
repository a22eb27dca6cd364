# coco_executor: the episode state machine (no LCM). The node drives it over LCM.
coco_library(NAME coco_executor
  SOURCES src/episode.cpp src/narrator.cpp
  DEPS coco_core PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog)

coco_gtest(NAME executor_test SOURCES test/episode_test.cpp test/narrator_test.cpp DEPS coco_executor)

coco_node(NAME coco_executor SOURCES executor_node.cpp
  DEPS coco_executor coco_transport CLI11::CLI11 spdlog::spdlog)

coco_executable(NAME coco_run_task SOURCES tools/run_task.cpp
  DEPS coco_executor coco_transport CLI11::CLI11 spdlog::spdlog)
