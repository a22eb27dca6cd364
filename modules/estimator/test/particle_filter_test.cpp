// The pose particle filter (Algorithm 1) inside the estimator, against a real ray-cast
// visibility model: modules/visibility's BulletVisibility and the independent analytic ray
// caster of test_support.h.
#include <gtest/gtest.h>

#include <memory>
#include <set>
#include <tuple>

#include "coco/estimator/estimator.h"
#include "coco/visibility/bullet_visibility.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

using test::kBench;
using test::kCoffee;
using test::kTable;

core::Household HouseWithCerealBox() {
  core::Household h = test::TwoRoomHouse();
  core::Box cereal;  // stands on the coffee table, hides particles behind it
  cereal.name = "cereal_box_obstacle";
  cereal.center = {1.85, 2.0, 0.7 + 0.15};
  cereal.half = {0.04, 0.12, 0.15};
  h.obstacles.push_back(cereal);
  return h;
}

core::CameraConfig NarrowCamera() {
  core::CameraConfig cam;
  cam.hfov_deg = 30.0;  // sees only part of the coffee table from 1.2 m
  cam.vfov_deg = 40.0;
  cam.min_range_m = 0.3;
  return cam;
}

core::Observation LookAtCoffeeTable(const core::CameraConfig& cam, int64_t id) {
  core::Observation obs;
  obs.command_id = id;
  const core::Pose2 base{0.8, 2.0, 0.0};
  double pan, tilt;
  core::AimHead(cam, base, 1.1, {2.0, 1.75, 0.7}, &pan, &tilt);
  obs.robot.base = base;
  obs.robot.head_pan = pan;
  obs.robot.head_tilt = tilt;
  obs.camera = core::CameraFromRobot(cam, base, pan, tilt, 1.1);
  obs.looked_at_surface = "coffee_table";
  return obs;
}

std::unique_ptr<core::VisibilityModel> MakeVis(const std::string& kind, const core::Household& h,
                                               const core::CameraConfig& cam) {
  if (kind == "bullet") return std::make_unique<visibility::BulletVisibility>(h, cam);
  if (kind == "analytic") return std::make_unique<test::AnalyticVisibility>(h, cam);
  return nullptr;
}

class MissTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MissTest, EmptiesExactlyTheVisibleUnoccludedRegion) {
  const core::Household h = HouseWithCerealBox();
  const core::CameraConfig cam = NarrowCamera();
  auto vis = MakeVis(GetParam(), h, cam);
  if (!vis) GTEST_SKIP() << GetParam() << " visibility not built in this tree";
  EstimatorConfig cfg;
  cfg.method = "baseline";
  cfg.jitter_sigma_m = {0, 0, 0};  // survivors keep their exact positions
  Estimator est(h, cfg, cam, vis.get(), 3);
  est.Initialize({"apple"}, {});
  const auto obs = LookAtCoffeeTable(cam, 1);

  const auto before = est.filter("apple", kCoffee).positions();
  std::vector<uint8_t> mask0;
  vis->Visible(obs.camera, before, &mask0);
  int visible = 0, occluded = 0, outside = 0;
  std::set<std::tuple<double, double, double>> hidden;
  for (size_t i = 0; i < before.size(); ++i) {
    if (mask0[i]) {
      ++visible;
      continue;
    }
    hidden.insert({before[i].x(), before[i].y(), before[i].z()});
    if (core::InFrustum(cam, obs.camera, before[i]))
      ++occluded;
    else
      ++outside;
  }
  // The scene has all three kinds (otherwise the test proves nothing).
  ASSERT_GT(visible, 50);
  ASSERT_GT(occluded, 10);
  ASSERT_GT(outside, 50);

  est.Update(obs);
  EXPECT_NEAR(est.Export().objects[0].surface_visibility[kCoffee], visible / 1000.0, 1e-12);
  const auto& after = est.filter("apple", kCoffee).positions();
  std::vector<uint8_t> mask1;
  vis->Visible(obs.camera, after, &mask1);
  int kept_occluded = 0;
  for (size_t i = 0; i < after.size(); ++i) {
    EXPECT_EQ(mask1[i], 0) << "a visible particle survived the miss";
    EXPECT_TRUE(hidden.count({after[i].x(), after[i].y(), after[i].z()}))
        << "a survivor is not one of the hidden particles";
    if (core::InFrustum(cam, obs.camera, after[i])) ++kept_occluded;
  }
  EXPECT_GT(kept_occluded, 0) << "occluded particles were removed";
  // Surfaces out of view keep their particles untouched.
  EXPECT_EQ(est.Export().objects[0].surface_visibility[kTable], 0.0);
}

INSTANTIATE_TEST_SUITE_P(Visibility, MissTest, ::testing::Values("analytic", "bullet"));

