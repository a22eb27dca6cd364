// The real-world scene of Sec. IV-B with real ray casts: the apple is on the kitchen table
// behind a cracker box and a cereal box; a look at the table misses the apple but sees the
// banana. The co-location model keeps the apple's belief in the kitchen (the paper's
// "prompting the robot to detect the table from a different viewpoint"); the baseline drops it.
#include <gtest/gtest.h>

#include "coco/estimator/estimator.h"
#include "coco/visibility/bullet_visibility.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

using test::kKitchen;
using test::kTable;

core::Household Scene() {
  core::Household h = test::TwoRoomHouse();
  core::Box cracker, cereal;  // in front of the apple's half of the table, seen from x < 7.5
  cracker.name = "cracker_box";
  cracker.center = {7.35, 2.35, 0.7 + 0.12};
  cracker.half = {0.04, 0.12, 0.12};
  cereal.name = "cereal_box";
  cereal.center = {7.35, 2.62, 0.7 + 0.15};
  cereal.half = {0.04, 0.14, 0.15};
  h.obstacles = {cracker, cereal};
  return h;
}

core::Observation LookAtTable(const core::CameraConfig& cam) {
  core::Observation obs;
  obs.command_id = 1;
  const core::Pose2 base{6.2, 2.5, 0.0};
  double pan, tilt;
  core::AimHead(cam, base, 1.1, {7.5, 2.5, 0.7}, &pan, &tilt);
  obs.camera = core::CameraFromRobot(cam, base, pan, tilt, 1.1);
  obs.looked_at_surface = "table";
  core::Detection banana;
  banana.object_class = "banana";
  banana.surface = "table";
  banana.position = {7.3, 2.05, 0.74};  // the visible front corner
  obs.detections.push_back(banana);
  return obs;
}

double KitchenAfterLook(const std::string& method, core::VisibilityModel* vis,
                        const core::Household& h, const core::CameraConfig& cam, double* v) {
  EstimatorConfig cfg;
  cfg.method = method;
  Estimator est(h, cfg, cam, vis, 21);
  SemanticInputs in;
  in.similarity[{"apple", "banana"}] = 0.421;  // measured MiniLM cosine (docs/estimator.md)
  in.toggle["banana"] = 0.0;
  est.Initialize({"apple"}, in);
  est.Update(LookAtTable(cam));
  const auto b = est.Export().objects[0];
  *v = b.surface_visibility[kTable];
  return b.room_prob[kKitchen];
}

void CheckScene(core::VisibilityModel* vis_base, core::VisibilityModel* vis_co,
                const core::Household& h, const core::CameraConfig& cam) {
  double v1 = 0, v2 = 0;
  const double base = KitchenAfterLook("baseline", vis_base, h, cam, &v1);
  const double co = KitchenAfterLook("comodel", vis_co, h, cam, &v2);
  // The boxes hide part of the table: partial visibility, so even the baseline keeps some mass.
  EXPECT_GT(v1, 0.2);
  EXPECT_LT(v1, 0.95);
  EXPECT_EQ(v1, v2);  // same seed, same particles
  EXPECT_LT(base, 0.5);
  // sim' = 2 (0.421 - 0.20) = 0.442: the banana multiplies kitchen by 0.98 (0.442 + 0.279) +
  // 0.01 = 0.717 and the living room by 0.98 * 0.279 + 0.01 = 0.283 (odds x 2.53).
  const double odds = (co / (1 - co)) / (base / (1 - base));
  EXPECT_NEAR(odds, (0.98 * (0.442 + 0.558 / 2) + 0.01) / (0.98 * 0.558 / 2 + 0.01), 1e-9);
  EXPECT_GT(co, base + 0.15);
}

TEST(Scene, BananaKeepsTheAppleInTheKitchenAnalytic) {
  const auto h = Scene();
  core::CameraConfig cam;
  test::AnalyticVisibility a(h, cam), b(h, cam);
  CheckScene(&a, &b, h, cam);
}

