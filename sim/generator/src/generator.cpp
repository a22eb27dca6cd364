#include "coco/generator/generator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "coco/core/util.h"

namespace coco::generator {

SurfaceSize SizeOfSurfaceType(const std::string& type) {
  // Typical furniture sizes [m]: length along the wall, depth, height of the top.
  static const std::map<std::string, SurfaceSize> kSizes = {
      {"table", {1.2, 0.8, 0.75}},          {"coffee_table", {1.0, 0.6, 0.45}},
      {"console_table", {1.2, 0.4, 0.8}},   {"counter", {1.8, 0.6, 0.9}},
      {"bed", {1.8, 0.9, 0.5}},             {"sofa", {1.8, 0.8, 0.45}},
      {"sofa_chair", {0.8, 0.8, 0.45}},     {"chair", {0.5, 0.5, 0.45}},
      {"office_chair", {0.6, 0.6, 0.5}},    {"stool", {0.4, 0.4, 0.6}},
      {"shelf", {1.0, 0.4, 1.2}},           {"bottom_cabinet", {1.0, 0.5, 0.8}},
      {"top_cabinet", {1.0, 0.35, 1.3}},    {"chest", {1.0, 0.5, 0.8}},
      {"carpet", {1.6, 0.9, 0.02}},         {"basket", {0.5, 0.4, 0.4}},
      {"sink", {0.6, 0.5, 0.85}},           {"bathtub", {1.7, 0.75, 0.55}},
      {"toilet", {0.4, 0.7, 0.4}},          {"fridge", {0.8, 0.7, 1.3}},
      {"microwave", {0.5, 0.4, 1.0}},       {"oven", {0.6, 0.6, 0.9}},
      {"stove", {0.6, 0.6, 0.9}},           {"cooktop", {0.6, 0.6, 0.9}},
      {"dishwasher", {0.6, 0.6, 0.85}},     {"coffee_machine", {0.4, 0.4, 1.0}},
      {"washer", {0.6, 0.6, 0.85}},         {"dryer", {0.6, 0.6, 0.85}},
      {"piano", {1.5, 0.6, 1.0}},           {"treadmill", {1.8, 0.8, 0.2}},
      {"loudspeaker", {0.4, 0.4, 1.0}},     {"speaker_system", {0.8, 0.4, 0.8}},
  };
  auto it = kSizes.find(type);
  if (it != kSizes.end()) return it->second;
  return {0.8, 0.6, 0.75};  // unknown type: a small side table
}

void GeneratorConfig::Read(core::ConfigReader& r) {
  r.Get("housekeep_csv", &housekeep_csv);
  r.Get("splits_yaml", &splits_yaml);
  r.GetChoice("normalisation", &normalisation, {"absolute", "room_minmax", "positive", "share"});
  r.GetChoice("incorrect_rank1", &incorrect_rank1, {"least_likely", "most_likely"});
  r.GetChoice("mode", &mode, {"paper", "per_object"});
  r.Get("objects_per_surface", &objects_per_surface, core::Range::Between(1, 8));
  r.GetChoice("target_split", &target_split, housekeep::SplitNames());
  r.GetChoice("object_split", &object_split, housekeep::SplitNames());
  r.Get("object_classes", &object_classes);
  r.Get("target", &target);
  r.Get("obstacles_per_surface", &obstacles_per_surface, core::Range::Between(0, 8));
  r.Get("obstacle_height_m", &obstacle_height_m, core::Range::Positive());
  r.Get("obstacle_thickness_m", &obstacle_thickness_m, core::Range::Positive());
  r.Get("obstacle_length_frac", &obstacle_length_frac, core::Range::Between(0.05, 1.0));
  r.Get("room_size_m", &room_size_m, core::Range::Between(3.5, 20.0));
  r.Get("grid_columns", &grid_columns, core::Range::Between(1, 8));
  r.Get("doorway_m", &doorway_m, core::Range::Between(0.6, 2.0));
  r.Get("wall_thickness_m", &wall_thickness_m, core::Range::Positive());
  r.Get("wall_height_m", &wall_height_m, core::Range::Positive());
  r.Get("wall_gap_m", &wall_gap_m, core::Range::NonNegative());
  r.Get("object_size_m", &object_size_m, core::Range::Between(0.01, 0.5));
  r.Get("object_reach_depth_m", &object_reach_depth_m, core::Range::NonNegative());
  if (Mode() == PlacementMode::kPerObject) {
    if (object_classes.empty()) r.Fail("object_classes", "needs at least one class");
    if (!target.empty() &&
        std::find(object_classes.begin(), object_classes.end(), target) == object_classes.end())
      r.Fail("target", "'" + target + "' must be one of object_classes (mode: per_object)");
  }
}

PlacementMode GeneratorConfig::Mode() const {
  if (mode == "paper") return PlacementMode::kPaper;
  if (mode == "per_object") return PlacementMode::kPerObject;
  throw std::invalid_argument("generator.mode '" + mode + "': expected paper or per_object");
}

GeneratorData LoadGeneratorData(const GeneratorConfig& cfg) {
  GeneratorData d{PlacementModel::Load(cfg.housekeep_csv, ParseNormalisation(cfg.normalisation),
                                       ParseIncorrectOrder(cfg.incorrect_rank1)),
                  std::nullopt};
  if (cfg.Mode() == PlacementMode::kPaper) {
    if (std::string text; !core::ReadFile(cfg.splits_yaml, &text))
      throw std::runtime_error(cfg.splits_yaml + ": cannot read the Housekeep splits (mode paper "
                               "draws the task object from generator.target_split; set "
                               "generator.splits_yaml or pass --splits)");
    d.splits = housekeep::LoadSplits(cfg.splits_yaml);
  }
  return d;
}

LayoutSpec LayoutSpec::Parse(const std::string& s) {
  LayoutSpec l;
  char r = 0, c = 0;
  int used = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c%n", &l.rooms, &r, &l.surfaces, &c, &used) != 4 ||
      r != 'r' || c != 's' || used != static_cast<int>(s.size()) || l.rooms <= 0 ||
      l.surfaces <= 0 || l.surfaces % l.rooms != 0 || l.surfaces / l.rooms > 4)
    throw std::invalid_argument("layout '" + s +
                                "': expected <R>r<S>s with S a multiple of R and S/R <= 4, "
                                "e.g. 4r8s, 4r16s, 6r12s, 6r24s, 8r16s, 8r32s");
  return l;
}

