#include "coco/sim_node/sim_node.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include <spdlog/spdlog.h>

#include "coco/core/util.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::sim {

SimNode::SimNode(Simulator* sim, transport::Bus* bus, core::CameraConfig camera)
    : sim_(sim), bus_(bus), camera_(camera), known_(sim->KnownLayout()) {
  bus_->Subscribe<coco_lcm::action_command_t>(
      transport::kActionCommand, [this](const coco_lcm::action_command_t& m) { OnCommand(m); });
}

void SimNode::PublishWorld() {
  bus_->Publish(transport::kWorld, transport::EncodeWorld(known_, core::NowUtime()));
}

void SimNode::PublishRobotState() {
  bus_->Publish(transport::kRobotState,
                transport::EncodeRobotState(sim_->state(), core::NowUtime()));
}

void SimNode::OnCommand(const coco_lcm::action_command_t& msg) {
  const core::Action action = transport::DecodeAction(msg);  // throws InvalidMessage
  auto status = [&](const core::ActionResult& r) {
    bus_->Publish(transport::kActionStatus,
                  transport::EncodeActionStatus(r, msg.command_id, action.kind, core::NowUtime()));
  };
  if (msg.command_id <= 0) {
    core::ActionResult r;
    r.outcome = core::ActionOutcome::kRejected;
    r.reason = "command_id must be > 0, got " + std::to_string(msg.command_id);
    status(r);
    return;
  }
  const bool repeated = sim_->Executed(msg.command_id);
  if (!repeated) {
    core::ActionResult running;
    running.outcome = core::ActionOutcome::kRunning;
    status(running);
  }
  const ExecutedAction done = sim_->ExecuteOnce(msg.command_id, action, nullptr);
  if (realtime_factor_ > 0.0 && !repeated) {
    // Paced execution blocks this node's loop, like a robot busy with the action.
    std::this_thread::sleep_for(std::chrono::duration<double>(
        std::min(30.0, done.result.duration_s * realtime_factor_)));
  }
  if (done.observation)
    bus_->Publish(transport::kObservation,
                  transport::EncodeObservation(*done.observation, camera_, core::NowUtime()));
  // Robot state before the status: the executor plans from the state it holds when the
  // status arrives, so it must already be the post-action state.
  PublishRobotState();
  status(done.result);
  ++handled_;
  spdlog::info("command {} {}{}: {} ({:.2f} s simulated{}{})", msg.command_id,
               core::ToString(action.kind), repeated ? " (repeat)" : "",
               core::ToString(done.result.outcome), done.result.duration_s,
               done.result.reason.empty() ? "" : "; ", done.result.reason);
}

}  // namespace coco::sim
