// The episode state machine: plan -> execute up to and including the first detect ->
// wait for the belief that includes that look -> replan, until the goal holds or the
// replan limit is reached (Sec. II: determinised belief-space replanning as in SS-Replan).
//
// It is transport-agnostic: the LCM node and the in-process runner feed it events and
// carry out what it asks through an EpisodePort. No LCM here.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "coco/core/config.h"
#include "coco/core/episode.h"
#include "coco/core/robot.h"

namespace coco::executor {

struct ExecutorConfig {
  int replan_limit = 100;        ///< give up after this many replans (the paper: 100)
  double plan_budget_s = 5.0;    ///< planner wall-time budget per call [s]
  double plan_timeout_s = 15.0;  ///< no plan yet: ask again (a new request) after this [s]
  /// No plan yet: send the same request again this often [s] (a lost request or plan; the
  /// planner answers a repeated request from the plan it made). LCM is UDP: a message lost
  /// on a bad link used to cost the whole plan_timeout_s.
  double plan_resend_s = 1.5;
  /// Neither RUNNING nor the final status yet: re-send the command id this often [s]; once
  /// RUNNING came, every action_timeout_s. Safe at any period: the robot side ignores the id
  /// it is running and replays a finished one (ActionServer).
  double action_resend_s = 1.5;
  double action_timeout_s = 10.0;
  /// After a detect, no belief with it yet: re-send the detect's id this often [s], so the
  /// robot replays the look (a lost observation) and its status; the estimator applies a look
  /// once. After belief_timeout_s, replan on the newest belief.
  double belief_resend_s = 2.0;
  double belief_timeout_s = 20.0;  ///< after a detect, wait at most this for the belief [s]
  /// Give up ("stuck") after this many planner failures in a row with no new evidence in
  /// between: replanning on an unchanged belief rarely finds what the last calls did not,
  /// and spinning to replan_limit hides why the episode failed. 0 = never.
  int no_plan_limit = 5;
  uint64_t seed = 1;  ///< base seed for plan requests (seed + plan index)
  void Read(core::ConfigReader& r);
};

/// Where the episode's requests go (LCM in the node, direct calls in-process).
class EpisodePort {
 public:
  virtual ~EpisodePort() = default;
  virtual void RequestPlan(const core::PlanRequest& request) = 0;
  virtual void SendAction(int64_t command_id, const core::Action& action) = 0;
  /// Progress after each step, and once with finished = true.
  virtual void Report(const core::EpisodeReport& report) = 0;
};

struct Task {
  std::string episode_id;
  std::string target_object;
  std::string goal_surface;
  std::string method;
  int replan_limit = 0;  ///< <= 0: ExecutorConfig::replan_limit
};

class Episode {
 public:
  enum class State { kIdle, kPlanning, kExecuting, kWaitingBelief, kDone };
  static const char* ToString(State s);

  Episode(const ExecutorConfig& cfg, EpisodePort* port);

  /// Starts (or restarts) the task from `robot`, planning against a belief >= belief_seq.
  void Start(const Task& task, const core::RobotState& robot, int64_t belief_seq, double now_s);

  void OnPlan(const core::Plan& plan, double now_s);
  void OnActionStatus(int64_t command_id, const core::ActionResult& result, double now_s);
  /// The observation a detect produced (for the report: found, co-detected classes).
  void OnObservation(const core::Observation& obs);
  /// A belief was published: `seq`, and the last detect command folded into it.
  void OnBelief(int64_t seq, int64_t last_command_id, double now_s);
  void OnRobotState(const core::RobotState& robot) { robot_ = robot; }
  /// Records an LLM fallback (reason) for the report.
  void NoteFallback(const std::string& what);
  /// Timeouts: re-sends requests and commands that got no answer.
  void Tick(double now_s);

  State state() const { return state_; }
  bool finished() const { return state_ == State::kDone; }
  const core::EpisodeReport& report() const { return report_; }
  int64_t next_command_id() const { return next_command_id_; }
  /// Continues command ids after a restart so the robot never sees a reused id.
  void set_next_command_id(int64_t id) { next_command_id_ = id; }

  /// Serialises the whole episode (task, counters, report, pending step) as JSON.
  std::string Snapshot() const;
  /// Restores from Snapshot(); the caller then calls Resume() to replan from the robot state.
  /// Until then the episode is paused: Tick, plans and action statuses are ignored (its
  /// timers and robot state belong to the process that died) and beliefs are only noted.
  void Restore(const std::string& snapshot);
  bool paused() const { return paused_; }
  /// After a restore: replan from the current robot state (counted as a replan only if an
  /// action was in flight).
  void Resume(const core::RobotState& robot, int64_t belief_seq, double now_s);

 private:
  void RequestPlan(double now_s);
  void SendNext(double now_s);
  void Replan(const std::string& why, double now_s);
  void Finish(bool success, const std::string& reason);
  using ObservedClasses = std::vector<std::string>;
  void FillDetect(const ObservedClasses& seen);
  int Limit() const;

  ExecutorConfig cfg_;
  EpisodePort* port_;
  Task task_;
  State state_ = State::kIdle;
  core::RobotState robot_;
  core::EpisodeReport report_;
  std::deque<core::Action> queue_;  ///< actions of the current plan still to send
  core::Action in_flight_;
  int64_t in_flight_id_ = 0;
  double sent_at_s_ = 0.0;  ///< the in-flight command was last sent [s]
  bool running_ = false;    ///< RUNNING came for the in-flight command
  int64_t request_id_ = 0;
  double requested_at_s_ = 0.0;      ///< the request was first sent [s]
  double resent_at_s_ = 0.0;         ///< ... and last sent, or the detect last re-sent [s]
  core::PlanRequest request_;        ///< the plan request in flight (re-sent as it is)
  int64_t belief_seq_ = 0;           ///< newest belief seen
  int64_t wait_for_command_ = 0;     ///< detect whose belief we wait for
  int64_t last_belief_command_ = 0;  ///< newest detect folded into a belief we saw
  double wait_since_s_ = 0.0;
  int64_t next_command_id_ = 1;
  int no_plan_streak_ = 0;                       ///< planner failures since the last solved plan
  bool paused_ = false;                          ///< restored, waiting for Resume()
  std::map<int64_t, ObservedClasses> observed_;  ///< recent observations by command id
};

}  // namespace coco::executor