TEST(Scene, BananaKeepsTheAppleInTheKitchenBullet) {
  const auto h = Scene();
  core::CameraConfig cam;
  visibility::BulletVisibility a(h, cam), b(h, cam);
  CheckScene(&a, &b, h, cam);
}

TEST(Scene, BulletAndAnalyticVisibilityAgree) {
  // The estimator's tests use both; they must agree on the particles of this scene except at
  // grazing boundaries.
  const auto h = Scene();
  core::CameraConfig cam;
  test::AnalyticVisibility analytic(h, cam);
  visibility::BulletVisibility bullet(h, cam);
  EstimatorConfig cfg;
  cfg.method = "baseline";
  Estimator est(h, cfg, cam, &analytic, 3);
  est.Initialize({"apple"}, {});
  const auto& pts = est.filter("apple", kTable).positions();
  const auto obs = LookAtTable(cam);
  std::vector<uint8_t> ma, mb;
  analytic.Visible(obs.camera, pts, &ma);
  bullet.Visible(obs.camera, pts, &mb);
  int differ = 0, seen = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    differ += ma[i] != mb[i];
    seen += mb[i];
  }
  EXPECT_GT(seen, 100);
  EXPECT_LE(differ, 10) << "of " << pts.size();
}

}  // namespace
}  // namespace coco::estimator

namespace coco::estimator {
namespace {

// A detected object occludes what is behind it with the extent the detector measured (a 2-D
// box and depth); without one, a small cube (detected_object_half_m). The belief exports the
// boxes for the planner's views, except task objects.
TEST(Occluders, ADetectionsSizeIsItsOccluderAndTheBeliefCarriesIt) {
  const core::Household h = test::TwoRoomHouse();
  core::CameraConfig cam;
  auto look = [&](bool sized) {
    core::Observation obs = LookAtTable(cam);
    obs.detections.clear();
    core::Detection wall;  // a 0.6 m wide, 0.3 m tall box across the table's near half
    wall.object_class = "cereal_box";
    wall.surface = "table";
    wall.position = {7.2, 2.5, 0.85};
    if (sized) wall.size = {0.08, 0.6, 0.3};
    obs.detections.push_back(wall);
    test::AnalyticVisibility vis(h, cam);
    EstimatorConfig cfg;
    cfg.method = "baseline";
    Estimator est(h, cfg, cam, &vis, 21);
    est.Initialize({"apple"}, {});
    est.Update(obs);
    const core::BeliefState b = est.Export();
    EXPECT_EQ(vis.num_dynamic(), 1u);
    return b;
  };
  const core::BeliefState cube = look(false), sized = look(true);
  ASSERT_EQ(sized.occluders.size(), 1u);
  EXPECT_EQ(sized.occluders[0].name, "detected:cereal_box");
  EXPECT_EQ(sized.occluders[0].half, Eigen::Vector3d(0.04, 0.3, 0.15));
  EXPECT_EQ(cube.occluders[0].half,
            Eigen::Vector3d::Constant(EstimatorConfig{}.detected_object_half_m));
  // The measured box hides more of the table: less of it was seen, more belief stays there.
  EXPECT_LT(sized.objects[0].surface_visibility[kTable] + 0.1,
            cube.objects[0].surface_visibility[kTable]);
  EXPECT_GT(sized.objects[0].room_prob[kKitchen], cube.objects[0].room_prob[kKitchen]);

  // A detection of the task class is tracked as the object, never exported as an occluder.
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "baseline";
  Estimator est(h, cfg, cam, &vis, 21);
  est.Initialize({"apple"}, {});
  core::Observation obs = LookAtTable(cam);
  obs.detections.clear();
  core::Detection apple;
  apple.object_class = "apple";
  apple.surface = "table";
  apple.position = {7.4, 2.2, 0.74};
  obs.detections.push_back(apple);
  est.Update(obs);
  EXPECT_TRUE(est.Export().occluders.empty());
  EXPECT_TRUE(est.Export().objects[0].found);
}

}  // namespace
}  // namespace coco::estimator
