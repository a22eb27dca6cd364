# coco_executor: the episode state machine (no LCM). The node drives it over LCM.
coco_library(NAME coco_executor
  SOURCES src/episode.cpp src/narrator.cpp
  DEPS coco_core PRIVATE_DEPS nlohmann_json::nlohmann_json spdlog::spdlog)

coco_gtest(NAME executor_test SOURCES test/episode_test.cpp test/narrator_test.cpp DEPS coco_executor)

coco_node(NAME coco_executor SOURCES executor_node.cpp
  DEPS coco_executor coco_transport CLI11::CLI11 spdlog::spdlog)

coco_executable(NAME coco_run_task SOURCES tools/run_task.cpp
  DEPS coco_executor coco_transport coco_render CLI11::CLI11 spdlog::spdlog)

# In-process episodes: the same libraries the nodes use, no LCM (benchmark, equivalence test).
if(NOT "sim" IN_LIST COCO_SKIP AND NOT "estimator" IN_LIST COCO_SKIP AND
   NOT "planner" IN_LIST COCO_SKIP AND NOT "llm" IN_LIST COCO_SKIP)
  coco_library(NAME coco_episode
    SOURCES src/in_process.cpp
    DEPS coco_executor coco_estimator coco_planner coco_simulator coco_visibility coco_llm
    PRIVATE_DEPS spdlog::spdlog)
  coco_executable(NAME coco_episode_run SOURCES tools/episode_run.cpp
    DEPS coco_episode coco_render CLI11::CLI11 spdlog::spdlog)
endif()
