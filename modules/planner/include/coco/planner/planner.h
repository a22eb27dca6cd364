// The belief-space TAMP planner (SS-Replan style determinised replanning, CoCo-TAMP Sec. II):
// PDDL domain + streams (config/pddl/), a focused stream solver (focused.h), streams in C++
// (belief poses, inverse visibility, grasp, simplified HSR inverse kinematics, place poses,
// OMPL base motion with FCL collisions). DetectCost = c_a / bel(x_r, x_s) (core::DetectCost), MoveCost = 1 + base
// distance, pick and place cost 0.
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
#include "coco/core/shared_config.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/planner/collision.h"
#include "coco/planner/geodesic.h"
#include "coco/planner/motion.h"
#include "coco/planner/pddl.h"
#include "coco/planner/strips.h"

namespace coco::planner {

/// Section `planner:` of config/coco.yaml.
struct PlannerConfig {
  std::string domain_file = "config/pddl/domain.pddl";  ///< relative to the working dir
  std::string stream_file = "config/pddl/stream.pddl";
  std::string heuristic = "hff";    ///< hff, hadd, hmax or blind
  double search_weight = 1.0;       ///< weighted A*: f = g + w h (< 0: greedy best-first)
  double default_time_budget_s = 10.0;  ///< used when a request gives no budget [s]
  /// DetectCost = min(max, c_a / bel(x_r, x_s)) (Sec. II), in the unit of MoveCost (1 +
  /// metres driven): section detect_cost:, shared with the estimator, set by the loaders (not
  /// read by Read). docs/planner.md gives the measurement behind c_a's default.
  core::DetectCostConfig detect_cost;
  double vis_min_dist_m = 0.5;      ///< inverse-visibility ring around the pose [m]
  double vis_max_dist_m = 1.5;
  int vis_attempts = 500;           ///< base samples per inverse-visibility call
  /// Camera heights tried per view (evenly spaced over [camera.min_height_m, max_height_m];
  /// 1 = always the lowest). The view takes the height that sees the largest share of the
  /// belief's particles on the surface, the lowest unless a higher one sees
  /// view_height_min_gain more of it (the lift costs time).
  int view_heights = 3;
  double view_height_min_gain = 0.1;   ///< [share of particle weight, 0-1]
  int ik_attempts = 300;            ///< base samples per inverse-kinematics call
  double place_inset_m = 0.08;      ///< place points keep this far inside the top face [m]
  int place_max_samples = 10;       ///< place points per (object, surface) before giving up
  double clearance_m = 0.03;        ///< extra radius kept from geometry when planning [m]
  double collision_step_m = 0.02;   ///< collision-check spacing along base paths [m]
  double robot_height_m = 1.0;      ///< height of the base collision cylinder [m]
  std::string motion_planner = "rrtconnect";  ///< rrtconnect or prm
  double motion_time_s = 0.5;       ///< OMPL time limit per base motion [s]
  int64_t ompl_seed = 1;            ///< OMPL global seed (first planner in a process wins)
  int max_optimistic_level = 3;     ///< stream instance depth bound
  int stream_max_failures = 2;      ///< empty calls before a stream instance is given up
  int stream_max_fruitless = 8;     ///< failed calls a sampler may feed before retiring (0: never)
  int max_iterations = 60;          ///< focused-solver iterations per solve
  double cost_slack = 0.0;          ///< accept a plan within (1 + slack) x the lower bound
  double geodesic_cell_m = 0.25;    ///< grid cell of the MoveCost estimate map [m]
  bool grid_paths = true;           ///< try a shortcut geodesic-grid path before OMPL
  int sample_candidates = 4;        ///< valid base samples drawn per call; the best is kept
  double belief_wait_s = 0.5;       ///< node: wait this long for a newer belief [s]
  /// node: a request whose goal surface is not in the held layout (or with no layout yet)
  /// waits this long for a world that has it: the new household's COCO_WORLD can be late
  /// (lost in a flood, re-published every sim.world_period_s) [s]
  double world_wait_s = 3.0;
  void Read(core::ConfigReader& r);
};

/// The request and status types are core's (core/episode.h), the ones on the wire: one type
/// from executor to planner, no conversion between them.
using core::PlanRequest;
using core::PlanStatus;

struct PlanResult {
  PlanStatus status;
  std::string reason;               ///< why, for anything but kSolved (or an early stop)
  std::vector<core::Action> actions;
  double total_cost = 0.0;
  double planning_time_s = 0.0;     ///< wall time of Solve [s]
  int iterations = 0;               ///< focused-solver iterations
  int stream_calls = 0;
  int stream_failures = 0;
  int64_t ompl_calls = 0;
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
