// The HSR action state machine: one command at a time, executed through ROS (move_base
// goals, head / arm / gripper JointTrajectories, a detect's dwell window), advanced every
// tick, ended through transport::ActionServer::Finish.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "bridge.h"
#include "coco/core/robot.h"
#include "coco/transport/action_server.h"
#include "detections.h"
#include "ros_side.h"

namespace coco::ros1_bridge {

class HsrActions {
 public:
  /// All must outlive this. `measured` is read (pose, joints) and written (held_object).
  HsrActions(const BridgeOptions* opts, transport::ActionServer* server, MeasuredState* measured);
  ~HsrActions();
  HsrActions(const HsrActions&) = delete;
  HsrActions& operator=(const HsrActions&) = delete;

  /// What it acts through; null while no master is connected.
  void set_ros(RosSide* ros) { ros_ = ros; }
  /// Sets command `id` up as the active one (ROS connected, nothing active): "" or why it is
  /// rejected before anything moves (no pose for an aimed detect, head or lift limits).
  std::string Start(int64_t id, const core::Action& a);
  /// One step of the active command (every tick while connected).
  void Advance();
  /// Ends the active command, if any, cancelling its move_base goal first.
  void Cancel(core::ActionOutcome outcome, const std::string& reason);
  /// Ends the active command, if any: a successful pick/place sets/clears the held object,
  /// then the server publishes the result.
  void Finish(core::ActionOutcome outcome, const std::string& reason,
              std::optional<core::Observation> observation = std::nullopt);
  /// The active detect's open dwell window (detections are collected only then), or null.
  DetectionWindow* dwell_window();

 private:
  struct Active;
  void AdvanceHead(double now);
  void CancelRosGoal();

  const BridgeOptions* opts_;
  transport::ActionServer* server_;
  MeasuredState* measured_;
  RosSide* ros_ = nullptr;
  std::unique_ptr<Active> active_;
};

}  // namespace coco::ros1_bridge
