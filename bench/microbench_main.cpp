// main() of coco_microbench. Google Benchmark's own benchmark_main would leave spdlog's default
// logger in place, which writes to stdout: the estimator's log lines then landed in the middle
// of --benchmark_format=json. Logs go to stderr (core::InitLogging), stdout carries only the
// benchmark report (test: bench/microbench_json_test.sh).
#include <benchmark/benchmark.h>

#include "coco/core/util.h"

int main(int argc, char** argv) {
  coco::core::InitLogging("coco_microbench");
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
