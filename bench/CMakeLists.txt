# coco_microbench: one Google Benchmark binary for every module. A module registers its
# benchmark sources with coco_microbench_add() (cmake/CocoHelpers.cmake) from its own
# CMakeLists.txt; benchmarks are filtered by name (--benchmark_filter=EstimatorUpdate).
get_property(bench_sources GLOBAL PROPERTY COCO_MICROBENCH_SOURCES)
get_property(bench_deps GLOBAL PROPERTY COCO_MICROBENCH_DEPS)
if(bench_sources)
  add_executable(coco_microbench ${bench_sources})
  target_link_libraries(coco_microbench PRIVATE ${bench_deps} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(coco_microbench PRIVATE COCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  coco_warnings(coco_microbench)
endif()
add_subdirectory(paper)
