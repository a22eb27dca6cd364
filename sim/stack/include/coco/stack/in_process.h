// The whole stack in one process against the simulator, no LCM: the services the nodes run
// (estimator::Session, planner::PlanService, executor::EpisodeManager, llm::Gateway::Ask)
// driven by one event loop, with the simulator in place of the robot. The benchmark runs
// thousands of these episodes; tests compare one against the multi-process run.
#pragma once

#include <functional>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "coco/core/camera.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/core/llm_query.h"
#include "coco/estimator/config.h"
#include "coco/executor/episode.h"
#include "coco/llm/config.h"
#include "coco/planner/planner.h"
#include "coco/simulator/sim_config.h"

namespace coco::llm {
class Gateway;
}
namespace coco::estimator {
class Session;
}
namespace coco::sim {
class Simulator;
}

namespace coco::stack {

/// Every module's config, read from one file (config/coco.yaml) exactly as the nodes read
/// their sections.
struct StackConfig {
  uint64_t seed = 1;
  core::CameraConfig camera;
  core::RobotConfig robot;
  estimator::EstimatorConfig estimator;
  planner::PlannerConfig planner;
  sim::SimConfig sim;
  executor::ExecutorConfig executor;
  llm::LlmConfig llm;
  /// The sections more than one module reads (core/shared_config.h): the canonical values;
  /// Share() copies them into the modules' configs (Read does; call it after a change).
  core::DetectCostConfig detect_cost;
  core::PriorConfig prior;
  void Share();
  /// Reads every section of `root` (not Finish: the caller decides what else it holds).
  void Read(core::ConfigReader& root);
  /// The stacked files (later ones override earlier ones key by key). Throws
  /// core::ConfigError naming file:line:col and key.
  static StackConfig Load(const std::vector<std::string>& files);
  static StackConfig Load(const std::string& path) { return Load(std::vector<std::string>{path}); }
};

/// Answers the estimator's LLM queries. The default asks an llm::Gateway.
using AnswerFn =
    std::function<core::LlmAnswer(const core::LlmQuery&, std::string* fallback_reason)>;
AnswerFn GatewayAnswers(llm::Gateway* gateway);

struct InProcessOptions {
  std::string method = "mcqa_comodel";
  std::string episode_id = "in-process";
  std::string target;        ///< "" = the household's task
  std::string goal_surface;  ///< "" = the household's task
  int replan_limit = 0;      ///< <= 0: executor config
  /// For the oracle / human_prior methods: priors over rooms and surfaces (household order)
  /// given by the caller instead of the LLM.
  std::vector<double> given_room_prior, given_surface_prior;
  /// Called after every step (plan, action, belief) for narration; may be empty.
  std::function<void(const std::string& event)> on_event;
  /// Called before the simulator runs each command, with the estimator's belief at that
  /// moment (e.g. to check what the report says about a look); may be empty.
  std::function<void(const core::Action& action, const core::BeliefState& belief)> on_command;
  /// Called with every look before the estimator applies it, with the estimator's session
  /// and the simulator's truth (to calibrate the observation model against what the
  /// simulated detector does: coco_bench --coverage-calibration); may be empty.
  std::function<void(const core::Observation& look, const estimator::Session& session,
                     const core::Household& truth)>
      on_look;
};

struct InProcessResult {
  core::EpisodeReport report;
  int64_t llm_queries = 0;  ///< queries the estimator asked
  double sim_time_s = 0.0;  ///< simulator clock at the end [s]
  /// move_base actions executed before the first look that saw the target (all of them if
  /// it was never seen).
  int moves_before_found = 0;
  /// Every class some look of the episode detected.
  std::set<std::string> seen_classes;
};

/// Runs one fetch episode on `truth` (a household with object placements). Deterministic
/// for a given config seed, household and LLM answers.
InProcessResult RunInProcess(const core::Household& truth, const StackConfig& cfg,
                             const InProcessOptions& options, const AnswerFn& answers);

/// One household, task after task, as a robot lives in it: one estimator session (its
/// household memory when estimator.memory.enabled), planner and simulator for the whole
/// sequence; each task starts where the last one ended. Between tasks the caller lets time
/// pass and people move things through simulator(). RunInProcess is one task of this.
class HouseholdRun {
 public:
  /// `method`: the estimator method (options.method of every task must equal it).
  HouseholdRun(const core::Household& truth, const StackConfig& cfg, const std::string& method);
  ~HouseholdRun();
  HouseholdRun(const HouseholdRun&) = delete;
  HouseholdRun& operator=(const HouseholdRun&) = delete;

  /// Runs one fetch task to its end (success or failure). `answers` answers this task's LLM
  /// queries (references answer from the current truth: simulator().truth()).
  InProcessResult RunTask(const InProcessOptions& options, const AnswerFn& answers);

  sim::Simulator& simulator();
  const estimator::Session& session() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace coco::stack