std::string LayoutSpec::Name() const {
  return std::to_string(rooms) + "r" + std::to_string(surfaces) + "s";
}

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

std::vector<double> ObjectSurfaceDistribution(const PlacementModel& model,
                                              const core::Household& h,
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
    for (int j = k - 1; j >= 0; --j) (*dp)[j] = (*dp)[j] * (1.0 - pi) + (j ? (*dp)[j - 1] * pi : 0.0);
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

namespace {

// k distinct items of `from`, in draw order.
std::vector<std::string> Draw(std::vector<std::string> from, int k, core::Rng& rng) {
  std::vector<std::string> out;
  for (int i = 0; i < k; ++i) {
    const int j = static_cast<int>(Uniform01(rng) * static_cast<double>(from.size()));
    out.push_back(from[j]);
    from.erase(from.begin() + j);
  }
  return out;
}

core::Box WallBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const GeneratorConfig& c,
                  const std::string& name) {
  core::Box w;
  w.name = name;
  const double len = (b - a).norm();
  w.center = {0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), 0.5 * c.wall_height_m};
  w.half = {0.5 * len, 0.5 * c.wall_thickness_m, 0.5 * c.wall_height_m};
  w.yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
  return w;
}

// A wall from a to b with a centred doorway (two segments) or without (one).
void AddWall(core::Household* h, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
             bool doorway, const GeneratorConfig& c) {
  const std::string base = "wall_" + std::to_string(h->walls.size());
  if (!doorway) {
    h->walls.push_back(WallBox(a, b, c, base));
    return;
  }
  const Eigen::Vector2d dir = (b - a).normalized();
  const Eigen::Vector2d mid = 0.5 * (a + b);
  h->walls.push_back(WallBox(a, mid - 0.5 * c.doorway_m * dir, c, base + "a"));
  h->walls.push_back(WallBox(mid + 0.5 * c.doorway_m * dir, b, c, base + "b"));
}

}  // namespace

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
      spdlog::warn("generator: '{}' is implausible on every surface of this household; "
                   "not placed", cls);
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
    std::vector<double> w = SurfaceObjectDistribution(
        model, h->rooms[h->RoomIndex(s.room)].type, s.type, adversarial, &pool);
    for (int k = 0; k < cfg.objects_per_surface; ++k) {
      double total = 0.0;
      for (double x : w) total += x;
      if (!(total > 0.0)) break;  // fewer plausible classes than objects_per_surface
      const int c = SampleIndex(w, rng);
      w[c] = 0.0;  // no repeats on one surface
      const std::string& cls = classes[c];
      const int n = ++count[cls];
      if (n == 1) h->object_classes.push_back(cls);
      PlaceOnSurface(n == 1 ? cls : cls + "_" + std::to_string(n), cls, static_cast<int>(si),
                     cfg, rng, h);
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
      throw std::invalid_argument("generator: mode paper needs the Housekeep splits "
                                  "(generator.splits_yaml) to draw the task object");
    return PlaceObjectsPaper(model, splits, cfg, adversarial, rng, h);
  }
  return PlaceObjectsPerObject(model, cfg, adversarial, rng, h);
}

