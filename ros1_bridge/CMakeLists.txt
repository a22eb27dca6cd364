# ROS 1 side of CoCo-TAMP (issue: ROS bridge): the catkin package coco_ros1_bridge
# (package.xml). The only directory with ROS headers.
#
#   coco_ros1_codec    pure conversions ROS msg <-> core types + config/hsr.yaml loader
#                      (ROS message headers only; tests need no master)
#   coco_ros1_bridge   the node: ROS HSR <-> the same LCM channels as coco_sim
#   coco_fake_hsr      a roscpp stand-in for the HSR (move_base server, head/arm, detections
#                      from ground truth) for the integration test
#   coco_hsr_lcm_client  test tool: sends action commands over LCM, prints statuses/observations
#   boxes/             the perception adapter coco_boxes_to_detections
#   launch/            roslaunch files: hsr.launch (the robot), fake_hsr.launch (the fake HSR)
#
# Its messages are two catkin message packages of their own (genmsg): msg/coco_ros_msgs
# (Detection, DetectionArray) and msg/darknet_ros_msgs (vendored).
#
# One file, two ways to build it (docs/hsr.md, "Build"):
#   - from the top-level build (add_subdirectory, COCO_BUILD_ROS=ON): the runtime's targets
#     exist (coco::coco_<name> are ALIASes, cmake/CocoHelpers.cmake). catkin runs inside the
#     top-level project: this file configures the two message packages first (in a workspace
#     catkin_make orders them), the devel space is <build>/devel (generated headers and Python
#     modules), binaries go to <build>/bin as everywhere else, and the tests are registered.
#   - as a catkin package in a workspace (catkin_make / catkin build), next to the two message
#     packages: the runtime is an installed one, find_package(coco) (docs/install.md); binaries
#     in devel/lib/coco_ros1_bridge, found by roslaunch; no tests (cmake/CocoRosHelpers.cmake).
# Either way targets link coco::coco_<name> and coco_ros: catkin's include dirs (SYSTEM, so ROS
# headers' warnings do not trip -Werror) and libraries of COCO_ROS_COMPONENTS plus the message
# packages. A new ROS dependency goes into COCO_ROS_COMPONENTS and package.xml.
cmake_minimum_required(VERSION 3.16)
project(coco_ros1_bridge LANGUAGES CXX)

set(COCO_ROS_COMPONENTS roscpp std_msgs geometry_msgs actionlib actionlib_msgs move_base_msgs
    sensor_msgs trajectory_msgs nav_msgs tf2_ros tf2_msgs cv_bridge message_filters visualization_msgs)

if(TARGET coco_core)
  set(COCO_ROS_IN_TREE ON)
  # catkin's defaults that would leak into the runtime's build and install: shared libraries
  # (its own default when BUILD_SHARED_LIBS is undefined) and setup files in the install prefix.
  set(BUILD_SHARED_LIBS OFF)
  set(CATKIN_INSTALL_INTO_PREFIX_ROOT OFF)
  # catkin and genmsg run Python: the first python3 on PATH that has catkin_pkg and genmsg (a
  # pyenv shim may come first). catkin_make passes its own interpreter in a workspace.
  if(NOT PYTHON_EXECUTABLE)
    function(coco_python_has_catkin result candidate)
      execute_process(COMMAND ${candidate} -c "import catkin_pkg, genmsg"
                      RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(NOT rc EQUAL 0)
        set(${result} FALSE PARENT_SCOPE)
      endif()
    endfunction()
    if(CMAKE_VERSION VERSION_GREATER_EQUAL 3.25)
      find_program(PYTHON_EXECUTABLE NAMES python3 VALIDATOR coco_python_has_catkin
                   DOC "python3 with catkin_pkg and genmsg")
    else()
      find_program(PYTHON_EXECUTABLE NAMES python3 DOC "python3 with catkin_pkg and genmsg")
    endif()
    if(NOT PYTHON_EXECUTABLE)
      message(FATAL_ERROR "ros1_bridge: no python3 on PATH can import catkin_pkg and genmsg "
                          "(Debian: python3-catkin-pkg python3-genmsg); pass "
                          "-DPYTHON_EXECUTABLE=..., or configure with -DCOCO_BUILD_ROS=OFF")
    endif()
  endif()
  find_package(catkin REQUIRED)
  add_subdirectory(msg/coco_ros_msgs)
  add_subdirectory(msg/darknet_ros_msgs)
else()
  set(COCO_ROS_IN_TREE OFF)
  set(CMAKE_CXX_STANDARD 17)  # ROS 1 message headers do not compile as C++20
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  find_package(coco 0.1 REQUIRED)
  include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/CocoRosHelpers.cmake)
endif()

