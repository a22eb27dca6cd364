# coco_boxes_to_detections (issue 17): a 2-D detector (darknet_ros) + the HSR's registered depth
# image -> coco_ros_msgs/DetectionArray in the map frame for coco_ros1_bridge.
#
#   coco_boxes                 the logic (boxes.h): median depth, back-projection, classes,
#                              validation, pairing; BoxesPipeline (boxes_pipeline.h): what the
#                              node does between subscriptions and publisher; no master
#   coco_boxes_to_detections   the node
#   coco_boxes_scene           test tool: a synthetic RGB-D scene + the check of the detections
#
# cv_bridge and message_filters come from Debian (libcv-bridge-dev, libmessage-filters-dev);
# they are in ../CMakeLists.txt's COCO_ROS_COMPONENTS (target coco_ros), as is the message
# package darknet_ros_msgs (../msg/darknet_ros_msgs, vendored upstream definitions).

# ---- library, node, tools ----------------------------------------------------------------
coco_library(NAME coco_boxes
  SOURCES src/boxes.cpp src/boxes_pipeline.cpp
  DEPS coco_ros1_codec coco_ros ${OpenCV_LIBS})

coco_executable(NAME coco_boxes_to_detections
  SOURCES coco_boxes_to_detections_node.cpp src/boxes_node.cpp
  DEPS coco_boxes CLI11::CLI11 spdlog::spdlog)

coco_executable(NAME coco_boxes_scene
  SOURCES test/boxes_scene.cpp
  DEPS coco_ros1_codec coco_ros Eigen3::Eigen CLI11::CLI11)

# ---- tests -------------------------------------------------------------------------------
coco_gtest(NAME boxes_test
  SOURCES test/boxes_test.cpp
  DEPS coco_boxes
  LABELS unit)

# The generated md5sums equal upstream's (hashlib on the upstream text, genmsg on ../msg).
coco_script_test(NAME darknet_ros_msgs_md5
  COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test/darknet_msgs_md5_test.py
          --msg-dir ${CMAKE_CURRENT_SOURCE_DIR}/../msg/darknet_ros_msgs/msg
          --gen-dir ${CATKIN_DEVEL_PREFIX}/include/darknet_ros_msgs
          --std-msgs-dir ${std_msgs_DIR}/../msg
  LABELS unit TIMEOUT 60)

# roscore + coco_boxes_to_detections + the synthetic scene, in a private network namespace.
coco_script_test(NAME hsr_boxes
  COMMAND ${CMAKE_SOURCE_DIR}/tests/ros/boxes_to_detections_test.sh
  LABELS ros TIMEOUT 300)
