// coco_ros1_bridge's translation object: makes a ROS 1 HSR look like coco_sim on LCM.
//
//   LCM in : COCO_ACTION_CMD (action_command_t)
//   LCM out: COCO_WORLD (known layout from a file), COCO_ROBOT_STATE, COCO_ACTION_STATUS,
//            COCO_OBSERVATION, COCO_HEARTBEAT
//   ROS    : move_base actionlib client, head/arm/gripper JointTrajectory publishers, robot pose
//            (/global_pose or tf), joint states, detections (coco_ros_msgs/DetectionArray)
//
// The wiring of four parts: the LCM side is transport::ActionServer (command ids, replay,
// statuses; this class is its asynchronous backend), master_watchdog.h (connects the ROS side
// once the master answers and after it restarts), hsr_actions.h (the HSR action state
// machine) and detections.h (detections -> observations).
//
// Everything runs on the one transport::Loop thread: a timer calls ros::spinOnce(), so ROS
// callbacks and LCM handlers never race. The ROS side is created only once the master answers
// (roscpp blocks inside NodeHandle/advertise while the master is down).
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "coco/core/camera.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco/transport/action_server.h"
#include "coco/transport/bus.h"

namespace coco::ros1_bridge {

struct BridgeOptions {
  HsrConfig hsr;
  core::CameraConfig camera;
  core::RobotConfig robot;
  core::Household known;  ///< published on COCO_WORLD (ground truth stripped)
};

struct RosSide;
struct MeasuredState;
class MasterWatchdog;
class HsrActions;

class Bridge : public transport::ActionBackend {
 public:
  /// ros::init must have been called. Adds its timers to `loop`.
  Bridge(BridgeOptions opts, transport::Bus* bus, transport::Loop* loop,
         transport::Heartbeat* heartbeat);
  ~Bridge() override;
  Bridge(const Bridge&) = delete;
  Bridge& operator=(const Bridge&) = delete;

  /// Cancels active goals (the active command ends PREEMPTED) and shuts roscpp down.
  void Shutdown();

 private:
  // transport::ActionBackend
  std::string Accept(int64_t id, const core::Action& action) override;
  std::optional<transport::ActionDone> Run(int64_t id, const core::Action& action) override;
  void Preempt(int64_t id, const std::string& reason) override;
  void PublishRobotState() override { PublishState(); }

  void Tick();
  void Connect();
  void Disconnect();
  void PublishState();
  void PublishWorld();

  BridgeOptions opts_;
  transport::Bus* bus_;
  std::unique_ptr<MasterWatchdog> watchdog_;
  std::unique_ptr<MeasuredState> measured_;
  std::unique_ptr<RosSide> ros_;
  transport::ActionServer server_;
  std::unique_ptr<HsrActions> actions_;
  bool shut_down_ = false;
};

}  // namespace coco::ros1_bridge
