// The whole stack in one process against the simulator, no LCM: the services the nodes run
// (estimator::Session, planner::PlanService, executor::EpisodeManager, llm::Gateway::Ask)
// driven by one event loop, with the simulator in place of the robot. The benchmark runs
// thousands of these episodes; tests compare one against the multi-process run.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coco/core/camera.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/estimator/config.h"
#include "coco/core/llm_query.h"
#include "coco/executor/episode.h"
#include "coco/llm/config.h"
#include "coco/planner/planner.h"
#include "coco/simulator/sim_config.h"

namespace coco::llm {
class Gateway;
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
  /// Throws core::ConfigError naming file:line:col and key.
  static StackConfig Load(const std::string& path);
};

/// Answers the estimator's LLM queries. The default asks an llm::Gateway.
using AnswerFn =
    std::function<core::LlmAnswer(const core::LlmQuery&, std::string* fallback_reason)>;
AnswerFn GatewayAnswers(llm::Gateway* gateway);

struct InProcessOptions {
  std::string method = "mcqa_comodel";
  std::string episode_id = "in-process";
  std::string target;       ///< "" = the household's task
  std::string goal_surface; ///< "" = the household's task
  int replan_limit = 0;     ///< <= 0: executor config
  /// For the oracle / human_prior methods: priors over rooms and surfaces (household order)
  /// given by the caller instead of the LLM.
  std::vector<double> given_room_prior, given_surface_prior;
  /// Called after every step (plan, action, belief) for narration; may be empty.
  std::function<void(const std::string& event)> on_event;
  /// Called before the simulator runs each command, with the estimator's belief at that
  /// moment (e.g. to check what the report says about a look); may be empty.
  std::function<void(const core::Action& action, const core::BeliefState& belief)> on_command;
};

struct InProcessResult {
  core::EpisodeReport report;
  int64_t llm_queries = 0;  ///< queries the estimator asked
  double sim_time_s = 0.0;  ///< simulator clock at the end [s]
};

/// Runs one fetch episode on `truth` (a household with object placements). Deterministic
/// for a given config seed, household and LLM answers.
InProcessResult RunInProcess(const core::Household& truth, const StackConfig& cfg,
                             const InProcessOptions& options, const AnswerFn& answers);

}  // namespace coco::stack
