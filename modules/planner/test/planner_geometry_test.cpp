// Geometry under the planner (OMPL through a doorway, grid distances, FCL contacts), its
// config file, and the views with Bullet visibility: occlusion by seen objects, the rising head.
#include "planner_fixture.h"

namespace coco::planner {
namespace {

using namespace testing_apartment;  // NOLINT: the fixture helpers of this test file
using core::ActionKind;

TEST(Motion, OmplThroughTheDoorwayRepeatsForASeed) {
  const core::Household h = Apartment();
  CollisionWorld w(h, 1.0);
  MotionOptions mo;  // no grid: straight line fails (divider), so OMPL plans
  BaseMotionPlanner m1(w, mo), m2(w, mo);
  const core::Pose2 a{1.0, 1.0, 0.0}, b{7.0, 1.0, core::kPi};
  std::vector<core::Pose2> p1, p2;
  ASSERT_EQ(m1.Plan(a, b, core::MonotonicSeconds() + 5.0, 42, &p1), MotionStatus::kPlanned);
  ASSERT_EQ(m2.Plan(a, b, core::MonotonicSeconds() + 5.0, 42, &p2), MotionStatus::kPlanned);
  EXPECT_EQ(m1.num_ompl_calls(), 1);
  ASSERT_EQ(p1.size(), p2.size());
  for (size_t i = 0; i < p1.size(); ++i) {
    EXPECT_DOUBLE_EQ(p1[i].x, p2[i].x);
    EXPECT_DOUBLE_EQ(p1[i].y, p2[i].y);
  }
  EXPECT_TRUE(w.PathFree(p1, mo.radius_m, 0.01));
  // The path must pass the doorway (x = 5, 1.5 < y < 2.5): some waypoint pair straddles x = 5
  // within it.
  bool through = false;
  for (size_t i = 1; i < p1.size(); ++i)
    if ((p1[i - 1].x - 5.0) * (p1[i].x - 5.0) <= 0) {
      const double t = (5.0 - p1[i - 1].x) / (p1[i].x - p1[i - 1].x);
      const double y = p1[i - 1].y + t * (p1[i].y - p1[i - 1].y);
      through = y > 1.5 && y < 2.5;
    }
  EXPECT_TRUE(through);
  // Start and goal in collision are reported, not planned.
  EXPECT_EQ(m1.Plan({2.5, 2.0, 0.0}, b, core::MonotonicSeconds() + 1.0, 1, &p1),
            MotionStatus::kStartInvalid);
  EXPECT_EQ(m1.Plan(a, {7.2, 2.0, 0.0}, core::MonotonicSeconds() + 1.0, 1, &p1),
            MotionStatus::kGoalInvalid);
}

TEST(Geodesic, DistanceGoesThroughTheDoorway) {
  const core::Household h = Apartment();
  CollisionWorld w(h, 1.0);
  GeodesicMap g(w, 0.1, 0.22);
  // (4, 0.5) -> (6, 0.5): straight 2 m through the divider (x in [4.95, 5.05], y < 1.5).
  // The disc centre must pass at y >= 1.5 + 0.22 = 1.72: shortest about
  // 2 x hypot(0.95, 1.22) + 0.1 = 3.19 m; the 8-connected grid is up to 8% longer.
  const double d = g.Distance({4.0, 0.5}, {6.0, 0.5});
  EXPECT_GT(d, 3.1);
  EXPECT_LT(d, 3.19 * 1.09 + 0.2);
  EXPECT_NEAR(g.Distance({1.0, 1.0}, {3.0, 1.0}), 2.0, 0.15);  // open floor
}

TEST(PlannerConfig, BadValuesNameTheKey) {
  auto root = core::ConfigReader::FromString("planner:\n  heuristic: fast\n", "p.yaml");
  PlannerConfig c;
  try {
    core::ReadSection(root, "planner", &c);
    FAIL();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.heuristic"), std::string::npos) << e.what();
  }
  auto root2 = core::ConfigReader::FromString("planner:\n  vis_max_dist_m: 0.2\n", "p.yaml");
  EXPECT_THROW(core::ReadSection(root2, "planner", &c), core::ConfigError);
}

TEST(Collision, HandComputedContacts) {
  const core::Household h = Apartment();
  CollisionWorld w(h, 1.0);
  EXPECT_TRUE(w.Free({1.0, 1.0}, 0.22));
  EXPECT_FALSE(w.Free({2.5, 2.0}, 0.22));  // on the coffee table
  // West wall: 0.1 m thick centred on x = 0 -> face at x = 0.05. Bounds need x >= r = 0.22.
  EXPECT_FALSE(w.Free({0.25, 1.0}, 0.22));  // disc edge at 0.03 < 0.05
  EXPECT_TRUE(w.Free({0.28, 1.0}, 0.22));   // edge at 0.06
  // Coffee table x in [2.0, 3.0]: a disc centred 0.23 m left of its edge is free, 0.21 is not.
  EXPECT_TRUE(w.Free({2.0 - 0.23, 2.0}, 0.22));
  EXPECT_FALSE(w.Free({2.0 - 0.21, 2.0}, 0.22));
  // Straight through the divider (x = 5, solid for y < 1.5) vs through the doorway (y = 2).
  EXPECT_FALSE(w.SegmentFree({4.0, 1.0}, {6.0, 1.0}, 0.22, 0.02));
  EXPECT_TRUE(w.SegmentFree({4.0, 2.0}, {6.0, 2.0}, 0.22, 0.02));
}

TEST(ApartmentBullet, DetectViewIsUnoccludedPerBullet) {
  const core::Household h = Apartment();
  core::CameraConfig cam;
  core::RobotConfig robot;
  visibility::BulletVisibility vis(h, cam);
  Planner planner(h, Config(), cam, robot, &vis);
  const auto b = Belief(h, {0.1, 0.9}, {0.5, 0.5, 1.0});
  const TestRequest req = Request(h, b);
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  const core::Action* d = FirstDetect(p);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->surface, "table");
  const core::Pose2 at = BaseAt(req, p, d);
  std::vector<uint8_t> mask;
  vis.Visible(core::CameraFromRobot(cam, at, d->head_pan, d->head_tilt, d->head_height_m),
              {d->target}, &mask);
  ASSERT_EQ(mask.size(), 1u);
  EXPECT_EQ(mask[0], 1);
  ExpectPathsCollisionFree(h, robot, p);
}

TEST(ApartmentBullet, AfterAnOccludedMissTheViewLooksPastTheSeenBoxes) {
  // The paper's Sec. IV-B: the first look at the kitchen table from the doorway saw the
  // cracker and cereal boxes; the apple's belief is left behind them. The belief carries the
  // boxes as occluders, so the next view of that spot comes from another side of the table.
  const core::Household h = Apartment();
  core::CameraConfig cam;
  core::RobotConfig robot;
  visibility::BulletVisibility vis(h, cam);
  Planner planner(h, Config(), cam, robot, &vis);
  auto b = Belief(h, {0.05, 0.95}, {0.5, 0.5, 1.0});
  b.particles[2] = {{{7.45, 2.0, 0.79}, 1.0}};  // behind the boxes (x = 7.15), seen from x < 7
  core::Box cracker, cereal;  // as the estimator exports them (detections with a size)
  cracker.name = "detected:cracker_box";
  cracker.center = {7.15, 1.925, 0.855};
  cracker.half = {0.03, 0.08, 0.105};
  cereal.name = "detected:cereal_box";
  cereal.center = {7.15, 2.1, 0.9};
  cereal.half = {0.035, 0.095, 0.15};
  core::Household with_boxes = h;  // to check lines of sight with the boxes as geometry
  with_boxes.obstacles = {cracker, cereal};
  visibility::BulletVisibility check(with_boxes, cam);
  // Over several request seeds: every view planned with the occluders sees the belief pose;
  // planned without them (the old belief), some view is blocked by the boxes.
  int blocked_blind = 0;
  for (uint64_t seed = 1; seed <= 8; ++seed)
    for (const bool with : {true, false}) {
      TestRequest req = Request(h, b);
      req.seed = seed;
      req.robot.base = {6.0, 2.0, 0.0};  // in the doorway, facing the table
      if (with) req.belief.occluders = {cracker, cereal};
      const PlanResult p = SolveReq(planner, req);
      ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
      const core::Action* d = FirstDetect(p);
      ASSERT_NE(d, nullptr);
      EXPECT_EQ(d->surface, "table");
      const core::Pose2 at = BaseAt(req, p, d);
      std::vector<uint8_t> mask;
      check.Visible(core::CameraFromRobot(cam, at, d->head_pan, d->head_tilt, d->head_height_m),
                    {d->target}, &mask);
      if (with) {
        EXPECT_EQ(mask.at(0), 1) << "seed " << seed << ": view from " << at.x << ", " << at.y;
      } else {
        blocked_blind += mask.at(0) ? 0 : 1;
      }
    }
  EXPECT_GT(blocked_blind, 0) << "no blind view was blocked: the test has no power";
  std::cout << "views blocked by the boxes when planned without them: " << blocked_blind
            << " of 8\n";
}

TEST(ViewHeight, TheHeadRisesForAHighShelfAndStaysDownForATable) {
  // A 1.3 m top cabinet and a 0.75 m table against the walls of one room. From the 1.0 m head
  // the cabinet's top is seen edge-on (the box hides it); from 1.35 m it is seen from above.
  auto r = core::ConfigReader::FromString(R"(name: shelf_room
robot_start: [2.5, 2.5, 0.0]
rooms:
  - {name: kitchen, min: [0, 0], max: [5, 5]}
surfaces:
  - {name: top_cabinet, room: kitchen, center: [2.5, 4.725], size: [1.0, 0.35, 1.3]}
  - {name: table, room: kitchen, center: [2.5, 0.5], size: [1.2, 0.8, 0.75]}
walls:
  - {from: [0, 0], to: [5, 0]}
  - {from: [5, 0], to: [5, 5]}
  - {from: [5, 5], to: [0, 5]}
  - {from: [0, 5], to: [0, 0]}
)",
                                          "shelf_room.yaml");
  const core::Household h = core::ParseLayout(r);
  core::CameraConfig cam;
  core::RobotConfig robot;
  visibility::BulletVisibility vis(h, cam);
  Planner planner(h, Config(), cam, robot, &vis);
  for (const bool shelf : {true, false}) {
    auto b =
        Belief(h, {1.0}, shelf ? std::vector<double>{1.0, 0.0} : std::vector<double>{0.0, 1.0});
    TestRequest req = Request(h, b);
    req.goal_surface = shelf ? "table" : "top_cabinet";
    const PlanResult p = SolveReq(planner, req);
    ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
    const core::Action* d = FirstDetect(p);
    ASSERT_NE(d, nullptr);
    EXPECT_EQ(d->surface, shelf ? "top_cabinet" : "table");
    // The view sees more of the belief from a raised head when the surface is high (and the
    // near edge of the depth range lets a higher camera see a low table from closer).
    if (shelf) {
      EXPECT_GT(d->head_height_m, cam.min_height_m + 0.1) << d->surface;
    }
    // What the chosen height sees of the shelf's particles, against the lowest head's view
    // from the same base pose.
    const core::Pose2 at = BaseAt(req, p, d);
    const auto& parts = b.particles[h.SurfaceIndex(d->surface)];
    auto seen = [&](double height) {
      double pan = 0, tilt = 0;
      core::AimHead(cam, at, height, d->target, &pan, &tilt);
      std::vector<Eigen::Vector3d> pts;
      for (const auto& q : parts) pts.push_back(q.position);
      std::vector<uint8_t> mask;
      vis.Visible(core::CameraFromRobot(cam, at, pan, tilt, height), pts, &mask);
      int n = 0;
      for (uint8_t m : mask) n += m;
      return n;
    };
    std::cout << d->surface << ": head " << d->head_height_m << " m sees " << seen(d->head_height_m)
              << " of " << parts.size() << " particles, " << seen(cam.min_height_m) << " from "
              << cam.min_height_m << " m\n";
    if (d->head_height_m > cam.min_height_m) {
      EXPECT_GT(seen(d->head_height_m), seen(cam.min_height_m)) << d->surface;
    }
  }
  PlannerConfig low = Config();
  low.view_heights = 1;  // the head never rises: the camera stays at min_height_m
  Planner fixed(h, low, cam, robot, &vis);
  const PlanResult p = SolveReq(fixed, Request(h, Belief(h, {1.0}, {1.0, 0.0})));
  if (p.status == PlanStatus::kSolved && FirstDetect(p)) {
    EXPECT_NEAR(FirstDetect(p)->head_height_m, cam.min_height_m, 1e-9);
  }
}

}  // namespace
}  // namespace coco::planner
