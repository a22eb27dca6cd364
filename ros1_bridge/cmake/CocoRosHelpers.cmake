# The helpers of cmake/CocoHelpers.cmake for ros1_bridge built as a catkin package in a
# workspace (the top-level build has the real ones), so that ros1_bridge's CMakeLists.txt files
# are one text for both builds:
#
#   coco_library(NAME x SOURCES ... DEPS ... PRIVATE_DEPS ...)  static library, include/ public
#   coco_executable(NAME x SOURCES ... DEPS ...)   node in devel/lib/<package> (roslaunch finds
#                                                  it there); installed, except test tools
#                                                  (*_probe, *_test, *_client, *_scene)
#   coco_gtest(...), coco_script_test(...)         nothing: the tests run in the top-level build
#
# Warnings as in the runtime's build; -Werror only with -DCOCO_WERROR=ON (another compiler or
# ROS version may warn where this one does not).
option(COCO_WERROR "Treat warnings in project code as errors" OFF)
set(COCO_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-unused-parameter)
if(COCO_WERROR)
  list(APPEND COCO_WARNINGS -Werror)
endif()

function(coco_warnings target)
  target_compile_options(${target} PRIVATE ${COCO_WARNINGS})
endfunction()

# CMake before 3.19 cannot hang the message generation on the coco_ros INTERFACE target.
function(_coco_ros_generated_first target)
  if(catkin_EXPORTED_TARGETS AND CMAKE_VERSION VERSION_LESS 3.19)
    add_dependencies(${target} ${catkin_EXPORTED_TARGETS})
  endif()
endfunction()

function(coco_library)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(${A_NAME} STATIC ${A_SOURCES})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_include_directories(${A_NAME} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  endif()
  target_link_libraries(${A_NAME} PUBLIC ${A_DEPS} PRIVATE ${A_PRIVATE_DEPS})
  set_target_properties(${A_NAME} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  coco_warnings(${A_NAME})
  _coco_ros_generated_first(${A_NAME})
endfunction()

function(coco_executable)
  cmake_parse_arguments(A "" "NAME" "SOURCES;DEPS" ${ARGN})
  add_executable(${A_NAME} ${A_SOURCES})
  target_link_libraries(${A_NAME} PRIVATE ${A_DEPS})
  coco_warnings(${A_NAME})
  _coco_ros_generated_first(${A_NAME})
  if(NOT A_NAME MATCHES "(_probe|_test|_client|_scene)$")
    install(TARGETS ${A_NAME} RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
  endif()
endfunction()

function(coco_gtest)
endfunction()

function(coco_script_test)
endfunction()
