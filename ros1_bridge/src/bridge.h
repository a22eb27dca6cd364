// coco_ros1_bridge's translation object: makes a ROS 1 HSR look like coco_sim on LCM.
//
//   LCM in : COCO_ACTION_CMD (action_command_t)
//   LCM out: COCO_WORLD (known layout from a file), COCO_ROBOT_STATE, COCO_ACTION_STATUS,
//            COCO_OBSERVATION, COCO_HEARTBEAT
//   ROS    : move_base actionlib client, head/arm/gripper JointTrajectory publishers, robot pose
//            (/global_pose or tf), joint states, detections (coco_ros_msgs/DetectionArray)
//
// Everything runs on the one transport::Loop thread: a timer calls ros::spinOnce(), so ROS
// callbacks and LCM handlers never race. The ROS side is created only once the master answers
// (roscpp blocks inside NodeHandle/advertise while the master is down).
#pragma once

#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coco/core/camera.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco/transport/bus.h"
#include "coco_lcm/action_command_t.hpp"
#include "coco_lcm/action_status_t.hpp"
#include "coco_lcm/observation_t.hpp"

namespace coco::ros1_bridge {

struct BridgeOptions {
  HsrConfig hsr;
  core::CameraConfig camera;
  core::RobotConfig robot;
  core::Household known;  ///< published on COCO_WORLD (ground truth stripped)
};

class Bridge {
 public:
  /// ros::init must have been called. Adds its timers to `loop`.
  Bridge(BridgeOptions opts, transport::Bus* bus, transport::Loop* loop,
         transport::Heartbeat* heartbeat);
  ~Bridge();
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  /// Cancels active goals (the active command ends PREEMPTED) and shuts roscpp down.
  void Shutdown();

 private:
  struct Ros;
  struct Active;

  void Tick();
  void CheckMaster();
  void Connect();
  void PublishState();
  void PublishWorld();
  void OnCommand(const coco_lcm::action_command_t& msg);
  void Start(int64_t id, const core::Action& a);
  void Advance();
  void AdvanceHead(double now);
  void ProcessPendingDetections();
  /// Publishes the terminal status of the active command and clears it.
  void Finish(core::ActionOutcome outcome, const std::string& reason);
  void PublishStatus(int64_t id, core::ActionKind kind, const core::ActionResult& r);
  void CancelRosGoal();
  bool HeadInLimits(double pan, double tilt, std::string* why) const;

  BridgeOptions opts_;
  transport::Bus* bus_;
  transport::Heartbeat* heartbeat_;
  std::string master_uri_;
  std::unique_ptr<Ros> ros_;
  std::unique_ptr<Active> active_;
  bool master_up_ = false;
  double next_master_check_s_ = 0.0;
  int master_failures_ = 0;
  int master_pid_ = -1;  ///< pid of the master we registered with

  // Finished commands by id: a resent command (executor restart) gets the stored result again
  // without acting, as coco_sim's ExecuteOnce does. Bounded to the last kMaxDone.
  struct Done {
    coco_lcm::action_status_t status;
    std::optional<coco_lcm::observation_t> observation;
  };
  static constexpr size_t kMaxDone = 1000;
  std::map<int64_t, Done> done_;
  std::deque<int64_t> done_order_;
  std::optional<coco_lcm::observation_t> last_observation_;  ///< of the active detect

  // Measured robot state (map frame); valid once a pose has arrived.
  core::RobotState state_;
  bool pose_valid_ = false;
  bool head_valid_ = false;
  bool lift_valid_ = false;          ///< head_height_m came from the lift joint
  std::vector<double> arm_joints_;   ///< last arm joint positions (order of hsr.arm.joints)
  bool shut_down_ = false;
};

}  // namespace coco::ros1_bridge
