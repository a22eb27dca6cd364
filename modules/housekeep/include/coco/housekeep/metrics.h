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

/// Looks an idealised search needs to find an object on option `truth` when the options are
/// visited by decreasing `belief` with perfect looks: 1 + the options above it + `tie_share`
/// x the options tied with it (within 1e-12 relative; 1 = pessimistic, 0.5 = ties broken at
/// random). A uniform belief over n options with tie_share 0.5 gives (n + 1) / 2.
double SearchLooks(const std::vector<double>& belief, int truth, double tie_share);

}  // namespace coco::housekeep