namespace {

bool TryGenerate(const PlacementModel& model, const ObjectSplits* splits,
                 const GeneratorConfig& cfg, const LayoutSpec& spec, bool adversarial,
                 core::Rng& rng, core::Household* out) {
  core::Household h;
  const int per_room = spec.surfaces / spec.rooms;
  std::vector<std::string> eligible;
  for (const auto& rt : model.RoomTypes())
    if (static_cast<int>(model.Receptacles(rt).size()) >= per_room) eligible.push_back(rt);
  if (static_cast<int>(eligible.size()) < spec.rooms)
    throw std::runtime_error("layout " + spec.Name() + ": only " +
                             std::to_string(eligible.size()) + " room types have " +
                             std::to_string(per_room) + " receptacle types");
  const std::vector<std::string> room_types = Draw(eligible, spec.rooms, rng);

  const double L = cfg.room_size_m;
  const int C = cfg.grid_columns;
  const double t = 0.5 * cfg.wall_thickness_m;
  for (int i = 0; i < spec.rooms; ++i) {
    core::Room r;
    r.name = room_types[i];
    r.type = room_types[i];
    const double x0 = (i % C) * L, y0 = (i / C) * L;
    r.bounds.min = {x0, y0};
    r.bounds.max = {x0 + L, y0 + L};
    h.rooms.push_back(r);
  }
  // Walls: each room owns its bottom and left edges (doorway to the neighbour there, outer
  // wall otherwise) and its top/right edges only where no neighbour room exists.
  for (int i = 0; i < spec.rooms; ++i) {
    const int col = i % C, row = i / C;
    const Eigen::Vector2d p00 = h.rooms[i].bounds.min, p11 = h.rooms[i].bounds.max;
    const Eigen::Vector2d p10(p11.x(), p00.y()), p01(p00.x(), p11.y());
    AddWall(&h, p00, p10, row > 0, cfg);
    AddWall(&h, p00, p01, col > 0, cfg);
    if (i + C >= spec.rooms) AddWall(&h, p01, p11, false, cfg);
    if (col == C - 1 || i + 1 >= spec.rooms) AddWall(&h, p10, p11, false, cfg);
  }

  // Surfaces: up to four slots per room in a pinwheel along the walls, clear of the
  // doorways (centred on each wall) and >= 1.9 m apart, leaving the room centre free.
  const double a = 0.22 * L;
  const double max_len = 2.0 * std::min(a - t - 0.05, 0.5 * L - 0.5 * cfg.doorway_m - a);
  const double max_depth = std::min(0.9, 0.5 * L - t - cfg.wall_gap_m - 1.4);
  for (int i = 0; i < spec.rooms; ++i) {
    const auto recs = Draw(model.Receptacles(room_types[i]), per_room, rng);
    const auto slot_names = Draw({"0", "1", "2", "3"}, per_room, rng);
    const double x0 = h.rooms[i].bounds.min.x(), y0 = h.rooms[i].bounds.min.y();
    for (int k = 0; k < per_room; ++k) {
      const SurfaceSize sz = SizeOfSurfaceType(recs[k]);
      const double len = std::min(sz.length_m, max_len);
      const double dep = std::min(sz.depth_m, max_depth);
      const double off = t + cfg.wall_gap_m + 0.5 * dep;  // centre from the wall line
      core::Surface s;
      s.name = room_types[i] + "_" + recs[k];
      s.type = recs[k];
      s.room = room_types[i];
      s.box.name = s.name;
      s.box.half = {0.5 * len, 0.5 * dep, 0.5 * sz.height_m};
      const int slot = slot_names[k][0] - '0';
      switch (slot) {
        case 0: s.box.center = {x0 + a, y0 + off, 0}; s.box.yaw = 0; break;
        case 1: s.box.center = {x0 + L - off, y0 + a, 0}; s.box.yaw = 0.5 * core::kPi; break;
        case 2: s.box.center = {x0 + L - a, y0 + L - off, 0}; s.box.yaw = 0; break;
        default: s.box.center = {x0 + off, y0 + L - a, 0}; s.box.yaw = 0.5 * core::kPi; break;
      }
      s.box.center.z() = s.box.half.z();
      h.surfaces.push_back(s);
    }
  }

  // Thin occluders standing on each surface near one of its edges.
  for (const auto& s : h.surfaces) {
    for (int k = 0; k < cfg.obstacles_per_surface; ++k) {
      const int edge = static_cast<int>(Uniform01(rng) * 4.0);
      const bool along_x = edge < 2;  // edges 0/1: parallel to the box x axis
      const double edge_len = 2.0 * (along_x ? s.box.half.x() : s.box.half.y());
      const double across = along_x ? s.box.half.y() : s.box.half.x();
      const double len = cfg.obstacle_length_frac * edge_len;
      const double th = std::min(cfg.obstacle_thickness_m, across);
      const double slide = (Uniform01(rng) - 0.5) * (edge_len - len);
      const double inset = across - 0.5 * th - std::min(0.02, across - 0.5 * th);
      const double sign = (edge % 2 == 0) ? -1.0 : 1.0;
      core::Box b;
      b.name = s.name + "_occluder" + std::to_string(k);
      const Eigen::Vector3d local = along_x ? Eigen::Vector3d(slide, sign * inset, 0)
                                            : Eigen::Vector3d(sign * inset, slide, 0);
      b.center = s.box.ToWorld(local);
      b.center.z() = s.box.TopZ() + 0.5 * cfg.obstacle_height_m;
      b.half = along_x ? Eigen::Vector3d(0.5 * len, 0.5 * th, 0.5 * cfg.obstacle_height_m)
                       : Eigen::Vector3d(0.5 * th, 0.5 * len, 0.5 * cfg.obstacle_height_m);
      b.yaw = s.box.yaw;
      h.obstacles.push_back(b);
    }
  }

  const std::string target = PlaceObjects(model, splits, cfg, adversarial, rng, &h);
  if (target.empty()) return false;
  // Task: bring the target to another surface.
  const int ti = h.ObjectIndex(target);
  std::vector<double> goal_w(h.surfaces.size(), 1.0);
  goal_w[h.SurfaceIndex(h.objects[ti].surface)] = 0.0;
  h.task.target = target;
  h.task.goal_surface = h.surfaces[SampleIndex(goal_w, rng)].name;
  h.robot_start = {h.rooms[0].bounds.Center().x(), h.rooms[0].bounds.Center().y(), 0.0};
  *out = std::move(h);
  return true;
}

}  // namespace

