// The LCM side of coco_executor (lcm/executor_lcm.h).
#include "lcm/executor_lcm.h"

#include <spdlog/spdlog.h>

#include <string>
#include <vector>

#include "coco/core/util.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/task_t.hpp"

namespace coco::executor {

void LcmPort::RequestPlan(const core::PlanRequest& r) {
  spdlog::info("plan request {} (belief seq >= {})", r.request_id, r.belief_seq);
  bus_->Publish(transport::kPlanRequest, transport::EncodePlanRequest(r, core::NowUtime()));
}

void LcmPort::SendAction(int64_t id, const core::Action& a) {
  spdlog::info("command {}: {} {} {}", id, core::ToString(a.kind), a.object, a.surface);
  bus_->Publish(transport::kActionCommand, transport::EncodeAction(a, id, core::NowUtime()));
}

void LcmPort::Report(const core::EpisodeReport& r) {
  bus_->Publish(transport::kEpisodeReport, transport::EncodeEpisodeReport(r, core::NowUtime()));
}

void Wire(transport::Bus* bus, EpisodeManager* m) {
  using namespace transport;
  auto now = [] { return core::MonotonicSeconds(); };
  bus->Subscribe<coco_lcm::task_t>(kTask, [=](const coco_lcm::task_t& t) {
    m->OnTask({t.episode_id, t.target_object, t.goal_surface, "", t.replan_limit}, now());
  });
  bus->Subscribe<coco_lcm::plan_t>(
      kPlan, [=](const coco_lcm::plan_t& p) { m->OnPlan(DecodePlan(p), now()); });
  bus->Subscribe<coco_lcm::action_status_t>(kActionStatus, [=](const coco_lcm::action_status_t& s) {
    m->OnActionStatus(s.command_id, DecodeActionStatus(s), now());
  });
  bus->Subscribe<coco_lcm::observation_t>(kObservation, [=](const coco_lcm::observation_t& o) {
    m->OnObservation(DecodeObservation(o));
  });
  bus->Subscribe<coco_lcm::belief_t>(kBelief, [=](const coco_lcm::belief_t& b) {
    std::vector<std::string> tracked;
    for (const auto& o : b.objects) tracked.push_back(o.object);
    m->OnBelief(b.seq, b.last_command_id, tracked, now());
  });
  bus->Subscribe<coco_lcm::robot_state_t>(kRobotState, [=](const coco_lcm::robot_state_t& r) {
    m->OnRobotState(DecodeRobotState(r), now());
  });
  bus->Subscribe<coco_lcm::llm_reply_t>(kLlmReply, [=](const coco_lcm::llm_reply_t& r) {
    if (r.status != coco_lcm::llm_reply_t::OK)
      m->OnLlmFallback("llm " + r.object + ": " + r.reason);
  });
}

}  // namespace coco::executor
