// coco_fake_hsr: a roscpp stand-in for the Toyota HSR's stock interfaces, for tests.
//
//   serves   /move_base/move (move_base_msgs/MoveBaseAction): drives the base in a straight
//            line at base_speed_mps (0 = jumps); aborts goals outside every room or in
//            collision (sim::Simulator::BaseCollides)
//   takes    head / arm / gripper JointTrajectory commands (head moves linearly over the
//            point's time_from_start; arm and gripper jump)
//   publishes /hsrb/joint_states, /global_pose, tf map -> base_footprint -> camera optical
//            frame, and coco_ros_msgs/DetectionArray on the perception topic from ground
//            truth (sim::Simulator: Bullet ray casts against the true household), in the
//            camera optical frame
//
// Topic names come from the same config/hsr.yaml as the bridge's; its fake_hsr section
// holds the fake's own knobs. The fake does not simulate grasping (objects stay put), but the
// hand joint tells a grasp from a miss as on the HSR, and it can be told to miss
// (fake_hsr.miss_grasps, --miss-grasps, or a std_msgs/Int32 on /coco_fake_hsr/miss_grasps).
#pragma once

#include <memory>
#include <string>

#include "coco/core/camera.h"
#include "coco/core/config.h"
#include "coco/core/household.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco/simulator/sim_config.h"

namespace coco::ros1_bridge {

struct FakeHsrConfig {
  double base_speed_mps = 2.0;       ///< straight-line base speed [m/s]; 0 = jump to the goal
  double base_yaw_rate_radps = 3.0;  ///< [rad/s]
  double publish_period_s = 0.02;    ///< joint states, pose, tf [s]
  double detection_period_s = 0.2;   ///< perception topic [s]
  std::string camera_frame = "head_rgbd_sensor_rgb_frame";  ///< REP-103 optical frame
  double confidence = 0.9;                                  ///< reported detector score [0,1]
  double noise_m = 0.0;  ///< Gaussian position noise per axis [m]
  int64_t seed = 1;      ///< noise seed
  /// Grasps: a gripper command towards gripper.closed_position stops at held_hand_position
  /// (fingers on an object), except for the next miss_grasps closes, which reach the
  /// commanded closed position (closed on nothing). Also set at run time by a
  /// std_msgs/Int32 on ~miss_grasps (/coco_fake_hsr/miss_grasps) or --miss-grasps.
  double held_hand_position = 0.35;  ///< [rad], between closed and open
  int64_t miss_grasps = 0;
  void Read(core::ConfigReader& r);
};

struct FakeHsrOptions {
  HsrConfig hsr;
  FakeHsrConfig fake;
  core::CameraConfig camera;
  core::RobotConfig robot;
  sim::SimConfig sim;
  core::Household truth;  ///< with objects
};

class FakeHsr {
 public:
  /// ros::init must have been called and the master must be up.
  explicit FakeHsr(FakeHsrOptions opts);
  ~FakeHsr();
  /// Runs until ros::ok() is false (SIGINT/SIGTERM).
  void Run();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coco::ros1_bridge
