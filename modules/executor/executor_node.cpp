// coco_executor: runs fetch episodes over LCM. Listens to COCO_TASK, COCO_PLAN,
// COCO_ACTION_STATUS, COCO_OBSERVATION, COCO_BELIEF, COCO_ROBOT_STATE, COCO_LLM_REPLY;
// publishes COCO_PLAN_REQUEST, COCO_ACTION_CMD, COCO_EPISODE_REPORT. Wiring only: the
// executor::EpisodeManager starts, resumes and persists (--state) the episodes.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "coco/core/cli.h"
#include "coco/core/util.h"
#include "coco/executor/episode_manager.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/task_t.hpp"

namespace coco::executor {
namespace {

class LcmPort : public EpisodePort {
 public:
  explicit LcmPort(transport::Bus* bus) : bus_(bus) {}
  void RequestPlan(const core::PlanRequest& r) override {
    spdlog::info("plan request {} (belief seq >= {})", r.request_id, r.belief_seq);
    bus_->Publish(transport::kPlanRequest, transport::EncodePlanRequest(r, core::NowUtime()));
  }
  void SendAction(int64_t id, const core::Action& a) override {
    spdlog::info("command {}: {} {} {}", id, core::ToString(a.kind), a.object, a.surface);
    bus_->Publish(transport::kActionCommand, transport::EncodeAction(a, id, core::NowUtime()));
  }
  void Report(const core::EpisodeReport& r) override {
    bus_->Publish(transport::kEpisodeReport, transport::EncodeEpisodeReport(r, core::NowUtime()));
  }

 private:
  transport::Bus* bus_;
};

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
}  // namespace
}  // namespace coco::executor

int main(int argc, char** argv) {
  CLI::App app{"coco_executor: plan-execute-observe-replan episodes over LCM"};
  std::string url, state = "build/state/executor.json";
  coco::core::ConfigOptions copts;
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--state", state, "episode state file (\"\" = none)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_executor");
    auto root = coco::core::ConfigReader::FromFiles(copts.files);
    coco::executor::ExecutorConfig cfg;
    coco::core::ReadSection(root, "executor", &cfg);
    root.FinishSections(coco::core::KnownConfigSections());
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    coco::transport::Bus bus(url);
    coco::transport::Loop loop(&bus);
    coco::transport::Heartbeat heartbeat(&bus, &loop, "coco_executor");
    coco::executor::LcmPort port(&bus);
    coco::executor::EpisodeManager manager(cfg, &port, state);
    coco::executor::Wire(&bus, &manager);
    loop.AddTimer(0.2, [&] {  // timeouts and re-sends; a state file that cannot be written
      manager.Tick(coco::core::MonotonicSeconds());
      heartbeat.set_status(manager.durable() ? "ok" : "degraded", manager.durability());
    });
    spdlog::info("ready on {}", bus.url());
    return loop.Run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return coco::core::ExitCodeFor(e);
  }
}
