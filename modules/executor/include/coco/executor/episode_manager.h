// The coco_executor process without its transport: one Episode at a time, started when the
// task, the robot state and a belief that tracks the target are all there; repeated tasks
// acknowledged, not restarted; the episode persisted after every event and resumed after a
// restart; LLM fallbacks that arrive before the start kept for the report. What an episode sends
// (plan requests, commands, reports) goes out only once the state that sent it is written, so
// a restart never forgets a command it sent (a full disk holds the episode, it does not lose it).
// The LCM node (executor_node.cpp) and the in-process harness (sim/stack) both drive this class.
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "coco/core/episode.h"
#include "coco/core/robot.h"
#include "coco/executor/episode.h"

namespace coco::executor {

class EpisodeManager {
 public:
  /// `port` must outlive this. `state_path` "" = no persistence; otherwise the episode held
  /// there is loaded now and resumed once a robot state arrives.
  EpisodeManager(const ExecutorConfig& cfg, EpisodePort* port, std::string state_path);

  /// A task (throws std::invalid_argument naming the empty field). The same episode_id again
  /// is answered with the progress report, not restarted.
  void OnTask(const Task& task, double now_s);
  void OnPlan(const core::Plan& plan, double now_s);
  void OnActionStatus(int64_t command_id, const core::ActionResult& result, double now_s);
  void OnObservation(const core::Observation& obs);
  /// A belief: its seq, the newest command folded into it, the objects it tracks.
  void OnBelief(int64_t seq, int64_t last_command_id, const std::vector<std::string>& tracked,
                double now_s);
  void OnRobotState(const core::RobotState& robot, double now_s);
  /// An LLM answer that fell back (`what` names the question and the reason).
  void OnLlmFallback(const std::string& what);
  /// Timeouts; a progress report every 10th call.
  void Tick(double now_s);

  /// The running (or last) episode, null before the first start.
  const Episode* episode() const { return episode_.get(); }
  bool finished() const { return episode_ && episode_->finished(); }
  /// The episode state file holds the last event (false while it cannot be written).
  bool durable() const { return durable_; }
  /// Why it cannot be written, and for how long ("" when durable).
  std::string durability() const;

 private:
  void MaybeStart(double now_s);
  /// Writes the state file; false (logged, rate-limited) if it cannot.
  bool Save(double now_s);
  /// Save(), then lets what the episode sent since the last commit go out; if the state
  /// cannot be written it is held (a restart must never have sent more than it remembers:
  /// a command id it does not know about would be reused) and retried by Tick().
  void Commit(double now_s);
  void Load();

  /// The episode's outgoing messages, held until the state that produced them is written.
  class HoldingPort : public EpisodePort {
   public:
    explicit HoldingPort(EpisodePort* out) : out_(out) {}
    void RequestPlan(const core::PlanRequest& r) override;
    void SendAction(int64_t id, const core::Action& a) override;
    void Report(const core::EpisodeReport& r) override;
    void Flush();
    bool empty() const { return held_.empty(); }
    /// While held across commits, a newer plan request or report replaces an older one and
    /// a command id already held is not held twice (the queue stays bounded).
    bool holding = false;

   private:
    struct Out {
      int kind;  // 0 plan request, 1 action, 2 report
      core::PlanRequest request;
      int64_t id = 0;
      core::Action action;
      core::EpisodeReport report;
    };
    EpisodePort* out_;
    std::vector<Out> held_;
  };

  ExecutorConfig cfg_;
  HoldingPort hold_;  ///< what the episodes send goes through here to the real port
  EpisodePort* port_ = &hold_;
  std::string state_path_;
  bool durable_ = true;
  double unsaved_since_s_ = 0.0, last_save_log_s_ = 0.0;
  int64_t failed_saves_ = 0;
  std::string unsaved_reason_;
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
  double last_now_s_ = 0.0;  ///< the newest time an event came with [s]
};

}  // namespace coco::executor
