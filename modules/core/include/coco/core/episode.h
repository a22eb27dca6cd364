// Plan requests, plans and episode reports as plain data (no LCM), shared by the planner,
// the executor, the benchmark and the codecs.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coco/core/robot.h"

namespace coco::core {

/// Numeric values equal the plan_t constants.
enum class PlanStatus : int8_t { kSolved = 1, kNoPlan = 2, kTimeout = 3, kInvalidInput = 4 };
const char* ToString(PlanStatus s);

struct PlanRequest {
  int64_t request_id = 0;
  std::string target_object;
  std::string goal_surface;
  RobotState robot;
  int64_t belief_seq = 0;      ///< plan against a belief at least this recent
  double time_budget_s = 5.0;  ///< planner wall-time budget [s]
  uint64_t seed = 0;
};

struct Plan {
  int64_t request_id = 0;
  PlanStatus status = PlanStatus::kNoPlan;
  std::string reason;
  std::vector<Action> actions;
  double cost = 0.0;
  double planning_time_s = 0.0;  ///< wall time [s]
  int64_t belief_seq = 0;
};

struct DetectRecord {
  std::string object, surface, room;
  bool found = false;
  double belief = 0.0;  ///< bel(x_r, x_s) of the looked-at surface when planned
  std::vector<std::string> co_detected;
};

struct EpisodeReport {
  std::string episode_id;
  std::string method;
  std::string target_object;
  std::string goal_surface;
  bool finished = false;
  bool success = false;
  std::string reason;
  int replans = 0;             ///< re-plans caused by a failed detect or a failed action
  int plans = 0;               ///< plans received in total
  double planning_s = 0.0;     ///< cumulative planner wall time [s]
  double execution_s = 0.0;    ///< cumulative action duration [s]
  double base_distance = 0.0;  ///< cumulative base path length [m]
  std::vector<DetectRecord> detects;
  std::vector<std::string> fallbacks;  ///< LLM fallbacks used, with reasons
};

}  // namespace coco::core
