// coco_executor: runs fetch episodes over LCM. Listens to COCO_TASK, COCO_PLAN,
// COCO_ACTION_STATUS, COCO_OBSERVATION, COCO_BELIEF, COCO_ROBOT_STATE, COCO_LLM_REPLY;
// publishes COCO_PLAN_REQUEST, COCO_ACTION_CMD, COCO_EPISODE_REPORT. The episode state is
// written to --state after every event, so a restarted executor resumes where it was.
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "coco/core/util.h"
#include "coco/executor/episode.h"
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
    last_ = r;
    bus_->Publish(transport::kEpisodeReport, transport::EncodeEpisodeReport(r, core::NowUtime()));
  }
  const core::EpisodeReport& last() const { return last_; }

 private:
  transport::Bus* bus_;
  core::EpisodeReport last_;
};

class ExecutorNode {
 public:
  ExecutorNode(const ExecutorConfig& cfg, transport::Bus* bus, std::string state_path)
      : cfg_(cfg), bus_(bus), port_(bus), state_path_(std::move(state_path)) {
    using namespace transport;
    bus_->Subscribe<coco_lcm::task_t>(kTask, [this](const coco_lcm::task_t& m) { OnTask(m); });
    bus_->Subscribe<coco_lcm::plan_t>(kPlan, [this](const coco_lcm::plan_t& m) {
      if (episode_) episode_->OnPlan(DecodePlan(m), core::MonotonicSeconds());
      Save();
    });
    bus_->Subscribe<coco_lcm::action_status_t>(kActionStatus, [this](const coco_lcm::action_status_t& m) {
      if (episode_) episode_->OnActionStatus(m.command_id, DecodeActionStatus(m), core::MonotonicSeconds());
      Save();
    });
    bus_->Subscribe<coco_lcm::observation_t>(kObservation, [this](const coco_lcm::observation_t& m) {
      if (episode_) episode_->OnObservation(DecodeObservation(m));
      Save();
    });
    bus_->Subscribe<coco_lcm::belief_t>(kBelief, [this](const coco_lcm::belief_t& m) {
      belief_seq_ = std::max(belief_seq_, m.seq);
      for (const auto& o : m.objects) tracked_.insert(o.object);
      if (episode_) episode_->OnBelief(m.seq, m.last_command_id, core::MonotonicSeconds());
      MaybeStart();
      Save();
    });
    bus_->Subscribe<coco_lcm::robot_state_t>(kRobotState, [this](const coco_lcm::robot_state_t& m) {
      robot_ = DecodeRobotState(m);
      if (episode_) episode_->OnRobotState(*robot_);
      MaybeStart();
    });
    bus_->Subscribe<coco_lcm::llm_reply_t>(kLlmReply, [this](const coco_lcm::llm_reply_t& m) {
      if (m.status == coco_lcm::llm_reply_t::OK) return;
      const std::string what = "llm " + m.object + ": " + m.reason;
      // The estimator asks for its priors when the task arrives, before it publishes the
      // first belief that lets the episode start: keep those answers for the report.
      if (pending_) {
        if (std::find(early_fallbacks_.begin(), early_fallbacks_.end(), what) == early_fallbacks_.end())
          early_fallbacks_.push_back(what);
      } else if (episode_) {
        episode_->NoteFallback(what);
      }
    });
    Load();
  }

  void Tick() {
    if (episode_ && !episode_->finished()) {
      episode_->Tick(core::MonotonicSeconds());
      Save();
    }
    // Progress report at a slow rate so late monitors see the state.
    if (episode_ && ++ticks_ % 10 == 0) port_.Report(episode_->report());
  }

