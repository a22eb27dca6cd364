#include "coco/generator/generator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <iostream>
#include <map>
#include <set>

#include "coco/simulator/simulator.h"

namespace coco::generator {
namespace {

const std::string kCsv =
    std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/housekeep_rankings.csv";

const std::string kSplits = std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/splits.yaml";

// The generator's default reading (positive) unless a test says otherwise.
const PlacementModel& Model() {
  static const PlacementModel m = PlacementModel::Load(kCsv, housekeep::Normalisation::kPositive);
  return m;
}

const ObjectSplits& Splits() {
  static const ObjectSplits s = housekeep::LoadSplits(kSplits);
  return s;
}

// Today's fixed-class placement (scenes and tests that need known classes).
GeneratorConfig PerObject(const std::string& target = "apple") {
  GeneratorConfig c;
  c.mode = "per_object";
  c.target = target;
  return c;
}

core::Household Paper(const std::string& layout, uint64_t seed, GeneratorConfig cfg = {}) {
  return Generate(Model(), &Splits(), cfg, LayoutSpec::Parse(layout), seed);
}

// Chi-square critical value at p = 0.001 (Wilson-Hilferty approximation, z = 3.090).
double ChiSquareCritical(int df) {
  const double z = 3.090, a = 2.0 / (9.0 * df);
  return df * std::pow(1.0 - a + z * std::sqrt(a), 3);
}

TEST(LayoutSpec, ParsesThePaperLayouts) {
  for (const char* s : {"4r8s", "4r16s", "6r12s", "6r24s", "8r16s", "8r32s"}) {
    const LayoutSpec l = LayoutSpec::Parse(s);
    EXPECT_EQ(l.Name(), s);
  }
  EXPECT_EQ(LayoutSpec::Parse("6r12s").rooms, 6);
  EXPECT_EQ(LayoutSpec::Parse("6r12s").surfaces, 12);
  for (const char* bad : {"6r13s", "6x12s", "4r20s", "r8s", "4r8", "4r8sx"})
    EXPECT_THROW(LayoutSpec::Parse(bad), std::invalid_argument) << bad;
}

TEST(Generator, SampledPlacementsFollowTheDistribution) {
  const core::Household h = Generate(Model(), PerObject(), LayoutSpec::Parse("6r12s"), 1);
  const std::vector<double> p = ObjectSurfaceDistribution(Model(), h, "apple", false);
  core::Rng rng(12345);
  const int n = 10000;
  std::vector<int> count(p.size(), 0);
  for (int i = 0; i < n; ++i) ++count[SampleIndex(p, rng)];
  double chi2 = 0.0, chi2_uniform = 0.0;
  int k = 0;
  int support = 0;
  for (double v : p) support += v > 0 ? 1 : 0;
  for (size_t s = 0; s < p.size(); ++s) {
    if (p[s] <= 0.0) {
      EXPECT_EQ(count[s], 0) << "implausible surface " << h.surfaces[s].name << " was drawn";
      continue;
    }
    ++k;
    const double e = n * p[s], eu = static_cast<double>(n) / support;
    chi2 += (count[s] - e) * (count[s] - e) / e;
    chi2_uniform += (count[s] - eu) * (count[s] - eu) / eu;
  }
  ASSERT_GE(k, 2);
  EXPECT_LT(chi2, ChiSquareCritical(k - 1));
  // The test has power: the same counts reject a uniform distribution over the support.
  EXPECT_GT(chi2_uniform, ChiSquareCritical(k - 1));
}

TEST(Generator, ImplausibleReceptaclesNeverReceiveTheObject) {
  const GeneratorConfig cfg = PerObject();
  int placed = 0, dropped_seen = 0;
  for (uint64_t seed = 0; seed < 150; ++seed) {
    const core::Household h = Generate(Model(), cfg, LayoutSpec::Parse("6r24s"), seed);
    for (const auto& s : h.surfaces)
      for (const auto& cls : cfg.object_classes) {
        const PlacementEntry* e = Model().Find(h.rooms[h.RoomIndex(s.room)].type, s.type, cls);
        if (e && e->dropped) ++dropped_seen;
      }
    for (const auto& o : h.objects) {
      const core::Surface& s = h.surfaces[h.SurfaceIndex(o.surface)];
      const PlacementEntry* e = Model().Find(h.rooms[h.RoomIndex(s.room)].type, s.type, o.cls);
      ASSERT_NE(e, nullptr);
      EXPECT_FALSE(e->dropped) << o.cls << " on " << s.name << " (seed " << seed << ")";
      ++placed;
    }
  }
  EXPECT_GT(placed, 1000);
  EXPECT_GT(dropped_seen, 100);  // implausible pairs were there to be chosen
}

TEST(Generator, AdversarialPlacementIsUniform) {
  const core::Household h = Generate(Model(), PerObject(), LayoutSpec::Parse("4r8s"), 3, true);
  const auto p = ObjectSurfaceDistribution(Model(), h, "apple", true);
  for (double v : p) EXPECT_DOUBLE_EQ(v, 1.0 / 8.0);
  EXPECT_NE(h.name.find("adversarial"), std::string::npos);
}

TEST(Generator, SameSeedGivesTheSameLayoutFile) {
  const std::string a = core::LayoutToYaml(Paper("6r12s", 5));
  const std::string b = core::LayoutToYaml(Paper("6r12s", 5));
  const std::string c = core::LayoutToYaml(Paper("6r12s", 6));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  // And the file reads back to the same household.
  auto r = core::ConfigReader::FromString(a, "gen.yaml");
  EXPECT_EQ(core::LayoutToYaml(core::ParseLayout(r)), a);
}

// Free-space flood fill of base positions (0.1 m grid) from the robot start.
void CheckReachable(const core::Household& h) {
  const sim::Simulator sim(h, sim::SimConfig{}, core::CameraConfig{}, core::RobotConfig{}, 0);
  const core::Rect b = h.Bounds();
  const double step = 0.1;
  const int nx = static_cast<int>((b.max.x() - b.min.x()) / step) + 1;
  const int ny = static_cast<int>((b.max.y() - b.min.y()) / step) + 1;
  auto pos = [&](int i, int j) {
    return Eigen::Vector2d(b.min.x() + i * step, b.min.y() + j * step);
  };
  std::vector<int8_t> state(nx * ny, -1);  // -1 unknown, 0 blocked, 1 reached
  auto free_at = [&](int i, int j) {
    const Eigen::Vector2d p = pos(i, j);
    return !sim.BaseCollides({p.x(), p.y(), 0.0});
  };
  ASSERT_TRUE(free_at(static_cast<int>(std::lround((h.robot_start.x - b.min.x()) / step)),
                      static_cast<int>(std::lround((h.robot_start.y - b.min.y()) / step))));
  std::deque<std::pair<int, int>> q;
  q.push_back({static_cast<int>(std::lround((h.robot_start.x - b.min.x()) / step)),
               static_cast<int>(std::lround((h.robot_start.y - b.min.y()) / step))});
  state[q.front().second * nx + q.front().first] = 1;
  std::vector<Eigen::Vector2d> reached;
  while (!q.empty()) {
    auto [i, j] = q.front();
    q.pop_front();
    reached.push_back(pos(i, j));
    const int di[4] = {1, -1, 0, 0}, dj[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int a = i + di[k], c = j + dj[k];
      if (a < 0 || c < 0 || a >= nx || c >= ny || state[c * nx + a] != -1) continue;
      state[c * nx + a] = free_at(a, c) ? 1 : 0;
      if (state[c * nx + a] == 1) q.push_back({a, c});
    }
  }
  std::set<int> rooms;
  for (const auto& p : reached) rooms.insert(h.RoomAt(p));
  for (size_t r = 0; r < h.rooms.size(); ++r)
    EXPECT_TRUE(rooms.count(static_cast<int>(r)))
        << "room " << h.rooms[r].name << " unreachable in " << h.name;
  for (const auto& s : h.surfaces) {
    bool ok = false;
    for (const auto& p : reached) ok |= sim::FootprintDistance(s.box, p) <= 1.0;
    EXPECT_TRUE(ok) << "no reachable base pose within 1 m of " << s.name << " in " << h.name;
  }
  // Every object can be picked: a base pose the planner accepts (base radius + its 0.03 m
  // clearance off every surface) within the arm's reach (robot.reach_m).
  const core::RobotConfig robot;
  const double spare = 0.03 + robot.base_radius_m;
  for (const auto& o : h.objects) {
    bool ok = false;
    for (const auto& p : reached) {
      const double d = (p - o.position.head<2>()).norm();
      if (d > robot.reach_m || d < robot.min_reach_m) continue;
      bool clear = true;
      for (const auto& s : h.surfaces)
        if (s.box.TopZ() > robot.drive_over_height_m)
          clear &= sim::FootprintDistance(s.box, p) >= spare;
      ok |= clear;
    }
    EXPECT_TRUE(ok) << o.name << " on " << o.surface << " out of reach in " << h.name;
  }
}

TEST(Generator, EveryRoomReachableAndEverySurfaceApproachable) {
  for (const char* layout : {"4r8s", "4r16s", "6r12s", "6r24s", "8r16s", "8r32s"})
    for (uint64_t seed : {1, 2}) {
      const auto spec = LayoutSpec::Parse(layout);
      const core::Household h = Paper(layout, seed);
      ASSERT_EQ(static_cast<int>(h.rooms.size()), spec.rooms);
      ASSERT_EQ(static_cast<int>(h.surfaces.size()), spec.surfaces);
      std::set<std::string> room_types;
      for (const auto& r : h.rooms) room_types.insert(r.type);
      EXPECT_EQ(static_cast<int>(room_types.size()), spec.rooms);  // distinct room types
      for (size_t r = 0; r < h.rooms.size(); ++r) {
        std::set<std::string> types;
        for (int s : h.SurfacesInRoom(static_cast<int>(r))) types.insert(h.surfaces[s].type);
        EXPECT_EQ(static_cast<int>(types.size()), spec.surfaces / spec.rooms);
      }
      EXPECT_EQ(h.obstacles.size(), h.surfaces.size());  // one occluder per surface
      EXPECT_NE(h.task.goal_surface, h.objects[h.ObjectIndex(h.task.target)].surface);
      CheckReachable(h);
    }
}

}  // namespace
}  // namespace coco::generator

