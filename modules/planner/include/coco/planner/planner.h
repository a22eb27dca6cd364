// The belief-space TAMP planner (SS-Replan style determinised replanning, CoCo-TAMP Sec. II):
// PDDL domain + streams (config/pddl/), a focused stream solver (focused.h), streams in C++
// (belief poses, inverse visibility, grasp, simplified HSR inverse kinematics, place poses,
// OMPL base motion with FCL collisions). DetectCost = c_a / bel(x_r, x_s) (core::DetectCost),
// MoveCost = 1 + base distance, pick and place cost 0.
//
// The plan achieves the goal under the most-likely determinisation (the detect succeeds and
// the object is at the detected belief pose); the executor runs it up to and including the
// first detect and asks again with the updated belief.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "coco/core/belief.h"
#include "coco/core/camera.h"
#include "coco/core/config.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/planner/collision.h"
#include "coco/planner/config.h"
#include "coco/planner/geodesic.h"
#include "coco/planner/motion.h"
#include "coco/planner/pddl.h"
#include "coco/planner/strips.h"

namespace coco::planner {

/// The request and status types are core's (core/episode.h), the ones on the wire: one type
/// from executor to planner, no conversion between them.
using core::PlanRequest;
using core::PlanStatus;

struct PlanResult {
  PlanStatus status;
  std::string reason;  ///< why, for anything but kSolved (or an early stop)
  std::vector<core::Action> actions;
  double total_cost = 0.0;
  double planning_time_s = 0.0;  ///< wall time of Solve [s]
  int iterations = 0;            ///< focused-solver iterations
  int stream_calls = 0;
  int stream_failures = 0;
  int64_t ompl_calls = 0;
  double search_s = 0.0;  ///< of planning_time_s: in the task search [s]
  double ground_s = 0.0;  ///< of planning_time_s: grounding the tasks [s]
};

class Planner {
 public:
  /// Loads and checks the PDDL files (throws PddlError / std::runtime_error). `visibility` may
  /// be null: then a view must be taken from the room of the surface (walls stand in for
  /// occlusion); it must outlive the planner. Solve() sets its dynamic occluders to the
  /// request's belief.occluders (the objects seen so far).
  Planner(const core::Household& known, const PlannerConfig& config,
          const core::CameraConfig& camera, const core::RobotConfig& robot,
          core::VisibilityModel* visibility);
  ~Planner();

  /// Plans `request` against `belief` (indexed like the known layout). request.seed seeds the
  /// samplers; request.time_budget_s <= 0 uses the config default.
  PlanResult Solve(const PlanRequest& request, const core::BeliefState& belief);

  const core::Household& household() const { return known_; }
  const CollisionWorld& collision() const { return *world_; }
  const Domain& domain() const { return domain_; }
  const StreamSet& streams() const { return streams_; }

 private:
  core::Household known_;
  PlannerConfig cfg_;
  core::CameraConfig cam_;
  core::RobotConfig robot_;
  core::VisibilityModel* vis_;
  Domain domain_;
  StreamSet streams_;
  std::unique_ptr<CollisionWorld> world_;
  std::unique_ptr<BaseMotionPlanner> motion_;
  std::unique_ptr<GeodesicMap> geodesic_;  // distance fields cached across solves
  Heuristic heuristic_ = Heuristic::kHff;
};

}  // namespace coco::planner
