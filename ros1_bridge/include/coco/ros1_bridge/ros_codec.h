// Pure conversions between ROS 1 messages and the core types. No node handle, no master:
// every function here is unit-tested without roscore (test/ros_codec_test.cpp).
//
// Frames: core poses are in the map frame. ROS camera optical frames follow REP 103
// (z forward, x right, y down); core::CameraPose is x forward, y left, z up.
#pragma once

#include <actionlib/client/simple_client_goal_state.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Transform.h>
#include <move_base_msgs/MoveBaseGoal.h>
#include <sensor_msgs/JointState.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "coco/core/camera.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco_ros_msgs/Detection.h"
#include "coco_ros_msgs/DetectionArray.h"

namespace coco::ros1_bridge {

// ---- poses ----------------------------------------------------------------------------

/// Planar pose of a 3-D pose: x, y and the yaw of the quaternion (roll/pitch dropped).
/// Throws std::invalid_argument on a non-finite or zero-norm quaternion (`what` names it).
core::Pose2 Pose2FromPose(const geometry_msgs::Pose& p, const std::string& what = "pose");
core::Pose2 Pose2FromTransform(const geometry_msgs::Transform& t);
geometry_msgs::Pose PoseFromPose2(const core::Pose2& p);
geometry_msgs::PoseStamped PoseStampedFromPose2(const core::Pose2& p, const std::string& frame,
                                                const ros::Time& stamp);

/// Rigid transform of a geometry_msgs::Transform (parent <- child) as Eigen.
Eigen::Isometry3d ToIsometry(const geometry_msgs::Transform& t);
geometry_msgs::Transform FromIsometry(const Eigen::Isometry3d& t);

/// Pose of the REP-103 camera optical frame (z forward, x right, y down) in the map for a
/// core camera pose (x forward, y left, z up): map <- optical.
Eigen::Isometry3d OpticalFrameInMap(const core::CameraPose& cam);

// ---- joint trajectories and joint states ------------------------------------------------

/// One-point trajectory to `positions` reached after `move_time_s`; stamp 0 = start now.
trajectory_msgs::JointTrajectory OnePointTrajectory(const std::vector<std::string>& joints,
                                                    const std::vector<double>& positions,
                                                    double move_time_s);
trajectory_msgs::JointTrajectory HeadTrajectory(const HeadConfig& cfg, double pan, double tilt);
trajectory_msgs::JointTrajectory ArmTrajectory(const ArmConfig& cfg,
                                               const std::vector<double>& pose);
trajectory_msgs::JointTrajectory GripperTrajectory(const GripperConfig& cfg, double position);

/// Pick, after the close step: whether the hand holds something, from the hand joint's measured
/// position. A hand closed on nothing reaches its closed limit: a position at or beyond
/// cfg.empty_threshold on the closed side is a miss. "" if something is held, else the reason
/// with the measured position, e.g. "grasp missed: hand_motor_joint at -0.100 rad after
/// closing (at or below -0.050 rad: nothing held)".
std::string GraspMissReason(const GripperConfig& cfg, double position);

/// Position of `joint` in a joint state (joint_states may carry a subset of joints).
bool JointPosition(const sensor_msgs::JointState& js, const std::string& joint, double* position);
/// Head pan/tilt from a joint state; false if either joint is absent (values left unchanged).
bool HeadFromJointState(const sensor_msgs::JointState& js, const HeadConfig& cfg, double* pan,
                        double* tilt);
/// Camera height from the lift joint of a joint state: min_height_m + height_per_lift * lift;
/// false if the lift joint is absent.
bool HeadHeightFromJointState(const sensor_msgs::JointState& js, const HeadConfig& cfg,
                              double min_height_m, double* height_m);
/// The lift joint position that puts the camera at `height_m` (inverse of the above).
double LiftForHeadHeight(const HeadConfig& cfg, double min_height_m, double height_m);
/// Both head joints within `tolerance_rad` of the target.
bool HeadReached(double pan, double tilt, double target_pan, double target_tilt,
                 double tolerance_rad);

// ---- navigation ------------------------------------------------------------------------

/// move_base goals for a path (waypoints include the start). send_intermediate_waypoints
/// false: one goal, the final waypoint; true: every waypoint after the first (a one-point path
/// gives that point). Frame `map_frame`, stamp 0 (= latest tf). Throws std::invalid_argument
/// on an empty path.
std::vector<move_base_msgs::MoveBaseGoal> MoveBaseGoals(const std::vector<core::Pose2>& path,
                                                        bool send_intermediate_waypoints,
                                                        const std::string& map_frame);

/// actionlib terminal state -> action status. `duration_s` = measured wall time.
core::ActionResult ActionResultFromGoalState(const actionlib::SimpleClientGoalState& state,
                                             double duration_s);

// ---- perception ------------------------------------------------------------------------

/// A detection in the map frame, given map <- frame of the detection's pose.
core::Detection DetectionToCore(const coco_ros_msgs::Detection& d,
                                const geometry_msgs::Transform& map_from_frame);
/// The frame of a detection: its pose's frame_id, or the array header's if empty.
std::string DetectionFrame(const coco_ros_msgs::Detection& d,
                           const coco_ros_msgs::DetectionArray& array);
/// Detections of the same class (and object_id) closer than radius_m are one object: mean
/// position, max confidence. Order: first appearance.
std::vector<core::Detection> MergeDetections(const std::vector<core::Detection>& in,
                                             double radius_m);
/// The surface a map-frame point rests on ("" if none): the footprint grown by margin_m
/// contains it and the top is at most above_m below it (and not above it by more than
/// margin_m); the highest such top wins.
std::string SurfaceUnder(const core::Household& known, const Eigen::Vector3d& p, double margin_m,
                         double above_m);

/// The observation of one detect: camera pose from the robot state at capture (base + measured
/// head joints, core::CameraFromRobot); detections below cfg.min_confidence dropped, the rest
/// merged (cfg.merge_radius_m) and labelled with the surface they rest on (SurfaceUnder).
core::Observation MakeObservation(int64_t command_id, const core::RobotState& robot,
                                  const core::CameraConfig& cam, const std::string& surface,
                                  const std::vector<core::Detection>& detections,
                                  const core::Household& known, const PerceptionConfig& cfg);

/// The inverse of DetectionToCore for the fake HSR: a detection whose pose is `p_map` seen from
/// a frame with pose map <- frame.
coco_ros_msgs::Detection DetectionInFrame(const std::string& cls, const std::string& id,
                                          double confidence, const Eigen::Vector3d& p_map,
                                          const Eigen::Isometry3d& map_from_frame,
                                          const std::string& frame, const ros::Time& stamp);

}  // namespace coco::ros1_bridge
