// The categorical models of Sec. III-B as pure functions: the visibility-aware observation
// model (eq. 6 Case 1 / Case 2), the co-location model (eqs. 8-9) and the co-located
// observation term (eq. 7), and the pose models (eqs. 13-15).
#pragma once

#include <string>
#include <vector>

#include "coco/estimator/config.h"

namespace coco::estimator {

/// P(z | x, v), eq. 6. `at_location`: the hypothesis x is the observed location (Case 1);
/// `detected`: the object was detected there.
double VisibilityAwareLikelihood(bool at_location, bool detected, double v, double p_fn,
                                 double p_fp);

/// Similarity transform before use: identity, or clamp(a (sim - b), -c, c).
/// `same_class` returns cfg.same_class_sim. Result in [-1, 1].
double TransformSimilarity(const EstimatorConfig& cfg, double raw_sim, bool same_class = false);

/// Co-location model P(x^j = a | x^k = b) over n locations, eqs. 8-9:
///   sim >= 0: sim delta(a,b) + (1 - sim) / n
///   sim <= 0: |sim| (1 - delta(a,b)) / (n - 1) + (1 + sim) / n
/// n == 1 gives 1. sim must be in [-1, 1].
double CoLocation(double sim, bool same_location, int n);

/// Eq. 7 with j detected at location a_j: P(z^j | x^k = b) up to a factor constant in b.
///   P(z^j | x^j) = (1 - p_fn) v_j  if x^j = a_j,  p_fp v_j  otherwise (Case 1 / Case 2, Det.)
///   sum_{x^j} P(z^j | x^j) P(x^j | x^k = b) = v_j [(1 - p_fn - p_fp) C(a_j | b) + p_fp]
/// v_j does not depend on b and cancels in eq. 2's normalisation, so it is dropped:
/// returns (1 - p_fn - p_fp) C(a_j | b) + p_fp.
double CoDetectionLikelihood(double sim, bool same_location, int n, double p_fn, double p_fp);

/// Eq. 15: weight of a particle at distance d [m] from a detected object j.
double PoseCoLocationWeight(double sim, double d, double lambda);

}  // namespace coco::estimator
