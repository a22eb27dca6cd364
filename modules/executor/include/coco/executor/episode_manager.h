// The coco_executor process without its transport: one Episode at a time, started when the
// task, the robot state and a belief that tracks the target are all there; repeated tasks
// acknowledged, not restarted; the episode persisted after every event and resumed after a
// restart; LLM fallbacks that arrive before the start kept for the report. The LCM node
// (executor_node.cpp) and the in-process harness (sim/stack) both drive this class.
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

 private:
  void MaybeStart(double now_s);
  void Save();
  void Load();

  ExecutorConfig cfg_;
  EpisodePort* port_;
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

}  // namespace coco::executor