find_package(catkin REQUIRED COMPONENTS ${COCO_ROS_COMPONENTS} coco_ros_msgs darknet_ros_msgs)
# In the top-level build the bridge's own package config is not needed (nothing finds it
# there) and catkin_package() would move the binaries out of <build>/bin: only in a workspace.
if(NOT COCO_ROS_IN_TREE)
  # COCO_DATA_DIR (the runtime's share/coco: config/, scenarios) for the launch files, set by
  # the workspace's setup.sh.
  configure_file(env-hooks/50.coco_data_dir.sh.in
                 ${CMAKE_CURRENT_BINARY_DIR}/env-hooks/50.coco_data_dir.sh @ONLY)
  catkin_add_env_hooks(50.coco_data_dir SHELLS sh
                       DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/env-hooks)
  catkin_package(CATKIN_DEPENDS ${COCO_ROS_COMPONENTS} coco_ros_msgs darknet_ros_msgs)
  install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
endif()

add_library(coco_ros INTERFACE)
target_include_directories(coco_ros SYSTEM INTERFACE ${catkin_INCLUDE_DIRS})
target_link_libraries(coco_ros INTERFACE ${catkin_LIBRARIES})
if(catkin_EXPORTED_TARGETS AND NOT CMAKE_VERSION VERSION_LESS 3.19)
  add_dependencies(coco_ros ${catkin_EXPORTED_TARGETS})  # generated message headers first
endif()  # (older CMake: CocoRosHelpers.cmake adds them to each target)

# ---- libraries ---------------------------------------------------------------------------
coco_library(NAME coco_ros1_codec
  SOURCES src/hsr_config.cpp src/ros_codec.cpp src/ros_master.cpp
  DEPS coco::coco_core coco_ros)

# ---- nodes -------------------------------------------------------------------------------
coco_executable(NAME coco_ros1_bridge
  SOURCES coco_ros1_bridge_node.cpp src/bridge.cpp src/master_watchdog.cpp src/hsr_actions.cpp
          src/detections.cpp
  DEPS coco_ros1_codec coco::coco_transport CLI11::CLI11 spdlog::spdlog)

# The fake HSR is backed by the simulator library (sim/simulator: true household, Bullet
# ground-truth visibility, base collisions).
if(TARGET coco::coco_simulator)
  coco_executable(NAME coco_fake_hsr
    SOURCES fake_hsr/fake_hsr_node.cpp fake_hsr/fake_hsr.cpp
    DEPS coco_ros1_codec coco::coco_simulator CLI11::CLI11 spdlog::spdlog)
else()
  message(STATUS "ros1_bridge: no coco_simulator (sim in COCO_SKIP?): coco_fake_hsr not built")
endif()

coco_executable(NAME coco_hsr_lcm_client
  SOURCES test/hsr_lcm_client.cpp
  DEPS coco::coco_transport CLI11::CLI11 spdlog::spdlog)

# ---- tests -------------------------------------------------------------------------------
coco_gtest(NAME ros1_bridge_test
  SOURCES test/ros_codec_test.cpp test/hsr_config_test.cpp test/grasp_test.cpp
  DEPS coco_ros1_codec
  LABELS unit)

# roscore + fake HSR + bridge in one private network namespace, driven over LCM.
if(TARGET coco_fake_hsr)
  coco_script_test(NAME hsr_bridge
    COMMAND ${CMAKE_SOURCE_DIR}/tests/ros/hsr_bridge_test.sh
    LABELS ros TIMEOUT 240)
endif()

# The whole stack from config/launch/hsr.yaml on the fake HSR (the HSR apartment task).
if(TARGET coco_fake_hsr)
  coco_script_test(NAME hsr_stack
    COMMAND ${CMAKE_SOURCE_DIR}/tests/ros/hsr_stack_test.sh
    LABELS ros TIMEOUT 900)
  # The same task with the fake HSR missing the first grasp: the pick FAILS with the measured
  # hand position, the executor replans, and the task still succeeds.
  coco_script_test(NAME hsr_grasp_miss
    COMMAND ${CMAKE_SOURCE_DIR}/tests/ros/hsr_grasp_miss_test.sh
    LABELS ros TIMEOUT 300)
endif()

# ros1_bridge as catkin packages: a fresh workspace built with catkin_make against the runtime
# installed from this build (needs the whole build), then the stack with its ROS side started by
# roslaunch (fake_hsr.launch) under a real roscore.
if(COCO_ROS_IN_TREE AND TARGET coco_fake_hsr)
  coco_script_test(NAME hsr_catkin
    COMMAND ${CMAKE_SOURCE_DIR}/tests/ros/catkin_package_test.sh
    LABELS ros TIMEOUT 900)
  coco_script_test(NAME hsr_roslaunch
    COMMAND ${CMAKE_SOURCE_DIR}/tests/ros/roslaunch_stack_test.sh
    LABELS ros TIMEOUT 600)
  set_tests_properties(hsr_catkin PROPERTIES FIXTURES_SETUP ros_catkin_ws)
  set_tests_properties(hsr_roslaunch PROPERTIES FIXTURES_REQUIRED ros_catkin_ws)
endif()

# darknet_ros boxes + registered depth -> coco_ros_msgs/DetectionArray (boxes/CMakeLists.txt).
add_subdirectory(boxes)
# coco_rviz: the belief, particles, detections and plan as RViz topics (rviz/CMakeLists.txt).
add_subdirectory(rviz)