namespace coco::generator {
namespace {}  // namespace
}  // namespace coco::generator

namespace coco::generator {
namespace {

TEST(PaperMode, EverySurfaceHoldsDistinctClassesAndTheTargetIsAUniqueTestObject) {
  const GeneratorConfig cfg;  // paper mode, 3 per surface, test split
  ASSERT_EQ(cfg.Mode(), PlacementMode::kPaper);
  const std::vector<std::string> test = Splits().Get("test");
  for (const char* layout : {"4r8s", "6r24s", "8r32s"})
    for (uint64_t seed = 1; seed <= 8; ++seed) {
      const core::Household h = Paper(layout, seed);
      std::map<std::string, std::set<std::string>> on_surface;
      std::map<std::string, int> count;
      std::set<std::string> names;
      for (const auto& o : h.objects) {
        EXPECT_TRUE(on_surface[o.surface].insert(o.cls).second)
            << o.cls << " twice on " << o.surface << " (" << h.name << ")";
        ++count[o.cls];
        EXPECT_TRUE(names.insert(o.name).second) << "instance name " << o.name << " repeated";
      }
      for (const auto& s : h.surfaces)
        EXPECT_EQ(on_surface[s.name].size(), 3u) << s.name << " in " << h.name;
      EXPECT_EQ(count[h.task.target], 1) << h.name;
      EXPECT_NE(std::find(test.begin(), test.end(), h.task.target), test.end())
          << h.task.target << " is not a test-split object";
      EXPECT_GE(h.ObjectIndex(h.task.target), 0);  // the unique instance carries the class name
      EXPECT_EQ(h.object_classes.size(), count.size());
      EXPECT_NE(h.task.goal_surface, h.objects[h.ObjectIndex(h.task.target)].surface);
    }
}

TEST(PaperMode, EveryPlacementIsNetCorrectUnderThePositiveReading) {
  int placed = 0;
  for (uint64_t seed = 1; seed <= 30; ++seed) {
    const core::Household h = Paper("6r24s", seed);
    for (const auto& o : h.objects) {
      const core::Surface& s = h.surfaces[h.SurfaceIndex(o.surface)];
      const PlacementEntry* e = Model().Find(h.rooms[h.RoomIndex(s.room)].type, s.type, o.cls);
      ASSERT_NE(e, nullptr);
      EXPECT_GT(e->score, 0.0) << o.cls << " on " << s.name << " (seed " << seed << ")";
      EXPECT_FALSE(e->dropped);
      ++placed;
    }
  }
  EXPECT_EQ(placed, 30 * 24 * 3);
}

// Independent of InclusionProbability: enumerate every ordered draw sequence.
double InclusionByEnumeration(const std::vector<double>& w, int t, int k) {
  std::function<double(std::vector<bool>&, double, int)> miss = [&](std::vector<bool>& used,
                                                                    double left, int draws) {
    if (draws == 0) return 1.0;
    double p = 0.0;
    for (size_t i = 0; i < w.size(); ++i) {
      if (used[i] || static_cast<int>(i) == t || w[i] <= 0) continue;
      used[i] = true;
      p += w[i] / left * miss(used, left - w[i], draws - 1);
      used[i] = false;
    }
    // No class left to draw: the sequence stops and t (if positive) was drawn already or not.
    bool any = false;
    for (size_t i = 0; i < w.size(); ++i) any |= !used[i] && w[i] > 0;
    return any ? p : 1.0;
  };
  double total = 0.0;
  for (double x : w) total += x;
  std::vector<bool> used(w.size(), false);
  return 1.0 - miss(used, total, k);
}

TEST(PaperMode, InclusionProbabilityMatchesHandFormulas) {
  const std::vector<double> w = {1, 2, 3, 4};
  // k = 1: w_t / W; k = 2: w_t / W + sum_i (w_i / W)(w_t / (W - w_i)).
  EXPECT_NEAR(InclusionProbability(w, 0, 1), 0.1, 1e-9);
  EXPECT_NEAR(InclusionProbability(w, 0, 2), 0.1 + 0.2 / 8 + 0.3 / 7 + 0.4 / 6, 1e-9);
  for (int t = 0; t < 4; ++t)
    for (int k = 1; k <= 3; ++k)
      EXPECT_NEAR(InclusionProbability(w, t, k), InclusionByEnumeration(w, t, k), 1e-8)
          << "t=" << t << " k=" << k;
  EXPECT_DOUBLE_EQ(InclusionProbability(w, 2, 4), 1.0);  // every class is drawn
  EXPECT_DOUBLE_EQ(InclusionProbability({0, 1, 1}, 0, 2), 0.0);
  // Skewed weights (a dominant class, many small ones), as on Housekeep surfaces.
  std::vector<double> skew = {50, 0.01, 0.02, 3, 0, 0.5, 7, 0.001, 1};
  for (int t : {0, 1, 3, 7})
    for (int k = 1; k <= 3; ++k)
      EXPECT_NEAR(InclusionProbability(skew, t, k), InclusionByEnumeration(skew, t, k), 1e-8)
          << "t=" << t << " k=" << k;
}

TEST(PaperMode, PlacementsFollowPObjectGivenSurface) {
  // One class per surface: each surface's draw is one categorical draw from P(object | room
  // type, surface type), so the counts over many draws on a fixed layout are multinomial.
  GeneratorConfig cfg;
  cfg.objects_per_surface = 1;
  const core::Household layout = Paper("4r8s", 1);
  const core::Surface& s = layout.surfaces[0];
  const std::vector<double> p = SurfaceObjectDistribution(
      Model(), layout.rooms[layout.RoomIndex(s.room)].type, s.type, false);
  const std::vector<std::string> classes = Model().Objects();
  const int n = 10000;
  std::map<std::string, int> count;
  for (int i = 0; i < n; ++i) {
    core::Household h = layout;
    core::Rng rng(1000 + i);
    PlaceObjects(Model(), &Splits(), cfg, false, rng, &h);
    for (const auto& o : h.objects)
      if (o.surface == s.name) ++count[o.cls];
  }
  // Chi-square over classes with an expected count >= 5, the rest lumped into one bin.
  double chi2 = 0.0, chi2_uniform = 0.0, rest_e = 0.0;
  int rest_c = 0, bins = 0, support = 0;
  for (double x : p) support += x > 0 ? 1 : 0;
  for (size_t c = 0; c < classes.size(); ++c) {
    const int got = count.count(classes[c]) ? count[classes[c]] : 0;
    if (p[c] <= 0.0) {
      EXPECT_EQ(got, 0) << classes[c] << " drawn with weight 0";
      continue;
    }
    const double e = n * p[c], eu = static_cast<double>(n) / support;
    chi2_uniform += (got - eu) * (got - eu) / eu;
    if (e < 5.0) {
      rest_e += e;
      rest_c += got;
      continue;
    }
    chi2 += (got - e) * (got - e) / e;
    ++bins;
  }
  if (rest_e > 0) {
    chi2 += (rest_c - rest_e) * (rest_c - rest_e) / rest_e;
    ++bins;
  }
  ASSERT_GE(bins, 3);
  EXPECT_LT(chi2, ChiSquareCritical(bins - 1)) << s.name;
  EXPECT_GT(chi2_uniform, ChiSquareCritical(support - 1));  // the test has power
}

TEST(PaperMode, ThreeDrawsIncludeEachClassAsOftenAsInclusionProbabilitySays) {
  const GeneratorConfig cfg;
  const core::Household layout = Paper("4r8s", 2);
  const core::Surface& s = layout.surfaces[1];
  const std::vector<double> p = SurfaceObjectDistribution(
      Model(), layout.rooms[layout.RoomIndex(s.room)].type, s.type, false);
  const std::vector<std::string> classes = Model().Objects();
  const int n = 4000;
  std::map<std::string, int> count;
  for (int i = 0; i < n; ++i) {
    core::Household h = layout;
    core::Rng rng(77 + i);
    PlaceObjects(Model(), &Splits(), cfg, false, rng, &h);
    for (const auto& o : h.objects)
      if (o.surface == s.name) ++count[o.cls];
  }
  int checked = 0;
  for (size_t c = 0; c < classes.size(); ++c) {
    const double q = InclusionProbability(p, static_cast<int>(c), 3);
    if (q < 0.02) continue;
    const double sd = std::sqrt(n * q * (1 - q));
    EXPECT_NEAR(count[classes[c]], n * q, 4.5 * sd) << classes[c] << " on " << s.name;
    ++checked;
  }
  EXPECT_GE(checked, 5);
}

TEST(PaperMode, TargetPosteriorIsWhereTheUniqueTargetSits) {
  // Fixed layout; redraw the objects many times; among draws where class t occurs exactly
  // once, where it sits must follow TargetPosterior (the Human-prior reference).
  GeneratorConfig cfg;
  const core::Household layout = Paper("4r8s", 3);
  const std::vector<std::string> classes = Model().Objects();
  // The test-split class most likely to be placed in this layout.
  std::string t;
  double best = -1;
  for (const auto& cls : Splits().Get("test")) {
    double mass = 0;
    for (const auto& s : layout.surfaces)
      mass += InclusionProbability(
          SurfaceObjectDistribution(Model(), layout.rooms[layout.RoomIndex(s.room)].type, s.type,
                                    false),
          static_cast<int>(std::lower_bound(classes.begin(), classes.end(), cls) - classes.begin()),
          3);
    if (mass > best) best = mass, t = cls;
  }
  cfg.target = t;
  const std::vector<double> post = TargetPosterior(Model(), cfg, layout, t, false);
  std::vector<int> at(layout.surfaces.size(), 0);
  int unique = 0;
  for (int i = 0; i < 8000; ++i) {
    core::Household h = layout;
    core::Rng rng(5000 + i);
    if (PlaceObjects(Model(), &Splits(), cfg, false, rng, &h) != t) continue;
    ++unique;
    ++at[h.SurfaceIndex(h.objects[h.ObjectIndex(t)].surface)];
  }
  ASSERT_GT(unique, 1500) << t;
  double chi2 = 0.0, chi2_naive = 0.0;
  int bins = 0;
  // The naive alternative (q_s normalised, ignoring "exactly once") must fit worse.
  std::vector<double> q(layout.surfaces.size());
  double qsum = 0;
  for (size_t s = 0; s < q.size(); ++s) {
    const auto& surf = layout.surfaces[s];
    q[s] = InclusionProbability(
        SurfaceObjectDistribution(Model(), layout.rooms[layout.RoomIndex(surf.room)].type,
                                  surf.type, false),
        static_cast<int>(std::lower_bound(classes.begin(), classes.end(), t) - classes.begin()), 3);
    qsum += q[s];
  }
  for (size_t s = 0; s < post.size(); ++s) {
    const double e = unique * post[s];
    if (e < 5.0) {
      EXPECT_LT(at[s], 20) << layout.surfaces[s].name;
      continue;
    }
    chi2 += (at[s] - e) * (at[s] - e) / e;
    const double en = unique * q[s] / qsum;
    chi2_naive += (at[s] - en) * (at[s] - en) / en;
    ++bins;
  }
  ASSERT_GE(bins, 2);
  EXPECT_LT(chi2, ChiSquareCritical(bins - 1)) << t;
  double total = 0;
  for (double x : post) total += x;
  EXPECT_NEAR(total, 1.0, 1e-12);
  std::cout << "target " << t << ": " << unique << " unique draws, chi2 " << chi2 << " (naive "
            << chi2_naive << ", critical " << ChiSquareCritical(bins - 1) << ")\n";
}

TEST(PaperMode, AdversarialClassesAreUniform) {
  const auto p = SurfaceObjectDistribution(Model(), "kitchen", "counter", true);
  for (double x : p) EXPECT_DOUBLE_EQ(x, 1.0 / static_cast<double>(p.size()));
  const auto h =
      Generate(Model(), &Splits(), GeneratorConfig{}, LayoutSpec::Parse("4r8s"), 4, true);
  EXPECT_EQ(h.objects.size(), 24u);
}

TEST(PaperMode, WithoutSplitsItAsksForThem) {
  try {
    Generate(Model(), nullptr, GeneratorConfig{}, LayoutSpec::Parse("4r8s"), 1);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("splits_yaml"), std::string::npos) << e.what();
  }
  GeneratorConfig named;
  named.target = "apple";  // a named target needs no split
  const auto h = Generate(Model(), nullptr, named, LayoutSpec::Parse("4r8s"), 1);
  EXPECT_EQ(h.task.target, "apple");
}

}  // namespace
}  // namespace coco::generator
