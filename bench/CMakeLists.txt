# coco_microbench: one Google Benchmark binary for every module. A module registers its
# benchmark sources with coco_microbench_add() (cmake/CocoHelpers.cmake) from its own
# CMakeLists.txt; benchmarks are filtered by name (--benchmark_filter=EstimatorUpdate).
get_property(bench_sources GLOBAL PROPERTY COCO_MICROBENCH_SOURCES)
get_property(bench_deps GLOBAL PROPERTY COCO_MICROBENCH_DEPS)
if(bench_sources)
  # Our own main (microbench_main.cpp), not benchmark::benchmark_main: it sends logs to stderr.
  add_executable(coco_microbench microbench_main.cpp ${bench_sources})
  target_link_libraries(coco_microbench PRIVATE ${bench_deps} coco_core benchmark::benchmark)
  target_compile_definitions(coco_microbench PRIVATE COCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  coco_warnings(coco_microbench)
  # stdout of --benchmark_format=json is JSON (no log lines) and has the benchmark.
  coco_script_test(NAME microbench_json
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/microbench_json_test.sh
    LABELS unit TIMEOUT 120)
endif()
add_subdirectory(paper)
add_subdirectory(planner_anchor)
