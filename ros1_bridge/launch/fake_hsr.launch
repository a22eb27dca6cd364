<?xml version="1.0"?>
<!-- hsr.launch against coco_fake_hsr (tests, demos without a robot; docs/hsr.md, "roslaunch"):
     the fake HSR, the bridge and the perception adapter, with the same args. The LCM side
     stays under coco-launch: config/launch/hsr_lcm.yaml.

       roslaunch coco_ros1_bridge fake_hsr.launch
       roslaunch coco_ros1_bridge fake_hsr.launch scenario:=$COCO_DATA_DIR/config/scenarios/hsr_apartment.yaml

     Every arg is passed on to hsr.launch; the topic args repeat its defaults (roslaunch
     rejects an arg the top file does not declare; the ros test checks they agree). -->
<launch>
  <arg name="coco_data" default="$(optenv COCO_DATA_DIR)"/>
  <arg name="hsr_config" default="$(arg coco_data)/config/hsr.yaml"/>
  <arg name="coco_config" default="$(arg coco_data)/config/coco.yaml"/>
  <arg name="scenario" default="$(arg coco_data)/config/scenarios/hsr_apartment.yaml"
       doc="the household with its true objects (the fake HSR) and its known layout (the bridge)"/>
  <arg name="layout" default="$(arg scenario)"/>
  <arg name="boxes" default="true"/>
  <arg name="output" default="screen"/>
  <arg name="respawn" default="false"/>
  <arg name="fake_hsr_args" default="" doc="extra flags of coco_fake_hsr"/>
  <arg name="pose_topic" default="/global_pose"/>
  <arg name="joint_states_topic" default="/hsrb/joint_states"/>
  <arg name="move_base_action" default="/move_base/move"/>
  <arg name="head_topic" default="/hsrb/head_trajectory_controller/command"/>
  <arg name="arm_topic" default="/hsrb/arm_trajectory_controller/command"/>
  <arg name="gripper_topic" default="/hsrb/gripper_controller/command"/>
  <arg name="detections_topic" default="/coco/detections"/>
  <arg name="boxes_topic" default="/darknet_ros/bounding_boxes"/>
  <arg name="object_count_topic" default="/darknet_ros/found_object"/>
  <arg name="depth_topic" default="/hsrb/head_rgbd_sensor/depth_registered/image_rect_raw"/>
  <arg name="camera_info_topic" default="/hsrb/head_rgbd_sensor/depth_registered/camera_info"/>

  <include file="$(find coco_ros1_bridge)/launch/hsr.launch" pass_all_args="true">
    <arg name="fake_hsr" value="true"/>
  </include>
</launch>
