#include "coco/planner/config.h"

namespace coco::planner {

void PlannerConfig::Read(core::ConfigReader& r) {
  r.Get("domain_file", &domain_file);
  r.Get("stream_file", &stream_file);
  r.GetChoice("heuristic", &heuristic, {"hff", "hadd", "hmax", "blind"});
  r.Get("search_weight", &search_weight);
  r.Get("default_time_budget_s", &default_time_budget_s, core::Range::Positive());
  r.Get("vis_min_dist_m", &vis_min_dist_m, core::Range::NonNegative());
  r.Get("vis_max_dist_m", &vis_max_dist_m, core::Range::Positive());
  r.Get("vis_attempts", &vis_attempts, core::Range::Between(1, 1e6));
  r.Get("view_heights", &view_heights, core::Range::Between(1, 20));
  r.Get("view_height_min_gain", &view_height_min_gain, core::Range::Unit());
  r.Get("ik_attempts", &ik_attempts, core::Range::Between(1, 1e6));
  r.Get("place_inset_m", &place_inset_m, core::Range::NonNegative());
  r.Get("place_max_samples", &place_max_samples, core::Range::Between(1, 1e6));
  r.Get("clearance_m", &clearance_m, core::Range::NonNegative());
  r.Get("collision_step_m", &collision_step_m, core::Range::Positive());
  r.Get("robot_height_m", &robot_height_m, core::Range::Positive());
  r.GetChoice("motion_planner", &motion_planner, {"rrtconnect", "prm"});
  r.Get("motion_time_s", &motion_time_s, core::Range::Positive());
  r.Get("ompl_seed", &ompl_seed, core::Range::NonNegative());
  r.Get("max_optimistic_level", &max_optimistic_level, core::Range::Between(1, 10));
  r.Get("stream_max_failures", &stream_max_failures, core::Range::Between(1, 1000));
  r.Get("stream_max_fruitless", &stream_max_fruitless, core::Range::Between(0, 1000));
  r.Get("max_iterations", &max_iterations, core::Range::Between(1, 100000));
  r.Get("cost_slack", &cost_slack, core::Range::NonNegative());
  r.Get("geodesic_cell_m", &geodesic_cell_m, core::Range::Between(0.02, 5.0));
  r.Get("sample_candidates", &sample_candidates, core::Range::Between(1, 1000));
  r.Get("grid_paths", &grid_paths);
  r.Get("belief_wait_s", &belief_wait_s, core::Range::NonNegative());
  r.Get("world_wait_s", &world_wait_s, core::Range::NonNegative());
  r.Get("export_dir", &export_dir);
  if (vis_max_dist_m <= vis_min_dist_m) r.Fail("vis_max_dist_m", "must exceed vis_min_dist_m");
}

}  // namespace coco::planner
