<?xml version="1.0"?>
<package format="3">
  <name>darknet_ros_msgs</name>
  <version>1.1.4</version>
  <description>
    The three messages of darknet_ros (leggedrobotics/darknet_ros, darknet_ros_msgs/msg)
    that coco_boxes_to_detections reads, vendored unchanged (README.md). Leave this package
    out of a workspace that already has upstream's darknet_ros_msgs.
  </description>
  <maintainer email="coco-tamp@example.org">CoCo-TAMP maintainers</maintainer>
  <license>BSD</license>
  <author>Marko Bjelonic</author>
  <url type="repository">https://github.com/leggedrobotics/darknet_ros</url>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
