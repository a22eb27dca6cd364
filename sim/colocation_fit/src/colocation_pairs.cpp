#include "coco/colocation_fit/colocation_pairs.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "coco/core/util.h"

namespace coco::colocation_fit {

std::vector<estimator::PairSample> CollectPairs(const generator::GeneratorData& data,
                                                const generator::GeneratorConfig& cfg,
                                                const PairOptions& o,
                                                const SimilarityFn& similarity,
                                                std::set<std::string>* classes_seen) {
  std::vector<estimator::PairSample> out;
  std::map<std::pair<std::string, std::string>, double> memo;
  auto wanted = [&](const std::string& c) {
    return (o.allowed.empty() || o.allowed.count(c)) && !o.exclude.count(c);
  };
  for (const auto& l : o.layouts) {
    const auto spec = generator::LayoutSpec::Parse(l);
    for (int i = 0; i < o.households; ++i) {
      const uint64_t hs = core::DeriveSeed(o.seed, "colocation/" + l + ":" + std::to_string(i));
      const core::Household h = generator::Generate(data.model, data.Splits(), cfg, spec, hs);
      const int S = static_cast<int>(h.surfaces.size()), R = static_cast<int>(h.rooms.size());
      for (size_t a = 0; a < h.objects.size(); ++a)
        for (size_t b = a + 1; b < h.objects.size(); ++b) {
          const auto& oa = h.objects[a];
          const auto& ob = h.objects[b];
          if (oa.cls == ob.cls || !wanted(oa.cls) || !wanted(ob.cls)) continue;
          if (!o.require_one.empty() && !o.require_one.count(oa.cls) &&
              !o.require_one.count(ob.cls))
            continue;
          const auto key =
              oa.cls < ob.cls ? std::make_pair(oa.cls, ob.cls) : std::make_pair(ob.cls, oa.cls);
          auto it = memo.find(key);
          if (it == memo.end()) it = memo.emplace(key, similarity(key.first, key.second)).first;
          if (classes_seen) {
            classes_seen->insert(oa.cls);
            classes_seen->insert(ob.cls);
          }
          estimator::PairSample p;
          p.raw = it->second;
          p.same_surface = oa.surface == ob.surface;
          const int sa = h.SurfaceIndex(oa.surface), sb = h.SurfaceIndex(ob.surface);
          p.same_room = h.RoomOfSurface(sa) == h.RoomOfSurface(sb);
          p.surfaces = S;
          p.rooms = R;
          out.push_back(p);
        }
    }
  }
  return out;
}

std::string ColocationCsv(const estimator::ColocationMap& m,
                          const std::vector<estimator::PairSample>& pairs_in, int bins) {
  std::ostringstream o;
  o << "kind,raw,surface,room,pairs\n";
  auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof(b), "%.6g", v);
    return std::string(b);
  };
  // Per-bin raw estimates (before pooling and clamping), as the fit computes them.
  std::vector<estimator::PairSample> pairs = pairs_in;
  std::stable_sort(pairs.begin(), pairs.end(),
                   [](const auto& a, const auto& b) { return a.raw < b.raw; });
  const size_t n = pairs.size();
  for (int b = 0; b < bins && n > 0; ++b) {
    const size_t lo = n * b / bins, hi = n * (b + 1) / bins;
    if (hi <= lo) continue;
    double raw = 0, s = 0, r = 0;
    for (size_t i = lo; i < hi; ++i) {
      const auto& p = pairs[i];
      raw += p.raw;
      const double us = 1.0 / p.surfaces, ur = 1.0 / std::max(1, p.rooms);
      s += ((p.same_surface ? 1.0 : 0.0) - us) / (1.0 - us);
      r += p.rooms > 1 ? ((p.same_room ? 1.0 : 0.0) - ur) / (1.0 - ur) : 0.0;
    }
    const double k = static_cast<double>(hi - lo);
    o << "bin," << num(raw / k) << "," << num(s / k) << "," << num(r / k) << "," << hi - lo << "\n";
  }
  for (size_t i = 0; i < m.raw.size(); ++i)
    o << "fit," << num(m.raw[i]) << "," << num(m.surface[i]) << "," << num(m.room[i]) << ","
      << (i < m.pairs.size() ? std::to_string(m.pairs[i]) : std::string()) << "\n";
  return o.str();
}

}  // namespace coco::colocation_fit
