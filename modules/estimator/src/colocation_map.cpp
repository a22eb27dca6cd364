#include "coco/estimator/colocation_map.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "coco/core/config.h"
#include "coco/core/util.h"

namespace coco::estimator {
namespace {

double Interpolate(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (x.empty()) return 0.0;
  if (!(v > x.front())) return y.front();
  if (!(v < x.back())) return y.back();
  const auto it = std::upper_bound(x.begin(), x.end(), v);
  const size_t i = static_cast<size_t>(it - x.begin());  // x[i-1] <= v < x[i]
  const double t = (v - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + t * (y[i] - y[i - 1]);
}

// Per-pair unbiased estimate of sim' at one level with n locations.
double PairEstimate(bool same, int n) {
  if (n <= 1) return 0.0;  // one location: nothing to learn
  const double u = 1.0 / n;
  return ((same ? 1.0 : 0.0) - u) / (1.0 - u);
}

struct Pool {
  double sum = 0, sum_sq = 0;
  int64_t n = 0;
  int first = 0, last = 0;  // bins
  double Mean() const { return n ? sum / n : 0.0; }
  double Se() const {
    if (n < 2) return std::numeric_limits<double>::infinity();
    const double m = Mean();
    const double var = std::max(0.0, (sum_sq - n * m * m) / (n - 1));
    return std::sqrt(var / n);
  }
};

// Pool adjacent violators over bins (weighted by pair counts), then the clamp rule.
std::vector<double> MonotoneLevel(const std::vector<Pool>& bins, const FitOptions& o) {
  std::vector<Pool> stack;
  for (const Pool& b : bins) {
    stack.push_back(b);
    while (stack.size() > 1 && stack[stack.size() - 2].Mean() > stack.back().Mean()) {
      Pool top = stack.back();
      stack.pop_back();
      Pool& prev = stack.back();
      prev.sum += top.sum;
      prev.sum_sq += top.sum_sq;
      prev.n += top.n;
      prev.last = top.last;
    }
  }
  std::vector<double> out(bins.size(), 0.0);
  double running = -o.cap;
  for (const Pool& p : stack) {
    double v = p.Mean();
    if (v < 0.0 && !(v + o.z * p.Se() < 0.0)) v = 0.0;  // negative only where the data show it
    v = std::clamp(v, -o.cap, o.cap);
    running = std::max(running, v);  // keep the curve non-decreasing after the clamp
    for (int b = p.first; b <= p.last; ++b) out[static_cast<size_t>(b)] = running;
  }
  return out;
}

}  // namespace

double ColocationMap::Surface(double raw_sim) const { return Interpolate(raw, surface, raw_sim); }
double ColocationMap::Room(double raw_sim) const { return Interpolate(raw, room, raw_sim); }

void ColocationMap::Validate(const std::string& where) const {
  if (raw.empty()) throw std::invalid_argument(where + ": no knots");
  if (surface.size() != raw.size() || room.size() != raw.size())
    throw std::invalid_argument(where + ": raw, surface and room must have the same length");
  if (!pairs.empty() && pairs.size() != raw.size())
    throw std::invalid_argument(where + ": pairs must have one count per knot");
  for (size_t i = 0; i < raw.size(); ++i) {
    if (!std::isfinite(raw[i])) throw std::invalid_argument(where + ": raw is not finite");
    if (i > 0 && !(raw[i] > raw[i - 1]))
      throw std::invalid_argument(where + ": raw knots must increase (knot " + std::to_string(i) +
                                  ")");
    for (const auto* v : {&surface, &room}) {
      if (!((*v)[i] >= -1.0 && (*v)[i] <= 1.0))
        throw std::invalid_argument(where + ": sim' outside [-1, 1] at knot " + std::to_string(i));
      if (i > 0 && (*v)[i] < (*v)[i - 1])
        throw std::invalid_argument(where + ": sim' decreases at knot " + std::to_string(i) +
                                    " (the map must be monotone)");
    }
  }
}

std::string ColocationMap::ToYaml(const std::string& header_comment) const {
  std::ostringstream o;
  o.precision(6);
  if (!header_comment.empty()) {
    std::istringstream in(header_comment);
    std::string line;
    while (std::getline(in, line)) o << "# " << line << "\n";
  }
  auto list = [&](const char* key, const auto& v) {
    o << key << ": [";
    for (size_t i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v[i];
    o << "]\n";
  };
  o << "source: \"" << source << "\"\n";
  list("raw", raw);
  list("surface", surface);
  list("room", room);
  list("pairs", pairs);
  return o.str();
}

namespace {
ColocationMap Read(core::ConfigReader& r) {
  ColocationMap m;
  r.Get("source", &m.source, core::Presence::kRequired);
  r.Get("raw", &m.raw, 0, core::Presence::kRequired);
  r.Get("surface", &m.surface, 0, core::Presence::kRequired, core::Range::Between(-1, 1));
  r.Get("room", &m.room, 0, core::Presence::kRequired, core::Range::Between(-1, 1));
  std::vector<double> pairs;
  r.Get("pairs", &pairs, 0, core::Presence::kOptional, core::Range::NonNegative());
  for (double p : pairs) m.pairs.push_back(static_cast<int64_t>(p));
  r.Finish();
  try {
    m.Validate(r.source());
  } catch (const std::invalid_argument& e) {
    throw core::ConfigError(e.what());
  }
  return m;
}
}  // namespace

ColocationMap ColocationMap::Load(const std::string& path) {
  auto r = core::ConfigReader::FromFile(path);
  return Read(r);
}

ColocationMap ColocationMap::Parse(const std::string& yaml, const std::string& source_name) {
  auto r = core::ConfigReader::FromString(yaml, source_name);
  return Read(r);
}

ColocationMap FitColocation(std::vector<PairSample> pairs, const FitOptions& o) {
  if (o.bins < 1 || static_cast<int64_t>(pairs.size()) < o.bins)
    throw std::invalid_argument("FitColocation: " + std::to_string(pairs.size()) + " pairs for " +
                                std::to_string(o.bins) + " bins");
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const PairSample& a, const PairSample& b) { return a.raw < b.raw; });
  std::vector<Pool> surf(static_cast<size_t>(o.bins)), room(static_cast<size_t>(o.bins));
  ColocationMap m;
  const size_t n = pairs.size();
  for (int b = 0; b < o.bins; ++b) {
    const size_t lo = n * static_cast<size_t>(b) / static_cast<size_t>(o.bins);
    const size_t hi = n * static_cast<size_t>(b + 1) / static_cast<size_t>(o.bins);
    double raw_sum = 0.0;
    for (size_t i = lo; i < hi; ++i) {
      const PairSample& p = pairs[i];
      raw_sum += p.raw;
      const double es = PairEstimate(p.same_surface, p.surfaces);
      const double er = PairEstimate(p.same_room, p.rooms);
      surf[b].sum += es;
      surf[b].sum_sq += es * es;
      room[b].sum += er;
      room[b].sum_sq += er * er;
    }
    surf[b].n = room[b].n = static_cast<int64_t>(hi - lo);
    surf[b].first = surf[b].last = room[b].first = room[b].last = b;
    double knot = raw_sum / static_cast<double>(hi - lo);
    // Knots must increase: equal raw values across bins (ties) move the knot a hair.
    if (!m.raw.empty() && !(knot > m.raw.back())) knot = std::nextafter(m.raw.back(), 2.0);
    m.raw.push_back(knot);
    m.pairs.push_back(static_cast<int64_t>(hi - lo));
  }
  m.surface = MonotoneLevel(surf, o);
  m.room = MonotoneLevel(room, o);
  m.Validate("FitColocation");
  return m;
}

double SameSurfaceAuc(const std::vector<PairSample>& pairs) {
  std::vector<std::pair<double, bool>> v;
  v.reserve(pairs.size());
  for (const auto& p : pairs) v.push_back({p.raw, p.same_surface});
  std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // Rank sum of the positives with average ranks for ties (Mann-Whitney U).
  double rank_sum = 0.0;
  int64_t pos = 0;
  size_t i = 0;
  while (i < v.size()) {
    size_t j = i;
    while (j < v.size() && v[j].first == v[i].first) ++j;
    const double avg = 0.5 * static_cast<double>(i + 1 + j);  // ranks i+1 .. j
    for (size_t k = i; k < j; ++k)
      if (v[k].second) {
        rank_sum += avg;
        ++pos;
      }
    i = j;
  }
  const int64_t neg = static_cast<int64_t>(v.size()) - pos;
  if (pos == 0 || neg == 0) return std::numeric_limits<double>::quiet_NaN();
  const double u = rank_sum - 0.5 * static_cast<double>(pos) * static_cast<double>(pos + 1);
  return u / (static_cast<double>(pos) * static_cast<double>(neg));
}

TopShare SameSurfaceAtTop(const std::vector<PairSample>& pairs, double fraction) {
  TopShare t;
  if (pairs.empty()) return t;
  std::vector<const PairSample*> v;
  for (const auto& p : pairs) v.push_back(&p);
  std::stable_sort(v.begin(), v.end(),
                   [](const PairSample* a, const PairSample* b) { return a->raw > b->raw; });
  const size_t k = std::max<size_t>(1, static_cast<size_t>(fraction * v.size()));
  int64_t same_top = 0, same_all = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    same_all += v[i]->same_surface ? 1 : 0;
    if (i < k) same_top += v[i]->same_surface ? 1 : 0;
  }
  t.top_pairs = static_cast<int64_t>(k);
  t.top = static_cast<double>(same_top) / static_cast<double>(k);
  t.all = static_cast<double>(same_all) / static_cast<double>(v.size());
  return t;
}

}  // namespace coco::estimator
