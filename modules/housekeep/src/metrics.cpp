#include "coco/housekeep/metrics.h"

#include <algorithm>
#include <cmath>

namespace coco::housekeep {

double Top1Agreement(const std::vector<double>& h, const std::vector<double>& p) {
  if (h.empty() || h.size() != p.size()) return 0;
  const size_t ip = std::max_element(p.begin(), p.end()) - p.begin();
  const double hmax = *std::max_element(h.begin(), h.end());
  return h[ip] >= hmax - 1e-12 ? 1.0 : 0.0;
}

double ExpectedLogLikelihood(const std::vector<double>& h, const std::vector<double>& p) {
  double s = 0;
  for (size_t i = 0; i < h.size() && i < p.size(); ++i)
    if (h[i] > 0) s += h[i] * std::log(p[i]);
  return s;
}

double KlDivergence(const std::vector<double>& h, const std::vector<double>& p) {
  double s = 0;
  for (size_t i = 0; i < h.size() && i < p.size(); ++i)
    if (h[i] > 0) s += h[i] * std::log(h[i] / p[i]);
  return s;
}

double SearchLooks(const std::vector<double>& belief, int truth, double tie_share) {
  const double pt = belief.at(static_cast<size_t>(truth));
  double looks = 1.0;
  for (size_t s = 0; s < belief.size(); ++s) {
    if (static_cast<int>(s) == truth) continue;
    if (belief[s] > pt * (1 + 1e-12))
      looks += 1.0;
    else if (belief[s] >= pt * (1 - 1e-12))
      looks += tie_share;
  }
  return looks;
}

}  // namespace coco::housekeep
