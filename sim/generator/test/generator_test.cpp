#include "coco/generator/generator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <set>

#include "coco/simulator/simulator.h"

namespace coco::generator {
namespace {

const std::string kCsv =
    std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/housekeep_rankings.csv";

const PlacementModel& Model() {
  static const PlacementModel m = PlacementModel::Load(kCsv);
  return m;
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
  const core::Household h = Generate(Model(), GeneratorConfig{}, LayoutSpec::Parse("6r12s"), 1);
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
  const GeneratorConfig cfg;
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
  const core::Household h =
      Generate(Model(), GeneratorConfig{}, LayoutSpec::Parse("4r8s"), 3, true);
  const auto p = ObjectSurfaceDistribution(Model(), h, "apple", true);
  for (double v : p) EXPECT_DOUBLE_EQ(v, 1.0 / 8.0);
  EXPECT_NE(h.name.find("adversarial"), std::string::npos);
}

TEST(Generator, SameSeedGivesTheSameLayoutFile) {
  const GeneratorConfig cfg;
  const auto spec = LayoutSpec::Parse("6r12s");
  const std::string a = core::LayoutToYaml(Generate(Model(), cfg, spec, 5));
  const std::string b = core::LayoutToYaml(Generate(Model(), cfg, spec, 5));
  const std::string c = core::LayoutToYaml(Generate(Model(), cfg, spec, 6));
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
}

TEST(Generator, EveryRoomReachableAndEverySurfaceApproachable) {
  for (const char* layout : {"4r8s", "4r16s", "6r12s", "6r24s", "8r16s", "8r32s"})
    for (uint64_t seed : {1, 2}) {
      const auto spec = LayoutSpec::Parse(layout);
      const core::Household h = Generate(Model(), GeneratorConfig{}, spec, seed);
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
namespace {

TEST(GeneratorConfig, ProjectConfigEqualsTheDefaults) {
  auto root = core::ConfigReader::FromFile(std::string(COCO_SOURCE_DIR) + "/config/coco.yaml");
  GeneratorConfig c;
  c.target = "";
  c.doorway_m = 2.0;
  core::ReadSection(root, "generator", &c);
  const GeneratorConfig d;
  EXPECT_EQ(c.object_classes, d.object_classes);
  EXPECT_EQ(c.target, d.target);
  EXPECT_EQ(c.doorway_m, d.doorway_m);
  EXPECT_EQ(c.housekeep_csv, d.housekeep_csv);
  auto bad = core::ConfigReader::FromString("generator: {target: unicorn}\n", "g.yaml");
  EXPECT_THROW(core::ReadSection(bad, "generator", &c), core::ConfigError);
}

}  // namespace
}  // namespace coco::generator