TEST(ParticleFilter, RepeatedLookAtASearchedRegionSeesNoParticles) {
  // After a miss the seen region holds no particles (jitter 0), so the same look gives
  // v = 0 and adds no evidence: the discrete belief does not move.
  const core::Household h = HouseWithCerealBox();
  const core::CameraConfig cam = NarrowCamera();
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "baseline";
  cfg.jitter_sigma_m = {0, 0, 0};
  Estimator est(h, cfg, cam, &vis, 3);
  est.Initialize({"apple"}, {});
  est.Update(LookAtCoffeeTable(cam, 1));
  const auto b1 = est.Export().objects[0];
  EXPECT_LT(b1.surface_given_room[kCoffee], 0.5);
  est.Update(LookAtCoffeeTable(cam, 2));
  const auto b2 = est.Export().objects[0];
  EXPECT_EQ(b2.surface_visibility[kCoffee], 0.0);
  EXPECT_NEAR(b2.surface_given_room[kCoffee], b1.surface_given_room[kCoffee], 1e-12);
  EXPECT_NEAR(b2.room_prob[0], b1.room_prob[0], 1e-12);
}

TEST(ParticleFilter, ConvergesToTheDetectedPose) {
  const core::Household h = test::TwoRoomHouse();
  core::CameraConfig cam;
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "baseline";
  Estimator est(h, cfg, cam, &vis, 5);
  est.Initialize({"apple"}, {});
  const Eigen::Vector3d truth(2.2, 1.85, 0.74);
  for (int i = 1; i <= 3; ++i) {
    core::Observation obs = LookAtCoffeeTable(cam, i);
    core::Detection d;
    d.object_class = "apple";
    d.surface = "coffee_table";
    d.position = truth;
    obs.detections.push_back(d);
    est.Update(obs);
  }
  const auto& f = est.filter("apple", kCoffee);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  int near = 0;
  for (int i = 0; i < f.size(); ++i) {
    mean += f.weights()[i] * f.positions()[i];
    if ((f.positions()[i] - truth).head<2>().norm() < 0.2) ++near;
  }
  EXPECT_LT((mean - truth).head<2>().norm(), 0.03);
  // Jitter (0.05 m per axis) after each resampling keeps a spread of about 0.06 m per axis:
  // 0.2 m is ~3 sigma in 2-D (98.9% of a Gaussian).
  EXPECT_GT(near, 950);
  // The belief exported for the planner agrees, and the object is marked found.
  const auto b = est.Export();
  EXPECT_TRUE(b.objects[0].found);
  EXPECT_LT((b.objects[0].found_position - truth).norm(), 1e-12);
  // DetectCost is cheapest at the detected pose.
  EXPECT_LT(est.DetectCost("apple", kCoffee, truth),
            est.DetectCost("apple", kCoffee, {1.7, 2.3, 0.74}));
}

TEST(ParticleFilter, VanishedWeightsReinitialiseUniformly) {
  const core::Household h = test::TwoRoomHouse();
  core::CameraConfig cam;
  cam.max_range_m = 20;
  test::FractionVisibility vis(h);
  vis.Set("coffee_table", 1.0);  // the whole surface seen, apple not there
  EstimatorConfig cfg;
  cfg.method = "baseline";
  Estimator est(h, cfg, cam, &vis, 5);
  est.Initialize({"apple"}, {});
  core::Observation obs;
  obs.command_id = 1;
  obs.camera.position = {2, 2, 2};
  const auto rep = est.Update(obs);
  ASSERT_EQ(rep.reinitialised, std::vector<std::string>{"apple/coffee_table"});
  const auto& f = est.filter("apple", kCoffee);
  double mx = 0, mxx = 0;
  for (const auto& p : f.positions()) {
    mx += p.x() / f.size();
    mxx += p.x() * p.x() / f.size();
  }
  // Uniform on [1.65, 2.35]: std = 0.7 / sqrt(12) = 0.202.
  EXPECT_NEAR(std::sqrt(mxx - mx * mx), 0.202, 0.02);
  EXPECT_NEAR(f.weights()[0], 1e-3, 1e-15);
}

double MeanDistance(const SurfaceParticleFilter& f, const Eigen::Vector3d& p) {
  double d = 0;
  for (int i = 0; i < f.size(); ++i) d += f.weights()[i] * (f.positions()[i] - p).norm();
  return d;
}

