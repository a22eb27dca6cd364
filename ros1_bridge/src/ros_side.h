// The ROS objects of one connection to a master (created once the master answers, dropped
// when it restarts) and the robot state measured through them: what the bridge's parts share.
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <memory>
#include <vector>

#include "coco/core/robot.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "detections.h"

namespace coco::ros1_bridge {

using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

struct RosSide {
  explicit RosSide(const HsrConfig* cfg) : detections(cfg) {}
  ros::NodeHandle nh;
  ros::Publisher head_pub, arm_pub, gripper_pub;
  ros::Subscriber pose_sub, joints_sub, detections_sub;
  std::unique_ptr<MoveBaseClient> move_base;
  tf2_ros::Buffer tf_buffer;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener;
  DetectionQueue detections;  ///< arrays received during a detect's dwell window
  bool warned_pose_frame = false;
};

/// The robot as measured (map frame); the flags say what has arrived since connecting.
struct MeasuredState {
  core::RobotState state;
  bool pose_valid = false;
  bool head_valid = false;
  bool lift_valid = false;         ///< head_height_m came from the lift joint
  std::vector<double> arm_joints;  ///< last arm joint positions (order of hsr.arm.joints)
  double hand_position = 0.0;      ///< last hsr.gripper.joint position [rad]
  double hand_received_s = -1.0;   ///< monotonic time it arrived (-1: never) [s]
};

}  // namespace coco::ros1_bridge
