// Simulator configuration: the time model (HSR-like; docs/simulator.md says where each value
// comes from) and the detection model.
#pragma once

#include "coco/core/config.h"

namespace coco::sim {

/// Simulated execution time of each action. Values are HSR-like: the HSR's omni base is
/// driven at about 0.3 m/s indoors by move_base, turns at about 0.5 rad/s, its head joints
/// move at about 1 rad/s, a detection waits for the image to settle and the detector to run,
/// and pick/place are whole arm motions (pre-grasp, approach, grasp, lift, retract).
struct TimeModel {
  double base_speed_mps = 0.3;    ///< base translation speed [m/s]
  double turn_rate_radps = 0.5;   ///< base rotation speed [rad/s]
  double head_speed_radps = 1.0;  ///< pan/tilt joint speed [rad/s]
  /// Camera height change rate of the torso lift [m/s] (HSR: arm_lift_joint at about
  /// 0.2 m/s raises the head by half of it).
  double lift_speed_mps = 0.1;
  double detect_dwell_s = 2.0;  ///< standing still for capture + detector [s]
  double pick_s = 8.0;          ///< one grasp [s]
  double place_s = 8.0;         ///< one placement [s]
  void Read(core::ConfigReader& r);
};

struct SimConfig {
  TimeModel time;
  double detect_min_visible_fraction = 0.3;  ///< object reported iff this share of its
                                             ///< sample points is visible, in [0,1]
  /// Living in a home (coco_bench --tasks-per-household): before a task, a target whose
  /// best view (Simulator::BestViewFraction) shows less than this share of it is put down
  /// again, since people left it hidden behind other things; in [0,1].
  double findable_min_visible_fraction = 0.7;
  double detect_pose_sigma_m = 0.01;       ///< Gaussian noise on reported positions [m]
  double p_false_negative = 0.0;           ///< P(miss | visible object), per object per detect
  double p_false_positive = 0.0;           ///< P(one spurious detection) per detect
  double path_step_m = 0.05;               ///< collision check spacing along move_base paths [m]
  double path_start_tolerance_m = 0.1;     ///< path[0] must be this close to the base [m]
  double place_height_tolerance_m = 0.15;  ///< |place target z - surface top| limit [m]
  double robot_state_period_s = 0.1;       ///< node: COCO_ROBOT_STATE period [s]
  double world_period_s = 1.0;             ///< node: COCO_WORLD period [s]
  /// node: wall seconds per simulated second before an action's result is published
  /// (0 = as fast as possible; 1 = real time; the fault-injection test slows episodes down).
  /// Reported durations are always simulated, so results do not depend on this.
  double realtime_factor = 0.0;
  void Read(core::ConfigReader& r);
};

}  // namespace coco::sim
