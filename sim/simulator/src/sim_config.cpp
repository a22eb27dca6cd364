#include "coco/simulator/sim_config.h"

namespace coco::sim {

void TimeModel::Read(core::ConfigReader& r) {
  r.Get("base_speed_mps", &base_speed_mps, core::Range::Positive());
  r.Get("turn_rate_radps", &turn_rate_radps, core::Range::Positive());
  r.Get("head_speed_radps", &head_speed_radps, core::Range::Positive());
  r.Get("lift_speed_mps", &lift_speed_mps, core::Range::Positive());
  r.Get("detect_dwell_s", &detect_dwell_s, core::Range::NonNegative());
  r.Get("pick_s", &pick_s, core::Range::NonNegative());
  r.Get("place_s", &place_s, core::Range::NonNegative());
}

void SimConfig::Read(core::ConfigReader& r) {
  if (auto t = r.OptionalSection("time")) {
    time.Read(*t);
    t->Finish();
  }
  r.Get("detect_min_visible_fraction", &detect_min_visible_fraction, core::Range::Unit());
  r.Get("findable_min_visible_fraction", &findable_min_visible_fraction, core::Range::Unit());
  r.Get("detect_pose_sigma_m", &detect_pose_sigma_m, core::Range::NonNegative());
  r.Get("p_false_negative", &p_false_negative, core::Range::Unit());
  r.Get("p_false_positive", &p_false_positive, core::Range::Unit());
  r.Get("path_step_m", &path_step_m, core::Range::Between(0.005, 0.5));
  r.Get("path_start_tolerance_m", &path_start_tolerance_m, core::Range::NonNegative());
  r.Get("place_height_tolerance_m", &place_height_tolerance_m, core::Range::NonNegative());
  r.Get("robot_state_period_s", &robot_state_period_s, core::Range::Positive());
  r.Get("world_period_s", &world_period_s, core::Range::Positive());
  r.Get("realtime_factor", &realtime_factor, core::Range::Between(0.0, 10.0));
}

}  // namespace coco::sim
