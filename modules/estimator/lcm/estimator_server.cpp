#include "estimator_server.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>

#include "coco/core/util.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/task_t.hpp"

namespace coco::estimator {

namespace {
/// A place command is remembered until its status comes, at most this many of them.
constexpr size_t kMaxPlaces = 64;
}  // namespace

EstimatorServer::EstimatorServer(Session* session, const EstimatorConfig& cfg,
                                 std::string snapshot_path, transport::Bus* bus,
                                 transport::Loop* loop, transport::Heartbeat* heartbeat)
    : session_(session),
      cfg_(cfg),
      snapshot_path_(std::move(snapshot_path)),
      bus_(bus),
      heartbeat_(heartbeat) {
  using namespace transport;
  bus->Subscribe<coco_lcm::world_layout_t>(kWorld, [this](const coco_lcm::world_layout_t& m) {
    session_->SetWorld(DecodeWorld(m));
    After();
  });
  bus->Subscribe<coco_lcm::task_t>(kTask, [this](const coco_lcm::task_t& m) {
    if (m.target_object.empty()) throw InvalidMessage("task_t.target_object: empty");
    session_->SetTask({m.target_object}, m.episode_id,
                      m.utime > 0 ? static_cast<double>(m.utime) * 1e-6
                                  : std::numeric_limits<double>::quiet_NaN());
    After();
  });
  bus->Subscribe<coco_lcm::observation_t>(kObservation, [this](const coco_lcm::observation_t& m) {
    const core::Observation obs = DecodeObservation(m);  // throws naming the field
    last_time_s_ = std::max(last_time_s_, obs.time_s);
    session_->OnObservation(obs);
    After();
  });
  bus->Subscribe<coco_lcm::action_command_t>(
      kActionCommand, [this](const coco_lcm::action_command_t& m) {
        const core::ActionSpec* spec = core::FindActionByWire(m.kind);
        if (!spec || !spec->Has(core::kFlagPlaces)) return;  // the memory learns from places
        if (places_.size() >= kMaxPlaces) places_.erase(places_.begin());
        places_[m.command_id] = DecodeAction(m);
      });
  bus->Subscribe<coco_lcm::action_status_t>(
      kActionStatus, [this](const coco_lcm::action_status_t& m) {
        const auto it = places_.find(m.command_id);
        if (it == places_.end()) return;
        const core::ActionResult r = DecodeActionStatus(m);
        if (r.outcome == core::ActionOutcome::kRunning) return;
        last_time_s_ = std::max(last_time_s_, static_cast<double>(m.utime) * 1e-6);
        session_->OnActionResult(it->second, r, static_cast<double>(m.utime) * 1e-6);
        places_.erase(it);
        After();
      });
  bus->Subscribe<coco_lcm::memory_command_t>(kMemoryCommand,
                                             [this](const coco_lcm::memory_command_t& m) {
                                               CheckMemoryCommand(m);  // throws naming the field
                                               session_->Forget(m.reason);
                                               After();
                                             });
  bus->Subscribe<coco_lcm::llm_reply_t>(kLlmReply, [this](const coco_lcm::llm_reply_t& m) {
    if (m.status == coco_lcm::llm_reply_t::ERROR) {
      spdlog::warn("LLM request {} failed ({}); it will be re-asked", m.request_id, m.reason);
      return;
    }
    if (m.kind < 1 || m.kind > 5) return;  // not a kind this node asks (embeddings)
    session_->OnAnswer(m.request_id, static_cast<QueryKind>(m.kind), m.object, m.other_object,
                       DecodeLlmAnswer(m));
    After();
  });
  loop->AddTimer(cfg_.node_resend_period_s, [this] { SendPending(); });
  loop->AddTimer(cfg_.node_publish_period_s, [this] { Periodic(); });
  loop->AddTimer(cfg_.node_memory_period_s, [this] { PublishMemory(); });
  heartbeat_->set_status("ok", session_->detail());
}

void EstimatorServer::After() {
  bool publish = false;
  try {
    publish = session_->CommitChanges(snapshot_path_);
    if (!durable_)
      spdlog::info("snapshot {} written again after {:.1f} s", snapshot_path_,
                   core::MonotonicSeconds() - unsaved_since_s_);
    durable_ = true;
    unsaved_reason_.clear();
  } catch (const std::exception& e) {
    // A belief is published (acknowledged) only once it would survive a restart: while the
    // snapshot cannot be written (a full disk) the last saved belief is what goes out, and
    // the commit is retried every node_publish_period_s. The previous snapshot stays whole.
    if (durable_) {
      unsaved_since_s_ = core::MonotonicSeconds();
      spdlog::error("snapshot not written: {}; publishing the last saved belief until it is",
                    e.what());
    }
    durable_ = false;
    unsaved_reason_ = e.what();
  }
  if (publish) {
    saved_belief_ = transport::EncodeBelief(session_->estimator()->Export(cfg_.summary_particles),
                                            *session_->household(), core::NowUtime(), 1 << 20);
    saved_key_ = Key();
    PublishBelief();
    const Estimator* e = session_->estimator();
    const std::pair<std::string, int64_t> now{e->tag(), e->seq()};
    if (now != logged_) {  // the acknowledged belief, for the chaos soak's checks
      spdlog::info("belief seq={} of episode '{}' {}", now.second, now.first,
                   snapshot_path_.empty() ? "published" : "saved and published");
      logged_ = now;
    }
  }
  SendPending();
  if (const HouseholdMemory* m = session_->memory()) {
    // A changed memory goes out at once (and every node_memory_period_s anyway).
    const std::pair<size_t, double> now{m->size(), m->last_time_s()};
    if (durable_ && now != published_memory_) PublishMemory();
  }
  std::string detail = session_->detail();
  if (const HouseholdMemory* m = session_->memory())
    detail += "; memory " + std::to_string(m->size()) + " entries, " +
              std::to_string(m->ApproxBytes()) + " bytes";
  if (!durable_) {
    detail = "snapshot not written for " +
             std::to_string(static_cast<int>(core::MonotonicSeconds() - unsaved_since_s_)) +
             " s (" + unsaved_reason_ + "); belief held at seq " +
             std::to_string(saved_belief_ ? saved_belief_->seq : -1) + "; " + detail;
    heartbeat_->set_status("degraded", detail);
    return;
  }
  heartbeat_->set_status(session_->ready() ? "ok" : "waiting", detail);
}

void EstimatorServer::Periodic() {
  if (!durable_) After();  // retry the snapshot
  PublishBelief();
}

std::pair<std::string, std::string> EstimatorServer::Key() const {
  return {session_->household() ? session_->household()->name : "",
          session_->estimator() ? session_->estimator()->tag() : ""};
}

void EstimatorServer::PublishBelief() {  // the last saved belief (the in-process harness's summary)
  // Never one of another household or episode (a reset whose first belief is not saved yet).
  if (!saved_belief_ || !session_->ready() || saved_key_ != Key()) return;
  saved_belief_->utime = core::NowUtime();
  bus_->Publish(transport::kBelief, *saved_belief_);
}

core::MemorySummary EstimatorServer::MemorySummary() const {
  const HouseholdMemory* m = session_->memory();
  if (!m) return {};
  return m->Summary(std::max(last_time_s_, m->last_time_s()));
}

void EstimatorServer::PublishMemory() {
  const HouseholdMemory* m = session_->memory();
  if (!m || !durable_) return;  // like the belief: only what a restart would come back to
  published_memory_ = {m->size(), m->last_time_s()};
  bus_->Publish(transport::kMemory, transport::EncodeMemory(MemorySummary(), core::NowUtime()));
}

void EstimatorServer::SendPending() {
  for (const auto& o : session_->Pending())
    bus_->Publish(
        transport::kLlmRequest,
        transport::EncodeLlmRequest(o.query, o.request_id, "coco_estimator", core::NowUtime()));
}

}  // namespace coco::estimator
