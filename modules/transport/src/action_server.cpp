#include "coco/transport/action_server.h"

#include <spdlog/spdlog.h>

#include <stdexcept>
#include <utility>

#include "coco/core/util.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::transport {

void ActionBackend::Preempt(int64_t id, const std::string& /*reason*/) {
  throw std::logic_error("ActionBackend::Preempt(" + std::to_string(id) +
                         "): a synchronous backend never has a running command");
}

ActionServer::ActionServer(Bus* bus, ActionBackend* backend, core::CameraConfig camera)
    : bus_(bus), backend_(backend), camera_(camera) {
  bus_->Subscribe<coco_lcm::action_command_t>(
      kActionCommand, [this](const coco_lcm::action_command_t& m) { OnCommand(m); });
}

std::optional<int64_t> ActionServer::running() const {
  if (!running_) return std::nullopt;
  return running_->id;
}

void ActionServer::OnCommand(const coco_lcm::action_command_t& msg) {
  // Invalid content throws InvalidMessage: the Bus logs it with the channel and counts it.
  const core::Action action = DecodeAction(msg);
  const int64_t id = msg.command_id;
  auto reject = [&](const std::string& why) {
    core::ActionResult r;
    r.outcome = core::ActionOutcome::kRejected;
    r.reason = why;
    PublishStatus(id, action.kind, r);
  };
  if (id <= 0) return reject("command_id must be > 0, got " + std::to_string(id));
  if (running_ && running_->id == id) return;  // duplicate delivery
  if (auto it = done_.find(id); it != done_.end()) return Replay(id, it->second);
  if (running_) {
    const int64_t old = running_->id;
    backend_->Preempt(old, "superseded by command " + std::to_string(id));
    if (running_) {
      throw std::logic_error("ActionBackend::Preempt did not finish command " +
                             std::to_string(old));
    }
  }
  if (const std::string why = backend_->Accept(id, action); !why.empty()) return reject(why);
  running_ = Running{id, action.kind};
  core::ActionResult running;
  running.outcome = core::ActionOutcome::kRunning;
  PublishStatus(id, action.kind, running);
  std::optional<ActionDone> done = backend_->Run(id, action);
  if (done) Finish(id, std::move(*done));
}

void ActionServer::Finish(int64_t id, ActionDone done) {
  if (!running_ || running_->id != id) {
    throw std::logic_error("ActionServer::Finish(" + std::to_string(id) + "): " +
                           (running_ ? "command " + std::to_string(running_->id) + " is running"
                                     : std::string("nothing is running")));
  }
  const core::ActionKind kind = running_->kind;
  running_.reset();
  if (done.observation) {
    done.observation->command_id = id;
    bus_->Publish(kObservation, EncodeObservation(*done.observation, camera_, core::NowUtime()));
  }
  backend_->PublishRobotState();
  PublishStatus(id, kind, done.result);
  Remember(id, kind, std::move(done));
  ++handled_;
}

void ActionServer::Replay(int64_t id, const Stored& s) {
  spdlog::info("command {} was already executed: replaying its result", id);
  if (s.done.observation) {
    bus_->Publish(kObservation, EncodeObservation(*s.done.observation, camera_, core::NowUtime()));
  }
  backend_->PublishRobotState();
  bus_->Publish(kActionStatus, EncodeActionStatus(s.done.result, id, s.kind, core::NowUtime()));
  ++handled_;
}

void ActionServer::PublishStatus(int64_t id, core::ActionKind kind, const core::ActionResult& r) {
  bus_->Publish(kActionStatus, EncodeActionStatus(r, id, kind, core::NowUtime()));
  if (r.outcome != core::ActionOutcome::kRunning) {
    spdlog::info("command {} {}: {} after {:.2f} s{}{}", id, core::ToString(kind),
                 core::ToString(r.outcome), r.duration_s, r.reason.empty() ? "" : ": ", r.reason);
  }
}

void ActionServer::Remember(int64_t id, core::ActionKind kind, ActionDone done) {
  done_[id] = Stored{kind, std::move(done)};
  done_order_.push_back(id);
  if (done_order_.size() > kMaxDone) {
    done_.erase(done_order_.front());
    done_order_.pop_front();
  }
}

}  // namespace coco::transport
