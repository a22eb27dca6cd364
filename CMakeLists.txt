# CoCo-TAMP runtime: top-level build.
#
# One library target (coco_<module>) and one node target per module; libraries hold the
# logic and link neither LCM nor ROS (except coco_transport, which exists to wrap LCM).
# Source lists are explicit: add a file to the module's CMakeLists.txt when you add it.
cmake_minimum_required(VERSION 3.22)
project(coco_tamp VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(COCO_WERROR "Treat warnings in project code as errors" ON)
option(COCO_BUILD_ROS "Build the ROS 1 bridge (needs the Debian ROS packages)" ON)
option(COCO_FUZZ "Build libFuzzer targets (needs clang)" OFF)
set(COCO_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")
# OFF for the quickest rebuild after editing one file (a unity batch recompiles up to 8), and
# in the sanitizer build, which so checks that every file compiles on its own.
option(COCO_UNITY_BUILD "Compile libraries and tests as unity batches (a third less build time)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

if(COCO_SANITIZE)
  add_compile_options(-fsanitize=${COCO_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${COCO_SANITIZE})
  if(COCO_SANITIZE MATCHES "undefined")
    # LCM 1.3.1's lcm-cpp-impl.hpp:108 downcasts its subscription objects in a way UBSan's
    # vptr check rejects (third-party header code, included wherever LCM is used).
    add_compile_options(-fno-sanitize=vptr)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(CocoDependencies)
include(CocoHelpers)

enable_testing()

add_subdirectory(lcmtypes)
add_subdirectory(modules)
if(NOT "sim" IN_LIST COCO_SKIP)
  add_subdirectory(sim)
endif()
if(COCO_BUILD_ROS AND NOT "ros1_bridge" IN_LIST COCO_SKIP)
  set(COCO_NO_EXPORT ON)  # its libraries need ROS: not in find_package(coco)
  add_subdirectory(ros1_bridge)
  unset(COCO_NO_EXPORT)
endif()
add_subdirectory(bench)
add_subdirectory(tests)
include(CocoInstall)
