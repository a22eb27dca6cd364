<?xml version="1.0"?>
<package format="3">
  <name>coco_ros1_bridge</name>
  <version>0.1.0</version>
  <description>
    CoCo-TAMP on a Toyota HSR through ROS 1: coco_ros1_bridge (the HSR on CoCo-TAMP's LCM
    channels), coco_boxes_to_detections (darknet_ros boxes + registered depth to
    coco_ros_msgs/DetectionArray) and coco_fake_hsr (a stand-in for tests and demos), with
    roslaunch files (launch/hsr.launch, launch/fake_hsr.launch). Builds against an installed
    CoCo-TAMP runtime, found with find_package(coco) (not a ROS package: pass
    -DCMAKE_PREFIX_PATH=PREFIX to catkin_make). docs/hsr.md.
  </description>
  <maintainer email="coco-tamp@example.org">CoCo-TAMP maintainers</maintainer>
  <license file="../LICENSE">BSD-3-Clause</license>  <!-- LICENSE; THIRD_PARTY_NOTICES.md -->

  <buildtool_depend>catkin</buildtool_depend>

  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib</depend>
  <depend>actionlib_msgs</depend>
  <depend>move_base_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>trajectory_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>message_filters</depend>
  <depend>visualization_msgs</depend>
  <depend>coco_ros_msgs</depend>
  <depend>darknet_ros_msgs</depend>

  <exec_depend>roslaunch</exec_depend>
</package>
