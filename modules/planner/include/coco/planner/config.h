// The planner's configuration: section `planner:` of config/coco.yaml (every key documented
// here with its unit; defaults are the ones config/coco.yaml repeats).
#pragma once

#include <cstdint>
#include <string>

#include "coco/core/config.h"
#include "coco/core/shared_config.h"

namespace coco::planner {

/// Section `planner:` of config/coco.yaml.
struct PlannerConfig {
  std::string domain_file = "config/pddl/domain.pddl";  ///< relative to the working dir
  std::string stream_file = "config/pddl/stream.pddl";
  /// hff, hadd, hmax or blind. h_FF is not admissible: on the tasks it searched its plans were
  /// up to 39 % above Fast Downward's optimum, h_max's optimal at the same search time
  /// (docs/planner.md, "Measured against Fast Downward"); the switch waits for the paired
  /// benchmark of what it does to episodes.
  std::string heuristic = "hff";
  double search_weight = 1.0;           ///< weighted A*: f = g + w h (< 0: greedy best-first)
  double default_time_budget_s = 10.0;  ///< used when a request gives no budget [s]
  /// DetectCost = min(max, c_a / bel(x_r, x_s)) (Sec. II), in the unit of MoveCost (1 +
  /// metres driven): section detect_cost:, shared with the estimator, set by the loaders (not
  /// read by Read). docs/planner.md gives the measurement behind c_a's default.
  core::DetectCostConfig detect_cost;
  double vis_min_dist_m = 0.5;  ///< inverse-visibility ring around the pose [m]
  double vis_max_dist_m = 1.5;
  int vis_attempts = 500;  ///< base samples per inverse-visibility call
  /// Camera heights tried per view (evenly spaced over [camera.min_height_m, max_height_m];
  /// 1 = always the lowest). The view takes the height that sees the largest share of the
  /// belief's particles on the surface, the lowest unless a higher one sees
  /// view_height_min_gain more of it (the lift costs time).
  int view_heights = 3;
  double view_height_min_gain = 0.1;  ///< [share of particle weight, 0-1]
  int ik_attempts = 300;              ///< base samples per inverse-kinematics call
  double place_inset_m = 0.08;        ///< place points keep this far inside the top face [m]
  int place_max_samples = 10;         ///< place points per (object, surface) before giving up
  double clearance_m = 0.03;          ///< extra radius kept from geometry when planning [m]
  double collision_step_m = 0.02;     ///< collision-check spacing along base paths [m]
  double robot_height_m = 1.0;        ///< height of the base collision cylinder [m]
  std::string motion_planner = "rrtconnect";  ///< rrtconnect or prm
  double motion_time_s = 0.5;                 ///< OMPL time limit per base motion [s]
  int64_t ompl_seed = 1;          ///< OMPL global seed (first planner in a process wins)
  int max_optimistic_level = 3;   ///< stream instance depth bound
  int stream_max_failures = 2;    ///< empty calls before a stream instance is given up
  int stream_max_fruitless = 8;   ///< failed calls a sampler may feed before retiring (0: never)
  int max_iterations = 60;        ///< focused-solver iterations per solve
  double cost_slack = 0.0;        ///< accept a plan within (1 + slack) x the lower bound
  double geodesic_cell_m = 0.25;  ///< grid cell of the MoveCost estimate map [m]
  bool grid_paths = true;         ///< try a shortcut geodesic-grid path before OMPL
  int sample_candidates = 4;      ///< valid base samples drawn per call; the best is kept
  double belief_wait_s = 0.5;     ///< node: wait this long for a newer belief [s]
  /// node: a request whose goal surface is not in the held layout (or with no layout yet)
  /// waits this long for a world that has it: the new household's COCO_WORLD can be late
  /// (lost in a flood, re-published every sim.world_period_s) [s]
  double world_wait_s = 3.0;
  /// Every request writes the task it searched, after the streams, into this folder as PDDL
  /// with integer action costs (domain.pddl, req<id>.problem.pddl, req<id>.plan: the plan
  /// given, req<id>.json: its figures; task_export.h, docs/planner.md). "" = off. Relative to
  /// the working directory; created if missing. Request ids repeat across episodes: give
  /// each episode a folder of its own (coco_bench --export-tasks does).
  std::string export_dir;
  void Read(core::ConfigReader& r);
};

}  // namespace coco::planner