core::Household Generate(const PlacementModel& model, const GeneratorConfig& cfg,
                         const LayoutSpec& spec, uint64_t seed, bool adversarial) {
  return Generate(model, nullptr, cfg, spec, seed, adversarial);
}

core::Household Generate(const PlacementModel& model, const ObjectSplits* splits,
                         const GeneratorConfig& cfg, const LayoutSpec& spec, uint64_t seed,
                         bool adversarial) {
  const bool paper = cfg.Mode() == PlacementMode::kPaper;
  if (paper && !splits && cfg.target.empty())
    throw std::invalid_argument("generator: mode paper needs the Housekeep splits "
                                "(generator.splits_yaml) to draw the task object");
  if (paper && !cfg.target.empty() && !model.Known(cfg.target))
    throw std::invalid_argument("generator.target '" + cfg.target +
                                "' is not a Housekeep object class");
  for (int attempt = 0; attempt < 100; ++attempt) {
    core::Rng rng(core::DeriveSeed(seed, "generator/" + spec.Name() + "/" +
                                             std::to_string(attempt)));
    core::Household h;
    if (TryGenerate(model, splits, cfg, spec, adversarial, rng, &h)) {
      h.name = "housekeep_" + spec.Name() + "_" + std::to_string(seed) +
               (adversarial ? "_adversarial" : "");
      h.seed = seed;
      core::ValidateHousehold(h, h.name);
      return h;
    }
  }
  throw std::runtime_error(
      "generator: no valid task (target '" + (cfg.target.empty() ? cfg.target_split + " split" : cfg.target) +
      "' placed exactly once) in 100 households of layout " + spec.Name());
}

}  // namespace coco::generator
