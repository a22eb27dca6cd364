// Configuration of the hierarchical Bayes filter (Sec. III-B) and the method table
// (Sec. IV-A, Table I, plus the two references of docs/design.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coco/core/camera.h"
#include "coco/core/config.h"
#include "coco/core/shared_config.h"
#include "coco/estimator/memory.h"

namespace coco::estimator {

/// Where the initial bel(x_r,0), bel(x_s,0) come from.
enum class PriorSource { kUniform, kLlm, kGiven };
const char* ToString(PriorSource p);

/// What a method name means (docs/design.md method table).
struct MethodSpec {
  std::string name;  ///< e.g. "mcqa_comodel"
  PriorSource prior = PriorSource::kUniform;
  bool colocation = false;  ///< eqs. 5-9 and eq. 15
  bool lgbu = false;        ///< Appendix C: the LLM replaces the discrete update
};

/// All method names, in the order of the design table.
const std::vector<std::string>& MethodNames();
/// Throws std::invalid_argument listing the valid names if `name` is unknown.
/// `human_prior_colocation` switches co-location on for human_prior ("optional" in the table).
MethodSpec ParseMethod(const std::string& name, bool human_prior_colocation = false);

struct EstimatorConfig {
  std::string method = "mcqa_comodel";  ///< one of MethodNames()
  double p_fn = 0.01;                   ///< false-negative rate of the detector (Sec. III-B)
  double p_fp = 0.01;                   ///< false-positive rate of the detector (Sec. III-B)
  /// v_r of eq. 3 (docs/estimator.md, "Room visibility"): mean = sum of seen particles over
  /// the room's surfaces / sum of n_{s,0} with n_{s,0} = N on every surface (the paper's
  /// formula as written: the mean of v_s); belief_weighted = sum_s bel(x_s | x_r) v_s, the
  /// same formula with the room's particles drawn by its surface belief (the exact marginal
  /// of the surface likelihood).
  std::string room_visibility = "belief_weighted";

  // Similarity transform applied to the gateway's raw cosine before eqs. 8-9 and 15.
  /// identity | affine_clamp | calibrated (the fitted map in colocation_map; docs/estimator.md)
  std::string similarity_transform = "affine_clamp";
  /// similarity_transform calibrated: the map coco_fit_colocation wrote (raw similarity ->
  /// sim' at the surface and room level), relative to the working directory.
  std::string colocation_map = "config/colocation/housekeep_name.yaml";
  double sim_scale = 2.0;  ///< a in clamp(a (sim - b), -c, c)
  /// b: the raw cosine that maps to 0 (no co-location). 0.20 = mean all-MiniLM-L6-v2 cosine
  /// of Housekeep object pairs (measured, docs/estimator.md); the reference used 0.57 with
  /// another embedding model.
  double sim_offset = 0.20;
  double sim_clamp = 0.9;         ///< c, in [0,1]
  double same_class_sim = 0.95;   ///< similarity used for two instances of one class
  double toggle_threshold = 0.5;  ///< P(spread through house) above this switches co-location off

  // Pose particle filter (Algorithm 1).
  int num_particles = 1000;           ///< N per (task object, surface)
  double particle_height_m = 0.04;    ///< particles sit this far above the surface top [m]
  double measurement_sigma_m = 0.05;  ///< sigma of the Gaussian detection model, eq. 13 [m]
  double colocation_lambda_m = 0.5;   ///< lambda of eq. 15 [m]
  std::vector<double> jitter_sigma_m = {0.05, 0.05, 0.0};  ///< resampling jitter x,y,z [m]

  double lgbu_floor = 0.01;             ///< floor on LGBU answers before normalising (Appendix C)
  double prior_floor = 0.01;            ///< floor on MCQA priors before normalising (0 = none)
  bool human_prior_colocation = false;  ///< human_prior method uses the co-location model
  /// Apply an object's co-location evidence once per placement (its first sighting there),
  /// not at every look that sees it again (objects are stationary; docs/estimator.md).
  bool colocation_once_per_object = true;

  int summary_particles = 64;            ///< particles per surface in the exported belief
  double detected_object_half_m = 0.04;  ///< half extent of a detected object's occluder box [m]
  int64_t seed = 0;                      ///< 0 = derive from the top-level seed
  /// The household memory (section estimator.memory): what earlier tasks saw, as evidence
  /// at the start of a new task (coco/estimator/memory.h, docs/estimator.md).
  MemoryConfig memory;

  // Shared with other modules, read from their own sections by the loaders (not by Read):
  core::PriorConfig prior;             ///< section prior: (room_from_surfaces)
  core::DetectCostConfig detect_cost;  ///< section detect_cost: (DetectCost's c_a, clip, radius)

  // Node (coco_estimator) only.
  double node_resend_period_s = 1.0;   ///< re-ask unanswered LLM queries this often [s]
  double node_publish_period_s = 1.0;  ///< re-publish the belief this often [s]
  double node_memory_period_s = 2.0;   ///< publish the household memory (COCO_MEMORY) [s]

  void Read(core::ConfigReader& r);
};

/// What the coco_estimator process reads from stacked config files: the estimator, prior,
/// detect_cost and camera sections and the top-level seed (throws core::ConfigError naming
/// file, line and key). `method` overrides estimator.method unless empty (throws listing the
/// valid names).
struct ProcessConfig {
  EstimatorConfig estimator;
  core::CameraConfig camera;
  uint64_t base_seed = 1;
};
ProcessConfig LoadProcessConfig(const std::vector<std::string>& files,
                                const std::string& method = "");

}  // namespace coco::estimator
