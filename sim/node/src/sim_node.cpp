// SimNode (coco/sim_node/sim_node.h): the world and robot state it publishes and the actions
// it runs; loading scenarios on request is sim_node_scenarios.cpp.
#include "coco/sim_node/sim_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <thread>

#include "coco/core/util.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::sim_node {

SimNode::SimNode(Simulator* sim, transport::Bus* bus, core::CameraConfig camera)
    : sim_(sim), bus_(bus), known_(sim->KnownLayout()), server_(bus, this, camera) {}

void SimNode::PublishWorld() {
  bus_->Publish(transport::kWorld, transport::EncodeWorld(known_, core::NowUtime()));
}

void SimNode::PublishRobotState() {
  bus_->Publish(transport::kRobotState,
                transport::EncodeRobotState(sim_->state(), core::NowUtime()));
}

std::optional<transport::ActionDone> SimNode::Run(int64_t id, const core::Action& action) {
  // ExecuteOnce: even an id the server no longer remembers is not executed twice.
  bool repeated = false;
  const sim::ExecutedAction done = sim_->ExecuteOnce(id, action, &repeated);
  if (realtime_factor_ > 0.0 && !repeated) {
    // Paced execution blocks this node's loop, like a robot busy with the action.
    std::this_thread::sleep_for(
        std::chrono::duration<double>(std::min(30.0, done.result.duration_s * realtime_factor_)));
  }
  return transport::ActionDone{done.result, done.observation};
}

}  // namespace coco::sim_node
