# libFuzzer targets (-DCOCO_FUZZ=ON, clang only). Build in a separate tree:
#   CC=clang CXX=clang++ cmake -S . -B build-fuzz -G Ninja -DCOCO_FUZZ=ON -DCOCO_WERROR=OFF
#   ninja -C build-fuzz fuzz_layout && build-fuzz/bin/fuzz_layout tests/fuzz/corpus/layout
# Seed corpora live next to this file; scripts/fuzz.sh runs each target for a while.
if(NOT COCO_FUZZ)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "COCO_FUZZ=ON needs clang: CC=clang CXX=clang++ cmake ...")
endif()
function(coco_fuzzer name)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${A_SOURCES})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(${name} PRIVATE ${A_DEPS})
endfunction()
coco_fuzzer(fuzz_layout SOURCES fuzz_layout.cpp DEPS coco_core)
coco_fuzzer(fuzz_lcm_decode SOURCES fuzz_lcm_decode.cpp DEPS coco_transport)
add_executable(make_lcm_seeds make_lcm_seeds.cpp)
target_link_libraries(make_lcm_seeds PRIVATE coco_transport)
