// Settings that more than one module reads: one section each in the stack config, one struct
// here, read whole by every module that uses it (so each key exists once).
#pragma once

#include <string>
#include <vector>

#include "coco/core/config.h"

namespace coco::core {

/// Section `detect_cost:`. The paper's DetectCost = c_a / bel(x_r, x_s[, x_p]) (Sec. II): the
/// planner charges it for every detect, the estimator's pose variant uses the same c_a, clip
/// and neighbourhood.
struct DetectCostConfig {
  /// c_a, in MoveCost units (1 + base distance [m]). The paper writes c_a = 1 with its own
  /// move costs; on the apartment 8-12 reproduce the paper's order of looks (docs/planner.md).
  double c_a = 8.0;
  double max = 1000.0;     ///< the clip: DetectCost = min(max, c_a / bel); bel 0 gives it
  double radius_m = 0.35;  ///< bel(x_p): the particle mass within this of the aimed pose [m]
  /// The planner's bel(x_r, x_s, x_p0) includes the share of the surface's belief the chosen
  /// view sees (DetectCost = c_a / (bel(x_r, x_s) x share)); false: c_a / bel(x_r, x_s).
  bool view_share = true;
  void Read(ConfigReader& r);
};

/// Section `prior:`. Where the initial bel(x_r,0), bel(x_s,0) of the MCQA methods come from
/// and how much of the model's answer they take (docs/priors.md): read by the gateway (the
/// answer) and the estimator (its combination).
struct PriorConfig {
  /// model (the paper: the LLM's answer as it is) | base_rate (the train split's, no model) |
  /// model_x_base_rate (model^a x base^b, the weights below) | calibrated (the model's answer
  /// and the base rate as the calibration file of `world` says, fitted on val data of that
  /// world: coco/llm/calibration.h).
  std::string source = "calibrated";
  /// The world the prior serves: housekeep (a real home: calibrated on the Housekeep
  /// annotators' per-object answers of val objects) | benchmark (coco_bench's generated
  /// households: calibrated on val households; config/bench.yaml sets it).
  std::string world = "housekeep";
  /// The calibration file of the configured model for each world (relative to the working
  /// directory); fit.split and fit.model are checked when it is loaded.
  std::string calibration_housekeep = "config/priors/gemma_housekeep.yaml";
  std::string calibration_benchmark = "config/priors/gemma_bench.yaml";
  std::vector<double> room_weights = {0.2, 0.8};     ///< model_x_base_rate: (a, b) for rooms
  std::vector<double> surface_weights = {0.2, 0.9};  ///< model_x_base_rate: (a, b) for surfaces
  /// The surface answer is a distribution over every surface of the household, so it also
  /// says which room: true = bel(x_r, 0) proportional to the room answer times the surface
  /// answer's mass in each room (the calibration's room level is then fitted with that mass);
  /// false = the room answer alone (the paper's factorisation).
  bool room_from_surfaces = false;
  /// The calibration file of `world`.
  const std::string& calibration() const {
    return world == "benchmark" ? calibration_benchmark : calibration_housekeep;
  }
  void Read(ConfigReader& r);
};

}  // namespace coco::core
