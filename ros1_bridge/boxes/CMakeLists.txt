# coco_boxes_to_detections (issue 17): a 2-D detector (darknet_ros) + the HSR's registered depth
# image -> coco_ros_msgs/DetectionArray in the map frame for coco_ros1_bridge.
#
#   darknet_ros_msgs           generated C++ headers of ../msg/darknet_ros_msgs/*.msg (gencpp)
#   coco_boxes                 the logic (boxes.h): median depth, back-projection, classes,
#                              validation, pairing; message structs only, no master
#   coco_boxes_to_detections   the node
#   coco_boxes_scene           test tool: a synthetic RGB-D scene + the check of the detections
#
# cv_bridge and message_filters come from Debian (libcv-bridge-dev, libmessage-filters-dev).
pkg_check_modules(BOXES_ROS REQUIRED IMPORTED_TARGET cv_bridge message_filters tf2_ros)

# ---- darknet_ros_msgs (vendored upstream definitions, ../msg/darknet_ros_msgs/README.md) -----
set(DK_MSG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/../msg/darknet_ros_msgs)
get_filename_component(DK_GEN ${MSG_OUT} DIRECTORY)  # <build>/ros1_bridge/msg_gen
set(DK_OUT ${MSG_OUT}/darknet_ros_msgs)
set(DK_FILES BoundingBox BoundingBoxes ObjectCount)
set(DK_HEADERS)
set(DK_SRCS)
set(DK_CMDS)
foreach(m ${DK_FILES})
  list(APPEND DK_HEADERS ${DK_OUT}/${m}.h)
  list(APPEND DK_SRCS ${DK_MSG_DIR}/${m}.msg)
  list(APPEND DK_CMDS
    COMMAND ${COCO_PYTHON3} ${GENCPP} ${DK_MSG_DIR}/${m}.msg -p darknet_ros_msgs
            -Idarknet_ros_msgs:${DK_MSG_DIR} -Istd_msgs:/usr/share/std_msgs/msg
            -o ${DK_OUT} -e ${GENCPP_TEMPLATES})
endforeach()
add_custom_command(
  OUTPUT ${DK_HEADERS}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${DK_OUT}
  ${DK_CMDS}
  DEPENDS ${DK_SRCS} ${GENCPP}
  COMMENT "gencpp darknet_ros_msgs (BoundingBox, BoundingBoxes, ObjectCount)")
add_custom_target(darknet_ros_msgs_gen ALL DEPENDS ${DK_HEADERS})
add_library(darknet_ros_msgs INTERFACE)
add_dependencies(darknet_ros_msgs darknet_ros_msgs_gen)
target_include_directories(darknet_ros_msgs SYSTEM INTERFACE ${MSG_OUT})
target_link_libraries(darknet_ros_msgs INTERFACE PkgConfig::ROS)

# Python modules (rostopic echo /darknet_ros/bounding_boxes):
#   PYTHONPATH=<build>/ros1_bridge/msg_gen/python, as for coco_ros_msgs.
if(EXISTS ${GENPY})
  set(DK_PY_OUT ${DK_GEN}/python/darknet_ros_msgs)
  set(DK_PY_FILES ${DK_PY_OUT}/__init__.py ${DK_PY_OUT}/msg/__init__.py)
  set(DK_PY_CMDS)
  foreach(m ${DK_FILES})
    list(APPEND DK_PY_FILES ${DK_PY_OUT}/msg/_${m}.py)
    list(APPEND DK_PY_CMDS
      COMMAND ${COCO_PYTHON3} ${GENPY} -p darknet_ros_msgs -Idarknet_ros_msgs:${DK_MSG_DIR}
              -Istd_msgs:/usr/share/std_msgs/msg -o ${DK_PY_OUT}/msg ${DK_MSG_DIR}/${m}.msg)
  endforeach()
  add_custom_command(
    OUTPUT ${DK_PY_FILES}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${DK_PY_OUT}/msg
    ${DK_PY_CMDS}
    COMMAND ${COCO_PYTHON3} ${GENPY} --initpy -p darknet_ros_msgs -o ${DK_PY_OUT}/msg
    COMMAND ${CMAKE_COMMAND} -E touch ${DK_PY_OUT}/__init__.py
    DEPENDS ${DK_SRCS} ${GENPY}
    COMMENT "genpy darknet_ros_msgs")
  add_custom_target(darknet_ros_msgs_py ALL DEPENDS ${DK_PY_FILES})
endif()

# ---- library, node, tools ----------------------------------------------------------------
coco_library(NAME coco_boxes
  SOURCES src/boxes.cpp
  DEPS coco_ros1_codec darknet_ros_msgs PkgConfig::BOXES_ROS ${OpenCV_LIBS})

coco_executable(NAME coco_boxes_to_detections
  SOURCES coco_boxes_to_detections_node.cpp src/boxes_node.cpp
  DEPS coco_boxes CLI11::CLI11 spdlog::spdlog)

coco_executable(NAME coco_boxes_scene
  SOURCES test/boxes_scene.cpp
  DEPS coco_ros1_codec darknet_ros_msgs PkgConfig::BOXES_ROS Eigen3::Eigen CLI11::CLI11)

# ---- tests -------------------------------------------------------------------------------
coco_gtest(NAME boxes_test
  SOURCES test/boxes_test.cpp
  DEPS coco_boxes
  LABELS unit)

# The generated md5sums equal upstream's (hashlib on the upstream text, genmsg on ../msg).
coco_script_test(NAME darknet_ros_msgs_md5
  COMMAND ${COCO_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test/darknet_msgs_md5_test.py
          --msg-dir ${DK_MSG_DIR} --gen-dir ${DK_OUT}
  LABELS unit TIMEOUT 60)

# roscore + coco_boxes_to_detections + the synthetic scene, in a private network namespace.
coco_script_test(NAME hsr_boxes
  COMMAND ${CMAKE_SOURCE_DIR}/tests/ros/boxes_to_detections_test.sh
  LABELS ros TIMEOUT 300)
