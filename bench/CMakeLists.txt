# Benchmarks: coco_microbench (Google Benchmark). Each module adds its benchmark sources to
# COCO_MICROBENCH_SOURCES / COCO_MICROBENCH_DEPS from its own CMakeLists.txt.
