// Object placement of the household generator (coco/generator/generator.h): the sampling
// helpers, the placement distributions (Housekeep's annotations, or uniform when adversarial),
// the task target's posterior, and placing objects on surfaces.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "coco/core/util.h"
#include "coco/generator/generator.h"

namespace coco::generator {

double Uniform01(core::Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

int SampleIndex(const std::vector<double>& w, core::Rng& rng) {
  double total = 0.0;
  for (double x : w) total += x;
  if (!(total > 0.0)) throw std::invalid_argument("SampleIndex: all weights are zero");
  const double u = Uniform01(rng) * total;
  double acc = 0.0;
  int last = -1;
  for (size_t i = 0; i < w.size(); ++i) {
    if (w[i] <= 0.0) continue;
    acc += w[i];
    last = static_cast<int>(i);
    if (u < acc) return last;
  }
  return last;
}

std::vector<double> ObjectSurfaceDistribution(const PlacementModel& model, const core::Household& h,
                                              const std::string& object, bool adversarial) {
  if (adversarial) return std::vector<double>(h.surfaces.size(), 1.0 / h.surfaces.size());
  return model.PlacementDistribution(h, object);
}

std::vector<bool> ClassPool(const PlacementModel& model, const ObjectSplits* splits,
                            const GeneratorConfig& cfg) {
  if (cfg.object_split == "all") return {};
  if (!splits)
    throw std::invalid_argument("generator.object_split '" + cfg.object_split +
                                "' needs the Housekeep splits (generator.splits_yaml)");
  const std::vector<std::string> keep = splits->Get(cfg.object_split);
  const std::vector<std::string> classes = model.Objects();
  std::vector<bool> pool(classes.size(), false);
  for (size_t i = 0; i < classes.size(); ++i)
    pool[i] = std::find(keep.begin(), keep.end(), classes[i]) != keep.end();
  return pool;
}

std::vector<double> SurfaceObjectDistribution(const PlacementModel& model,
                                              const std::string& room_type,
                                              const std::string& surface_type, bool adversarial,
                                              const std::vector<bool>* pool) {
  const std::vector<std::string> classes = model.Objects();
  std::vector<double> w(classes.size(), 1.0);
  if (!adversarial)
    for (size_t i = 0; i < classes.size(); ++i) {
      const PlacementEntry* e = model.Find(room_type, surface_type, classes[i]);
      w[i] = e ? e->weight : 0.0;  // a class the data never asked about this surface: never
    }
  if (pool && !pool->empty())
    for (size_t i = 0; i < classes.size(); ++i)
      if (!(*pool)[i]) w[i] = 0.0;
  double total = 0.0;
  for (double x : w) total += x;
  if (total > 0.0)
    for (double& x : w) x /= total;
  return w;
}

namespace {

// P(fewer than k of the Bernoulli(p_i) succeed) for independent p_i (Poisson binomial).
double FewerThan(const std::vector<double>& p, int k, std::vector<double>* dp) {
  dp->assign(static_cast<size_t>(k), 0.0);
  (*dp)[0] = 1.0;  // dp[j] = P(exactly j successes so far), j < k
  for (double pi : p)
    for (int j = k - 1; j >= 0; --j)
      (*dp)[j] = (*dp)[j] * (1.0 - pi) + (j ? (*dp)[j - 1] * pi : 0.0);
  double sum = 0.0;
  for (double x : *dp) sum += x;
  return sum;
}

}  // namespace

double InclusionProbability(const std::vector<double>& weights, int target, int k) {
  if (target < 0 || target >= static_cast<int>(weights.size()) || k < 1)
    throw std::invalid_argument("InclusionProbability: bad target index or k");
  const double wt = weights[target];
  if (!(wt > 0.0)) return 0.0;
  std::vector<double> others;  // weights relative to the target's
  for (size_t i = 0; i < weights.size(); ++i)
    if (static_cast<int>(i) != target && weights[i] > 0.0) others.push_back(weights[i] / wt);
  if (static_cast<int>(others.size()) < k) return 1.0;  // every plausible class is drawn
  // g(u) = P(fewer than k others before the target | T_t = -ln u / w_t); u^(w_i / w_t) is the
  // chance that other i has not arrived yet. g(1) = 1, g(0+) = 0.
  std::vector<double> p(others.size()), dp;
  auto g = [&](double u) {
    if (u <= 0.0) return 0.0;
    const double lu = std::log(u);
    for (size_t i = 0; i < others.size(); ++i) p[i] = 1.0 - std::exp(others[i] * lu);
    return FewerThan(p, k, &dp);
  };
  // Adaptive Simpson on [0, 1]; the integrand is monotone and bounded by 1.
  struct Seg {
    double a, b, fa, fm, fb, whole, tol;
    int depth;
  };
  auto simpson = [](double a, double b, double fa, double fm, double fb) {
    return (b - a) / 6.0 * (fa + 4.0 * fm + fb);
  };
  double result = 0.0;
  std::vector<Seg> stack;
  {
    const double fa = g(0.0), fm = g(0.5), fb = g(1.0);
    stack.push_back({0.0, 1.0, fa, fm, fb, simpson(0.0, 1.0, fa, fm, fb), 1e-10, 0});
  }
  while (!stack.empty()) {
    const Seg s = stack.back();
    stack.pop_back();
    const double m = 0.5 * (s.a + s.b);
    const double flm = g(0.5 * (s.a + m)), frm = g(0.5 * (m + s.b));
    const double left = simpson(s.a, m, s.fa, flm, s.fm);
    const double right = simpson(m, s.b, s.fm, frm, s.fb);
    if (s.depth >= 40 || std::abs(left + right - s.whole) <= 15.0 * s.tol) {
      result += left + right + (left + right - s.whole) / 15.0;
      continue;
    }
    stack.push_back({s.a, m, s.fa, flm, s.fm, left, 0.5 * s.tol, s.depth + 1});
    stack.push_back({m, s.b, s.fm, frm, s.fb, right, 0.5 * s.tol, s.depth + 1});
  }
  return std::clamp(result, 0.0, 1.0);
}

std::vector<double> TargetPosterior(const PlacementModel& model, const GeneratorConfig& cfg,
                                    const core::Household& h, const std::string& target,
                                    bool adversarial, const ObjectSplits* splits) {
  if (cfg.Mode() == PlacementMode::kPerObject)
    return ObjectSurfaceDistribution(model, h, target, adversarial);
  const std::vector<bool> pool = ClassPool(model, splits, cfg);
  const std::vector<std::string> classes = model.Objects();
  const auto it = std::lower_bound(classes.begin(), classes.end(), target);
  if (it == classes.end() || *it != target)
    throw std::invalid_argument("TargetPosterior: '" + target + "' is not a Housekeep class");
  const int t = static_cast<int>(it - classes.begin());
  std::vector<double> q(h.surfaces.size(), 0.0);
  std::vector<int> certain;  // surfaces that draw the target whenever they are generated
  for (size_t s = 0; s < h.surfaces.size(); ++s) {
    const core::Surface& surf = h.surfaces[s];
    const int room = h.RoomIndex(surf.room);
    const std::string& room_type = room >= 0 ? h.rooms[room].type : surf.room;
    q[s] = InclusionProbability(
        SurfaceObjectDistribution(model, room_type, surf.type, adversarial, &pool), t,
        cfg.objects_per_surface);
    if (q[s] >= 1.0 - 1e-12) certain.push_back(static_cast<int>(s));
  }
  std::vector<double> p(q.size(), 0.0);
  if (!certain.empty()) {  // then the target is unique only if it sits there (ties: uniform)
    for (int s : certain) p[s] = 1.0 / static_cast<double>(certain.size());
    return p;
  }
  double total = 0.0;
  for (size_t s = 0; s < q.size(); ++s) total += p[s] = q[s] / (1.0 - q[s]);
  if (total > 0.0)
    for (double& x : p) x /= total;
  return p;
}

// An object of class `cls` named `name` at a uniform point of surface `si`'s top within
// object_reach_depth_m of its front edge, clear of its occluders and of the objects already
// placed (100 tries, then the last point).
void PlaceOnSurface(const std::string& name, const std::string& cls, int si,
                    const GeneratorConfig& cfg, core::Rng& rng, core::Household* h) {
  const core::Surface& s = h->surfaces[si];
  const double half = 0.5 * cfg.object_size_m;
  core::ObjectPlacement o;
  o.name = name;
  o.cls = cls;
  o.surface = s.name;
  o.half = Eigen::Vector3d::Constant(half);
  const double mx = std::max(0.0, s.box.half.x() - half - 0.03);
  const double my = std::max(0.0, s.box.half.y() - half - 0.03);
  // Surfaces stand with a long side against a wall: the front is the local +-y side that
  // faces the room centre. Local y is drawn in [lo, hi].
  double lo = -my, hi = my;
  const int room = h->RoomIndex(s.room);
  if (cfg.object_reach_depth_m > 0.0 && room >= 0) {
    const Eigen::Vector2d c = h->rooms[room].bounds.Center();
    const double front = s.box.ToLocal({c.x(), c.y(), s.box.center.z()}).y() >= 0 ? 1.0 : -1.0;
    const double edge = front * s.box.half.y();
    if (front > 0)
      lo = std::min(hi, std::max(lo, edge - cfg.object_reach_depth_m));
    else
      hi = std::max(lo, std::min(hi, edge + cfg.object_reach_depth_m));
  }
  for (int attempt = 0; attempt < 100; ++attempt) {
    const Eigen::Vector3d local((2 * Uniform01(rng) - 1) * mx, lo + Uniform01(rng) * (hi - lo),
                                0.0);
    Eigen::Vector3d w = s.box.ToWorld(local);
    w.z() = s.box.TopZ() + half;
    bool clear = true;
    for (const auto& b : h->obstacles) clear &= !b.FootprintContains(w.head<2>(), half + 0.01);
    for (const auto& other : h->objects)
      clear &= (other.position.head<2>() - w.head<2>()).cwiseAbs().maxCoeff() > 2 * half + 0.02;
    o.position = w;
    if (clear) break;
  }
  h->objects.push_back(o);
}

namespace {

// per_object mode: one instance of each configured class. Returns the target ("" = this
// attempt cannot place it).
std::string PlaceObjectsPerObject(const PlacementModel& model, const GeneratorConfig& cfg,
                                  bool adversarial, core::Rng& rng, core::Household* h) {
  h->object_classes = cfg.object_classes;
  const std::string target =
      cfg.target.empty()
          ? cfg.object_classes[static_cast<size_t>(Uniform01(rng) * cfg.object_classes.size())]
          : cfg.target;
  for (const auto& cls : cfg.object_classes) {
    const std::vector<double> p = ObjectSurfaceDistribution(model, *h, cls, adversarial);
    double total = 0.0;
    for (double x : p) total += x;
    if (!(total > 0.0)) {
      if (cls == target) return "";
      spdlog::warn(
          "generator: '{}' is implausible on every surface of this household; "
          "not placed",
          cls);
      continue;
    }
    PlaceOnSurface(cls, cls, SampleIndex(p, rng), cfg, rng, h);
  }
  return target;
}

// paper mode: objects_per_surface distinct classes per surface from P(object | room type,
// surface type); the target is drawn uniformly among the target-split classes placed exactly
// once. Instances of a repeated class are named <class>, <class>_2, ... in surface order.
// Returns the target ("" = no valid target in this attempt).
std::string PlaceObjectsPaper(const PlacementModel& model, const ObjectSplits* splits,
                              const GeneratorConfig& cfg, bool adversarial, core::Rng& rng,
                              core::Household* h) {
  const std::vector<std::string> classes = model.Objects();
  const std::vector<bool> pool = ClassPool(model, splits, cfg);
  std::map<std::string, int> count;
  for (size_t si = 0; si < h->surfaces.size(); ++si) {
    const core::Surface& s = h->surfaces[si];
    std::vector<double> w = SurfaceObjectDistribution(model, h->rooms[h->RoomIndex(s.room)].type,
                                                      s.type, adversarial, &pool);
    for (int k = 0; k < cfg.objects_per_surface; ++k) {
      double total = 0.0;
      for (double x : w) total += x;
      if (!(total > 0.0)) break;  // fewer plausible classes than objects_per_surface
      const int c = SampleIndex(w, rng);
      w[c] = 0.0;  // no repeats on one surface
      const std::string& cls = classes[c];
      const int n = ++count[cls];
      if (n == 1) h->object_classes.push_back(cls);
      PlaceOnSurface(n == 1 ? cls : cls + "_" + std::to_string(n), cls, static_cast<int>(si), cfg,
                     rng, h);
    }
  }
  if (!cfg.target.empty()) return count[cfg.target] == 1 ? cfg.target : "";
  std::vector<std::string> candidates;
  for (const auto& cls : splits->Get(cfg.target_split)) {
    auto it = count.find(cls);
    if (it != count.end() && it->second == 1) candidates.push_back(cls);
  }
  if (candidates.empty()) return "";
  std::sort(candidates.begin(), candidates.end());
  return candidates[static_cast<size_t>(Uniform01(rng) * static_cast<double>(candidates.size()))];
}

}  // namespace

std::string PlaceObjects(const PlacementModel& model, const ObjectSplits* splits,
                         const GeneratorConfig& cfg, bool adversarial, core::Rng& rng,
                         core::Household* h) {
  h->objects.clear();
  h->object_classes.clear();
  if (cfg.Mode() == PlacementMode::kPaper) {
    if (!splits && cfg.target.empty())
      throw std::invalid_argument(
          "generator: mode paper needs the Housekeep splits "
          "(generator.splits_yaml) to draw the task object");
    return PlaceObjectsPaper(model, splits, cfg, adversarial, rng, h);
  }
  return PlaceObjectsPerObject(model, cfg, adversarial, rng, h);
}

}  // namespace coco::generator
