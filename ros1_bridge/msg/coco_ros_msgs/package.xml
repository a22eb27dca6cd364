<?xml version="1.0"?>
<package format="3">
  <name>coco_ros_msgs</name>
  <version>0.1.0</version>
  <description>
    CoCo-TAMP's ROS 1 messages: Detection and DetectionArray, the 3-D detections that
    coco_ros1_bridge reads (docs/hsr.md, "The messages").
  </description>
  <maintainer email="coco-tamp@example.org">CoCo-TAMP maintainers</maintainer>
  <license file="../../../LICENSE">BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
