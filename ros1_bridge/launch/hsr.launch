<?xml version="1.0"?>
<!-- CoCo-TAMP on a Toyota HSR, the ROS side (docs/hsr.md, "roslaunch"): coco_ros1_bridge and
     the perception adapter coco_boxes_to_detections. The LCM side (LLM gateway, estimator,
     planner, executor, task) stays under coco-launch: config/launch/hsr_lcm.yaml.

       roslaunch coco_ros1_bridge hsr.launch layout:=$HOME/my_apartment.yaml
       roslaunch coco_ros1_bridge hsr.launch pose_topic:=/laser_2d_pose boxes:=false

     The topic args default to the HSR's stock names, which are also config/hsr.yaml's
     defaults; another value remaps that topic for every node started here. Keep the topics in
     the hsr_config file at their stock names and remap here (a remap matches the name a node
     uses). fake_hsr.launch starts the same against coco_fake_hsr. -->
<launch>
  <!-- files -->
  <arg name="coco_data" default="$(optenv COCO_DATA_DIR)"
       doc="folder with the runtime's config/ (an installed runtime's share/coco, or the repository); the workspace's setup.sh sets COCO_DATA_DIR"/>
  <arg name="hsr_config" default="$(arg coco_data)/config/hsr.yaml" doc="ROS names, frames, timings"/>
  <arg name="coco_config" default="$(arg coco_data)/config/coco.yaml" doc="camera and robot sections"/>
  <arg name="layout" default="$(arg coco_data)/config/scenarios/hsr_apartment.yaml"
       doc="the known layout the bridge publishes on COCO_WORLD (your semantic map on the robot)"/>
  <arg name="boxes" default="true" doc="start coco_boxes_to_detections (false: another detector publishes detections_topic)"/>
  <arg name="output" default="screen" doc="screen or log"/>
  <arg name="respawn" default="false" doc="restart a node that died"/>

  <!-- the HSR's stock topic names (config/hsr.yaml) -->
  <arg name="pose_topic" default="/global_pose" doc="geometry_msgs/PoseStamped, base pose in the map"/>
  <arg name="joint_states_topic" default="/hsrb/joint_states" doc="sensor_msgs/JointState"/>
  <arg name="move_base_action" default="/move_base/move" doc="move_base_msgs/MoveBaseAction (namespace of its five topics)"/>
  <arg name="head_topic" default="/hsrb/head_trajectory_controller/command" doc="trajectory_msgs/JointTrajectory"/>
  <arg name="arm_topic" default="/hsrb/arm_trajectory_controller/command" doc="trajectory_msgs/JointTrajectory"/>
  <arg name="gripper_topic" default="/hsrb/gripper_controller/command" doc="trajectory_msgs/JointTrajectory"/>
  <arg name="detections_topic" default="/coco/detections" doc="coco_ros_msgs/DetectionArray"/>
  <arg name="boxes_topic" default="/darknet_ros/bounding_boxes" doc="darknet_ros_msgs/BoundingBoxes"/>
  <arg name="object_count_topic" default="/darknet_ros/found_object" doc="darknet_ros_msgs/ObjectCount"/>
  <arg name="depth_topic" default="/hsrb/head_rgbd_sensor/depth_registered/image_rect_raw" doc="sensor_msgs/Image, registered depth"/>
  <arg name="camera_info_topic" default="/hsrb/head_rgbd_sensor/depth_registered/camera_info" doc="sensor_msgs/CameraInfo of the depth image"/>

  <!-- fake_hsr.launch sets these -->
  <arg name="fake_hsr" default="false" doc="also start coco_fake_hsr (tests, demos; not on the robot)"/>
  <arg name="scenario" default="$(arg layout)" doc="fake_hsr: the household with its true objects"/>
  <arg name="fake_hsr_args" default="" doc="fake_hsr: extra flags"/>

  <remap from="/global_pose" to="$(arg pose_topic)"/>
  <remap from="/hsrb/joint_states" to="$(arg joint_states_topic)"/>
  <remap from="/move_base/move/goal" to="$(arg move_base_action)/goal"/>
  <remap from="/move_base/move/cancel" to="$(arg move_base_action)/cancel"/>
  <remap from="/move_base/move/status" to="$(arg move_base_action)/status"/>
  <remap from="/move_base/move/feedback" to="$(arg move_base_action)/feedback"/>
  <remap from="/move_base/move/result" to="$(arg move_base_action)/result"/>
  <remap from="/hsrb/head_trajectory_controller/command" to="$(arg head_topic)"/>
  <remap from="/hsrb/arm_trajectory_controller/command" to="$(arg arm_topic)"/>
  <remap from="/hsrb/gripper_controller/command" to="$(arg gripper_topic)"/>
  <remap from="/coco/detections" to="$(arg detections_topic)"/>
  <remap from="/darknet_ros/bounding_boxes" to="$(arg boxes_topic)"/>
  <remap from="/darknet_ros/found_object" to="$(arg object_count_topic)"/>
  <remap from="/hsrb/head_rgbd_sensor/depth_registered/image_rect_raw" to="$(arg depth_topic)"/>
  <remap from="/hsrb/head_rgbd_sensor/depth_registered/camera_info" to="$(arg camera_info_topic)"/>

  <node if="$(arg fake_hsr)" pkg="coco_ros1_bridge" type="coco_fake_hsr" name="coco_fake_hsr"
        output="$(arg output)" respawn="$(arg respawn)" required="false"
        args="--scenario $(arg scenario) --hsr-config $(arg hsr_config) --config $(arg coco_config) $(arg fake_hsr_args)"/>

  <node pkg="coco_ros1_bridge" type="coco_ros1_bridge" name="coco_ros1_bridge"
        output="$(arg output)" respawn="$(arg respawn)"
        args="--hsr-config $(arg hsr_config) --config $(arg coco_config) --layout $(arg layout)"/>

  <node if="$(arg boxes)" pkg="coco_ros1_bridge" type="coco_boxes_to_detections"
        name="coco_boxes_to_detections" output="$(arg output)" respawn="$(arg respawn)"
        args="--hsr-config $(arg hsr_config)"/>
</launch>
