// The message side of coco_sim (kept out of coco_simulator, which links no LCM): executes
// COCO_ACTION_CMD through the shared transport::ActionServer (ids, replay, statuses) with the
// Simulator as its synchronous backend, and publishes COCO_ROBOT_STATE / COCO_WORLD. Separate
// from the node's main() so it is tested over memq://.
#pragma once

#include <optional>

#include "coco/core/camera.h"
#include "coco/simulator/simulator.h"
#include "coco/transport/action_server.h"
#include "coco/transport/bus.h"

namespace coco::sim {

class SimNode : public transport::ActionBackend {
 public:
  /// Subscribes to COCO_ACTION_CMD on `bus`. `sim` and `bus` must outlive this. A command:
  /// RUNNING (new ids only), the observation (detect), the robot state, the final status;
  /// a repeated id is answered with the stored result (transport::ActionServer).
  SimNode(Simulator* sim, transport::Bus* bus, core::CameraConfig camera);

  /// The known layout (never the objects), for late joiners.
  void PublishWorld();
  void PublishRobotState() override;

  int64_t commands_handled() const { return server_.handled(); }
  /// Wall seconds per simulated second before publishing a result (SimConfig::realtime_factor).
  void set_realtime_factor(double f) { realtime_factor_ = f; }

 private:
  std::optional<transport::ActionDone> Run(int64_t id, const core::Action& action) override;

  Simulator* sim_;
  transport::Bus* bus_;
  core::Household known_;
  double realtime_factor_ = 0.0;
  transport::ActionServer server_;
};

}  // namespace coco::sim