 private:
  void OnTask(const coco_lcm::task_t& m) {
    if (m.target_object.empty()) throw transport::InvalidMessage("field target_object is empty");
    if (m.goal_surface.empty()) throw transport::InvalidMessage("field goal_surface is empty");
    if (episode_ && task_.episode_id == m.episode_id) {
      port_.Report(episode_->report());  // a repeated task: acknowledge with our progress
      return;
    }
    if (pending_ && task_.episode_id == m.episode_id) return;  // repeated while waiting to start
    if (m.episode_id != task_.episode_id) early_fallbacks_.clear();
    task_ = {m.episode_id, m.target_object, m.goal_surface, "", m.replan_limit};
    episode_.reset();
    pending_ = true;
    spdlog::info("task {}: bring {} to {}", m.episode_id, m.target_object, m.goal_surface);
    MaybeStart();
  }

  // Starts a pending task once the robot state and a belief that tracks the target exist.
  void MaybeStart() {
    if (!robot_) return;
    if (resume_ && episode_) {
      resume_ = false;
      spdlog::info("resuming episode {} from {} ({})", task_.episode_id, state_path_,
                   Episode::ToString(episode_->state()));
      episode_->Resume(*robot_, belief_seq_, core::MonotonicSeconds());
      return;
    }
    if (!pending_ || !tracked_.count(task_.target_object)) return;
    pending_ = false;
    episode_ = std::make_unique<Episode>(cfg_, &port_);
    episode_->set_next_command_id(next_command_id_);
    episode_->Start(task_, *robot_, belief_seq_, core::MonotonicSeconds());
    for (const auto& f : early_fallbacks_) episode_->NoteFallback(f);
    early_fallbacks_.clear();
    Save();
  }

  void Save() {
    if (!episode_ || state_path_.empty()) return;
    next_command_id_ = episode_->next_command_id();
    try {
      core::WriteFileAtomic(state_path_, episode_->Snapshot());
    } catch (const std::exception& e) {
      spdlog::error("cannot save episode state: {}", e.what());
    }
  }

  void Load() {
    std::string text;
    if (state_path_.empty() || !core::ReadFile(state_path_, &text)) return;
    try {
      auto ep = std::make_unique<Episode>(cfg_, &port_);
      ep->Restore(text);
      next_command_id_ = ep->next_command_id();
      if (ep->finished()) {
        spdlog::info("last episode in {} had finished; waiting for a task", state_path_);
        return;
      }
      task_ = {ep->report().episode_id, ep->report().target_object, ep->report().goal_surface,
               ep->report().method, 0};
      episode_ = std::move(ep);
      resume_ = true;
    } catch (const std::exception& e) {
      spdlog::error("{}: unreadable episode state ({}); starting fresh", state_path_, e.what());
    }
  }

  ExecutorConfig cfg_;
  transport::Bus* bus_;
  LcmPort port_;
  std::string state_path_;
  std::unique_ptr<Episode> episode_;
  Task task_;
  bool pending_ = false;
  bool resume_ = false;
  std::optional<core::RobotState> robot_;
  int64_t belief_seq_ = 0;
  int64_t next_command_id_ = 1;
  std::set<std::string> tracked_;
  std::vector<std::string> early_fallbacks_;  ///< LLM fallbacks of the pending task
  int ticks_ = 0;
};

}  // namespace
}  // namespace coco::executor

int main(int argc, char** argv) {
  CLI::App app{"coco_executor: plan-execute-observe-replan episodes over LCM"};
  std::string config = "config/coco.yaml", url, state = "build/state/executor.json";
  app.add_option("--config", config, "config file")->check(CLI::ExistingFile);
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--state", state, "episode state file (\"\" = none)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_executor");
    auto root = coco::core::ConfigReader::FromFile(config);
    coco::executor::ExecutorConfig cfg;
    coco::core::ReadSection(root, "executor", &cfg);
    root.FinishSections(coco::core::KnownConfigSections());
    if (!state.empty()) std::filesystem::create_directories(std::filesystem::path(state).parent_path());
    coco::transport::Bus bus(url);
    coco::transport::Loop loop(&bus);
    coco::transport::Heartbeat heartbeat(&bus, &loop, "coco_executor");
    coco::executor::ExecutorNode node(cfg, &bus, state);
    loop.AddTimer(0.2, [&] { node.Tick(); });
    spdlog::info("ready on {}", bus.url());
    return loop.Run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return coco::core::ExitCodeFor(e);
  }
}
