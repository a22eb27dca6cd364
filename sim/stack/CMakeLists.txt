# coco_stack: the whole stack in one process against the simulator, no LCM. The same
# services the nodes run (estimator::Session, planner::PlanService, executor::EpisodeManager,
# llm::Gateway::Ask) driven by one loop; the benchmark runs thousands of these episodes, and
# the equivalence tests compare one against the multi-process run.
if(TARGET coco_estimator AND TARGET coco_planner AND TARGET coco_executor AND TARGET coco_llm)
  coco_library(NAME coco_stack
    SOURCES src/in_process.cpp
    DEPS coco_executor coco_estimator coco_planner coco_simulator coco_visibility coco_llm
    PRIVATE_DEPS spdlog::spdlog)
  coco_executable(NAME coco_episode_run SOURCES tools/episode_run.cpp
    DEPS coco_stack coco_render CLI11::CLI11 spdlog::spdlog)
endif()

if(TARGET coco_stack)
  coco_gtest(NAME stack_test
    SOURCES test/detect_belief_test.cpp test/config_defaults_test.cpp
    DEPS coco_stack coco_generator coco_render)
  target_compile_definitions(stack_test PRIVATE COCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
