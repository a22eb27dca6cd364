// The message side of coco_sim (kept out of coco_simulator, which links no LCM): decodes
// COCO_ACTION_CMD, drives the Simulator, publishes COCO_ACTION_STATUS / COCO_OBSERVATION /
// COCO_ROBOT_STATE / COCO_WORLD. Separate from the node's main() so it is tested over memq://.
#pragma once

#include "coco/core/camera.h"
#include "coco/simulator/simulator.h"
#include "coco/transport/bus.h"
#include "coco_lcm/action_command_t.hpp"

namespace coco::sim {

class SimNode {
 public:
  /// Subscribes to COCO_ACTION_CMD on `bus`. `sim` and `bus` must outlive this.
  SimNode(Simulator* sim, transport::Bus* bus, core::CameraConfig camera);

  /// The known layout (never the objects), for late joiners.
  void PublishWorld();
  void PublishRobotState();
  /// One command: RUNNING (new ids only), then the observation (detect), then the final
  /// status, then the robot state. A repeated id is answered with the stored result.
  void OnCommand(const coco_lcm::action_command_t& msg);

  int64_t commands_handled() const { return handled_; }
  /// Wall seconds per simulated second before publishing a result (SimConfig::realtime_factor).
  void set_realtime_factor(double f) { realtime_factor_ = f; }

 private:
  Simulator* sim_;
  transport::Bus* bus_;
  core::CameraConfig camera_;
  core::Household known_;
  int64_t handled_ = 0;
  double realtime_factor_ = 0.0;
};

}  // namespace coco::sim