TEST(ParticleFilter, SimilarityReweightingEq15) {
  const core::Household h = test::TwoRoomHouse();
  core::CameraConfig cam;
  cam.max_range_m = 20;
  test::FractionVisibility vis(h);  // nothing of the apple visible
  const Eigen::Vector3d banana(2.3, 2.3, 0.74);
  for (double sim : {0.8, -0.8}) {
    EstimatorConfig cfg;
    cfg.method = "comodel";
    cfg.similarity_transform = "identity";
    Estimator est(h, cfg, cam, &vis, 9);
    SemanticInputs in;
    in.similarity[{"apple", "banana"}] = sim;
    est.Initialize({"apple"}, in);
    const double d0 = MeanDistance(est.filter("apple", kCoffee), banana);
    const double bench0 = MeanDistance(est.filter("apple", kBench), banana);
    const auto table0 = est.filter("apple", kTable).positions();
    core::Observation obs;
    obs.command_id = 1;
    obs.camera.position = {1, 1, 1.1};
    core::Detection d;
    d.object_class = "banana";
    d.surface = "coffee_table";
    d.position = banana;
    obs.detections.push_back(d);
    est.Update(obs);
    const double d1 = MeanDistance(est.filter("apple", kCoffee), banana);
    const double bench1 = MeanDistance(est.filter("apple", kBench), banana);
    if (sim > 0) {
      EXPECT_LT(d1, d0 - 0.02);
      EXPECT_LT(bench1, bench0 - 0.005);
    } else {
      // The bench is 1.7 m away: for sim < 0 eq. 15 varies by only 5% across it, below the
      // resampling noise, so only the coffee table is checked.
      EXPECT_GT(d1, d0 + 0.02);
    }
    // Another room's filter is not touched by eq. 15.
    EXPECT_EQ(est.filter("apple", kTable).positions(), table0);
  }
}

TEST(ParticleFilter, DeterministicGivenTheSeed) {
  const core::Household h = HouseWithCerealBox();
  const core::CameraConfig cam = NarrowCamera();
  auto run = [&](uint64_t seed) {
    test::AnalyticVisibility vis(h, cam);
    EstimatorConfig cfg;
    cfg.method = "comodel";
    Estimator est(h, cfg, cam, &vis, seed);
    SemanticInputs in;
    in.similarity[{"apple", "banana"}] = 0.9;
    est.Initialize({"apple"}, in);
    auto obs = LookAtCoffeeTable(cam, 1);
    core::Detection d;
    d.object_class = "banana";
    d.surface = "coffee_table";
    d.position = {2.0, 1.8, 0.74};
    obs.detections.push_back(d);
    est.Update(obs);
    est.Update(LookAtCoffeeTable(cam, 2));
    return est.Snapshot();
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(DetectCost, InverseOfTheBeliefWithPoseNeighbourhood) {
  // Uniform: bel(x_r, x_s) = 0.25 for the coffee table; bel(x_p) = particle mass within
  // 0.35 m of the centre of a 0.7 m square = pi 0.35^2 / 0.49 = 0.785 (in expectation):
  // cost = c_a / (0.25 * 0.785) = 5.09 with c_a = 1.
  const core::Household h = test::TwoRoomHouse();
  core::CameraConfig cam;
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "baseline";
  cfg.detect_cost.c_a = 1.0;
  Estimator est(h, cfg, cam, &vis, 1);
  est.Initialize({"apple"}, {});
  EXPECT_NEAR(est.DetectCost("apple", kCoffee, {2.0, 2.0, 0.74}), 5.09, 0.25);
  // Table: bel = 0.5 -> 2.55.
  EXPECT_NEAR(est.DetectCost("apple", kTable, {7.5, 2.5, 0.74}), 2.55, 0.15);
  // Far from every particle: the clip.
  EXPECT_EQ(est.DetectCost("apple", kTable, {0, 0, 0}), cfg.detect_cost.max);
  // The same c_a as the planner's (section detect_cost:): c_a = 8 costs 8 times as much.
  EstimatorConfig c8 = cfg;
  c8.detect_cost.c_a = 8.0;
  Estimator est8(h, c8, cam, &vis, 1);
  est8.Initialize({"apple"}, {});
  EXPECT_NEAR(est8.DetectCost("apple", kCoffee, {2.0, 2.0, 0.74}),
              8.0 * est.DetectCost("apple", kCoffee, {2.0, 2.0, 0.74}), 1e-9);
}

TEST(Export, SummaryIsTruncatedAndNormalised) {
  const core::Household h = test::TwoRoomHouse();
  core::CameraConfig cam;
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "baseline";
  cfg.summary_particles = 10;
  Estimator est(h, cfg, cam, &vis, 1);
  est.Initialize({"apple"}, {});
  const auto b = est.Export();
  ASSERT_EQ(b.objects[0].particles.size(), 3u);
  for (const auto& ps : b.objects[0].particles) {
    ASSERT_EQ(ps.size(), 10u);
    double sum = 0;
    for (const auto& p : ps) sum += p.weight;
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
  EXPECT_EQ(est.Export(0).objects[0].particles[0].size(), 1000u);
}

}  // namespace
}  // namespace coco::estimator
