#include "coco/estimator/models.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace coco::estimator {

double VisibilityAwareLikelihood(bool at_location, bool detected, double v, double p_fn,
                                 double p_fp) {
  if (!(v >= 0.0 && v <= 1.0)) throw std::invalid_argument("visibility outside [0,1]");
  if (at_location) {  // Case 1: z = x
    return detected ? (1.0 - p_fn) * v : (1.0 - v) + v * p_fn;
  }
  // Case 2: z != x
  return detected ? p_fp * v : 1.0 - v * p_fp;
}

double TransformSimilarity(const EstimatorConfig& cfg, double raw_sim, bool same_class) {
  if (same_class) return cfg.same_class_sim;
  if (!std::isfinite(raw_sim)) throw std::invalid_argument("similarity is not finite");
  if (cfg.similarity_transform == "identity") return std::clamp(raw_sim, -1.0, 1.0);
  const double c = cfg.sim_clamp;
  return std::clamp(cfg.sim_scale * (raw_sim - cfg.sim_offset), -c, c);
}

double CoLocation(double sim, bool same_location, int n) {
  if (n < 1) throw std::invalid_argument("co-location over no locations");
  if (!(sim >= -1.0 && sim <= 1.0)) throw std::invalid_argument("similarity outside [-1,1]");
  if (n == 1) return 1.0;
  const double delta = same_location ? 1.0 : 0.0;
  const double u = 1.0 / n;
  if (sim >= 0.0) return sim * delta + (1.0 - sim) * u;              // eq. 9, first
  return std::abs(sim) * (1.0 - delta) / (n - 1) + (1.0 + sim) * u;  // eq. 9, second
}

double CoDetectionLikelihood(double sim, bool same_location, int n, double p_fn, double p_fp) {
  return (1.0 - p_fn - p_fp) * CoLocation(sim, same_location, n) + p_fp;
}

double PoseCoLocationWeight(double sim, double d, double lambda) {
  const double e = std::exp(-d / lambda);
  return 0.5 * (1.0 + sim) * e + 0.5 * (1.0 - sim) * (1.0 - e);
}

}  // namespace coco::estimator
