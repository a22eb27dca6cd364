// Metrics of a prior p against a reference distribution h over the same options in the same
// order (coco_prior_eval: an LLM prior against PlacementModel::RoomTypeDistribution /
// ReceptacleDistribution).
#pragma once

#include <vector>

namespace coco::housekeep {

/// 1 if p's argmax (the first one) is among h's argmaxes (ties in h all count, within
/// 1e-12), else 0. 0 for empty or mismatched inputs.
double Top1Agreement(const std::vector<double>& h, const std::vector<double>& p);
/// sum_{h_i > 0} h_i log p_i  [nats] (the expected log-likelihood of a human placement
/// under p).
double ExpectedLogLikelihood(const std::vector<double>& h, const std::vector<double>& p);
/// KL(h || p) = sum_{h_i > 0} h_i log(h_i / p_i)  [nats].
double KlDivergence(const std::vector<double>& h, const std::vector<double>& p);

}  // namespace coco::housekeep
