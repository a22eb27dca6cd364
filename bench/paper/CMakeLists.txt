# coco_bench: the paper's benchmark (Sec. IV-A, Tables II-III, Figs. 3, 4, 6) over in-process
# episodes (coco_stack, sim/stack). Needs every module of the stack; skipped if one is skipped.
if(TARGET coco_stack AND TARGET coco_generator AND TARGET coco_render)
  coco_library(NAME coco_bench_lib
    SOURCES src/bench.cpp
    DEPS coco_core Boost::headers
    PRIVATE_DEPS spdlog::spdlog)
  coco_executable(NAME coco_bench SOURCES coco_bench.cpp
    DEPS coco_bench_lib coco_stack coco_generator CLI11::CLI11 spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)
  target_compile_definitions(coco_bench PRIVATE COCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  coco_gtest(NAME bench_test SOURCES test/bench_test.cpp DEPS coco_bench_lib)
  coco_script_test(NAME e2e_bench_sweep COMMAND ${CMAKE_SOURCE_DIR}/tests/e2e/bench_sweep_test.sh
    LABELS e2e TIMEOUT 900)
endif()
