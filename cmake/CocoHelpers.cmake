# Helpers that give every module the same shape.
#
#   coco_library(NAME coco_x SOURCES ... DEPS ...)      library with include/ as public headers
#   coco_executable(NAME coco_x_node SOURCES ... DEPS ...)   binary in build/bin
#   coco_gtest(NAME x_test SOURCES ... DEPS ... LABELS unit)   gtest registered with ctest
#
# Libraries, their include/ headers and the binaries are installed (`cmake --install`); the
# libraries are exported as coco::<name> for find_package(coco) (cmake/cocoConfig.cmake.in).
# Binaries named *_probe / *_test / *_client are test tools and stay in the build tree.
include(GNUInstallDirs)

set(COCO_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-unused-parameter)
if(COCO_WERROR)
  list(APPEND COCO_WARNINGS -Werror)
endif()

function(coco_warnings target)
  target_compile_options(${target} PRIVATE ${COCO_WARNINGS})
endfunction()

# Unity build of the multi-file targets (libraries, gtests and executables; COCO_UNITY_BUILD in the
# top-level CMakeLists.txt): their files share the headers' inline code (spdlog/fmt, yaml-cpp,
# Eigen, OMPL, roscpp), which GCC otherwise generates once per file. Measured in
# docs/benchmarks.md (issue 27): a third less compile time for these targets; precompiled
# headers were slower (the cost is code generation, not parsing).
function(coco_unity target)
  get_target_property(sources ${target} SOURCES)
  list(FILTER sources INCLUDE REGEX "\\.(cpp|cc|cxx)$")
  list(LENGTH sources n)
  if(COCO_UNITY_BUILD AND n GREATER 1)  # one file gains nothing
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()

function(coco_library)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${A_NAME} STATIC ${A_SOURCES})
  # The name find_package(coco) gives it, so that code built both in this tree and against an
  # installed runtime (ros1_bridge/) links one name.
  add_library(coco::${A_NAME} ALIAS ${A_NAME})
  target_include_directories(${A_NAME} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${A_NAME} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  set_target_properties(${A_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  coco_warnings(${A_NAME})
  coco_unity(${A_NAME})
  if(COCO_NO_EXPORT)  # set for ros1_bridge/: its libraries need ROS (a catkin package of its own)
    return()
  endif()
  install(TARGETS ${A_NAME} EXPORT coco-targets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()

function(coco_install_binary target)
  get_target_property(out ${target} OUTPUT_NAME)
  if(NOT out)
    set(out ${target})
  endif()
  if(NOT out MATCHES "(_probe|_test|_client)$")
    install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    set_property(GLOBAL APPEND PROPERTY COCO_RUNTIME_TARGETS ${target})  # target coco_runtime
  endif()
endfunction()

function(coco_executable)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS})
  coco_warnings(${A_NAME})
  coco_unity(${A_NAME})
  coco_install_binary(${A_NAME})
endfunction()

# Tests run with the source root as working directory so they can name config/ files.
# COCO_SOURCE_DIR and COCO_BINARY_DIR are compiled in for the same purpose.
function(coco_gtest)
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "SOURCES;DEPS;LABELS" ${ARGN})
  if(NOT A_LABELS)
    set(A_LABELS unit)
  endif()
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 300)
  endif()
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main Threads::Threads)
  target_compile_definitions(${A_NAME} PRIVATE
    COCO_SOURCE_DIR="${CMAKE_SOURCE_DIR}" COCO_BINARY_DIR="${CMAKE_BINARY_DIR}")
  coco_warnings(${A_NAME})
  coco_unity(${A_NAME})
  gtest_discover_tests(${A_NAME}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

# A test that runs a script (integration / e2e): registered directly with ctest.
function(coco_script_test)
  cmake_parse_arguments(A "" "NAME;TIMEOUT" "COMMAND;LABELS" ${ARGN})
  if(NOT A_TIMEOUT)
    set(A_TIMEOUT 600)
  endif()
  add_test(NAME ${A_NAME} COMMAND ${A_COMMAND} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(${A_NAME} PROPERTIES LABELS "${A_LABELS}" TIMEOUT ${A_TIMEOUT}
    ENVIRONMENT "COCO_BUILD_DIR=${CMAKE_BINARY_DIR};COCO_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

# Adds benchmark sources (absolute paths) and their link deps to build/bin/coco_microbench.
function(coco_microbench_add)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  foreach(s ${A_SOURCES})
    get_filename_component(abs ${s} ABSOLUTE)
    set_property(GLOBAL APPEND PROPERTY COCO_MICROBENCH_SOURCES ${abs})
  endforeach()
  set_property(GLOBAL APPEND PROPERTY COCO_MICROBENCH_DEPS ${A_DEPS})
endfunction()

# A process binary build/bin/<NAME> whose target is <NAME>_node, so that the library
# coco_<module> and the node binary coco_<module> can share a name.
function(coco_node)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${A_NAME}_node ${A_SOURCES})
  set_target_properties(${A_NAME}_node PROPERTIES OUTPUT_NAME ${A_NAME})
  target_link_libraries(${A_NAME}_node PRIVATE ${A_DEPS})
  coco_warnings(${A_NAME}_node)
  coco_unity(${A_NAME}_node)
  coco_install_binary(${A_NAME}_node)
endfunction()
