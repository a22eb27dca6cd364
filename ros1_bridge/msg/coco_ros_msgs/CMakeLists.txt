# coco_ros_msgs: the detections coco_ros1_bridge reads (msg/Detection.msg, DetectionArray.msg).
# A catkin message package, generated through genmsg (C++ headers, Python modules). It is
# configured by catkin_make in a workspace, or by ../../CMakeLists.txt from the top-level
# build (docs/hsr.md, "Build").
cmake_minimum_required(VERSION 3.16)
project(coco_ros_msgs)

find_package(catkin REQUIRED COMPONENTS message_generation std_msgs geometry_msgs)

add_message_files(DIRECTORY msg FILES Detection.msg DetectionArray.msg)
generate_messages(DEPENDENCIES std_msgs geometry_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs)
