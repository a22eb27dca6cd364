# ROS 1 bridge for the Toyota HSR (issue: ROS bridge). The only directory with ROS headers.
#
#   coco_ros_msgs      generated C++ headers of msg/*.msg (gencpp, no catkin)
#   coco_ros1_codec    pure conversions ROS msg <-> core types + config/hsr.yaml loader
#                      (ROS message headers only; tests need no master)
#   coco_ros1_bridge   the node: ROS HSR <-> the same LCM channels as coco_sim
#   coco_fake_hsr      a roscpp stand-in for the HSR (move_base server, head/arm, detections
#                      from ground truth) for the integration test
#   coco_hsr_lcm_client  test tool: sends action commands over LCM, prints statuses/observations
#
# ROS is found via pkg-config (docs/stack-notes.md); imported targets give SYSTEM includes, so
# ROS headers' warnings do not trip -Werror.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROS REQUIRED IMPORTED_TARGET roscpp std_msgs geometry_msgs actionlib
                  actionlib_msgs move_base_msgs sensor_msgs trajectory_msgs nav_msgs tf2_ros
                  visualization_msgs)

# ---- project ROS messages (package coco_ros_msgs) ------------------------------------------
find_program(COCO_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(GENCPP /usr/lib/gencpp/gen_cpp.py)
set(GENCPP_TEMPLATES /usr/share/gencpp)
if(NOT COCO_PYTHON3 OR NOT EXISTS ${GENCPP})
  message(FATAL_ERROR "ros1_bridge needs /usr/bin/python3 and ${GENCPP} (Debian package "
                      "ros-message-generation / python3-gencpp); "
                      "or configure with -DCOCO_BUILD_ROS=OFF")
endif()
set(MSG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/msg)
set(MSG_OUT ${CMAKE_CURRENT_BINARY_DIR}/msg_gen/include)
set(MSG_FILES Detection DetectionArray)
set(MSG_HEADERS)
foreach(m ${MSG_FILES})
  list(APPEND MSG_HEADERS ${MSG_OUT}/coco_ros_msgs/${m}.h)
endforeach()
set(MSG_SRCS)
foreach(m ${MSG_FILES})
  list(APPEND MSG_SRCS ${MSG_DIR}/${m}.msg)
endforeach()
set(GENCPP_CMDS)
foreach(m ${MSG_FILES})
  list(APPEND GENCPP_CMDS
    COMMAND ${COCO_PYTHON3} ${GENCPP} ${MSG_DIR}/${m}.msg -p coco_ros_msgs
            -Icoco_ros_msgs:${MSG_DIR} -Istd_msgs:/usr/share/std_msgs/msg
            -Igeometry_msgs:/usr/share/geometry_msgs/msg
            -o ${MSG_OUT}/coco_ros_msgs -e ${GENCPP_TEMPLATES})
endforeach()
add_custom_command(
  OUTPUT ${MSG_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${MSG_OUT}/coco_ros_msgs
  ${GENCPP_CMDS}
  DEPENDS ${MSG_SRCS} ${GENCPP}
  COMMENT "gencpp coco_ros_msgs (Detection, DetectionArray)")
add_custom_target(coco_ros_msgs_gen DEPENDS ${MSG_HEADERS})
add_library(coco_ros_msgs INTERFACE)
add_dependencies(coco_ros_msgs coco_ros_msgs_gen)
target_include_directories(coco_ros_msgs SYSTEM INTERFACE ${MSG_OUT})
target_link_libraries(coco_ros_msgs INTERFACE PkgConfig::ROS)

# Python modules of the same messages (for rospy adapters and `rostopic echo`):
#   PYTHONPATH=<build>/ros1_bridge/msg_gen/python
set(GENPY /usr/lib/genpy/genmsg_py.py)
if(EXISTS ${GENPY})
  set(PY_OUT ${CMAKE_CURRENT_BINARY_DIR}/msg_gen/python/coco_ros_msgs)
  set(PY_FILES ${PY_OUT}/__init__.py ${PY_OUT}/msg/__init__.py)
  set(GENPY_CMDS)
  foreach(m ${MSG_FILES})
    list(APPEND PY_FILES ${PY_OUT}/msg/_${m}.py)
    list(APPEND GENPY_CMDS
      COMMAND ${COCO_PYTHON3} ${GENPY} -p coco_ros_msgs -Icoco_ros_msgs:${MSG_DIR}
              -Istd_msgs:/usr/share/std_msgs/msg -Igeometry_msgs:/usr/share/geometry_msgs/msg
              -o ${PY_OUT}/msg ${MSG_DIR}/${m}.msg)
  endforeach()
  add_custom_command(
    OUTPUT ${PY_FILES}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PY_OUT}/msg
    ${GENPY_CMDS}
    COMMAND ${COCO_PYTHON3} ${GENPY} --initpy -p coco_ros_msgs -o ${PY_OUT}/msg
    COMMAND ${CMAKE_COMMAND} -E touch ${PY_OUT}/__init__.py
    DEPENDS ${MSG_SRCS} ${GENPY}
    COMMENT "genpy coco_ros_msgs")
  add_custom_target(coco_ros_msgs_py ALL DEPENDS ${PY_FILES})
endif()

# ---- libraries ---------------------------------------------------------------------------
coco_library(NAME coco_ros1_codec
  SOURCES src/hsr_config.cpp src/ros_codec.cpp
  DEPS coco_core coco_ros_msgs PkgConfig::ROS)

# ---- nodes -------------------------------------------------------------------------------
coco_executable(NAME coco_ros1_bridge
  SOURCES coco_ros1_bridge_node.cpp src/bridge.cpp src/master_watchdog.cpp src/hsr_actions.cpp
          src/detections.cpp
  DEPS coco_ros1_codec coco_transport CLI11::CLI11 spdlog::spdlog)

# The fake HSR is backed by the simulator library (sim/simulator: true household, Bullet
# ground-truth visibility, base collisions).
if(TARGET coco_simulator)
  coco_executable(NAME coco_fake_hsr
    SOURCES fake_hsr/fake_hsr_node.cpp fake_hsr/fake_hsr.cpp
    DEPS coco_ros1_codec coco_simulator CLI11::CLI11 spdlog::spdlog)
else()
  message(STATUS "ros1_bridge: no coco_simulator (sim in COCO_SKIP?): coco_fake_hsr not built")
endif()

coco_executable(NAME coco_hsr_lcm_client
  SOURCES test/hsr_lcm_client.cpp
  DEPS coco_transport CLI11::CLI11 spdlog::spdlog)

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

# darknet_ros boxes + registered depth -> coco_ros_msgs/DetectionArray (boxes/CMakeLists.txt).
add_subdirectory(boxes)
# coco_rviz: the belief, particles, detections and plan as RViz topics (rviz/CMakeLists.txt).
add_subdirectory(rviz)
