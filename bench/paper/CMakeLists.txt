# coco_bench: the paper's benchmark (Sec. IV-A, Tables II-III, Figs. 3, 4, 6) over in-process
# episodes (coco_stack, sim/stack). Needs every module of the stack; skipped if one is skipped.
if(TARGET coco_stack AND TARGET coco_generator AND TARGET coco_render)
  coco_library(NAME coco_bench_lib
    SOURCES src/bench.cpp src/episodes.cpp src/living_summary.cpp
    DEPS coco_core Boost::headers
    PRIVATE_DEPS spdlog::spdlog)
  # What coco_bench runs (answers, episodes, reports, the offline tools), apart from its
  # command line: include/coco/bench/runner.h.
  coco_library(NAME coco_bench_run
    SOURCES src/answers.cpp src/run.cpp src/living.cpp src/sweep.cpp src/report.cpp src/offline.cpp
      src/scenario.cpp src/coverage_calibration.cpp
    DEPS coco_bench_lib coco_stack coco_generator
    PRIVATE_DEPS spdlog::spdlog coco_housekeep)
  target_compile_definitions(coco_bench_run PRIVATE COCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  coco_executable(NAME coco_bench SOURCES coco_bench.cpp
    DEPS coco_bench_run CLI11::CLI11 spdlog::spdlog Threads::Threads)
  coco_gtest(NAME bench_test SOURCES test/bench_test.cpp DEPS coco_bench_lib)
  coco_script_test(NAME e2e_bench_sweep COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/bench_sweep_test.sh
    LABELS e2e TIMEOUT 900)
endif()
