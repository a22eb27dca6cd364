#include "coco/simulator/simulator.h"

#include <gtest/gtest.h>

#include <cmath>

namespace coco::sim {
namespace {

using core::Action;
using core::ActionKind;
using core::ActionOutcome;

// A 6 x 4 m room, a table at (3, 2) (top 0.75 m), an apple and a mug on it, a wall stub.
const char* kLayout = R"(name: simtest
robot_start: [1.0, 2.0, 0.0]
object_classes: [apple, mug, banana]
rooms:
  - {name: kitchen, min: [0, 0], max: [6, 4]}
surfaces:
  - {name: table, room: kitchen, center: [3.0, 2.0], size: [1.2, 0.8, 0.75]}
  - {name: counter, room: kitchen, center: [5.5, 0.5], size: [0.8, 0.6, 0.9]}
walls:
  - {name: stub, from: [1.5, 3.0], to: [1.5, 4.0]}
objects:
  - {name: apple, surface: table, position: [2.7, 2.0, 0.79]}
  - {name: mug, surface: table, position: [3.3, 1.8, 0.8], size: [0.1, 0.1, 0.1]}
)";

core::Household Layout() {
  auto r = core::ConfigReader::FromString(kLayout, "simtest.yaml");
  return core::ParseLayout(r);
}

SimConfig Exact() {
  SimConfig c;
  c.detect_pose_sigma_m = 0.0;
  return c;
}

Action Move(std::vector<core::Pose2> path) {
  Action a;
  a.kind = ActionKind::kMoveBase;
  a.path = std::move(path);
  return a;
}

Action Head(double pan, double tilt, ActionKind kind = ActionKind::kMoveHead) {
  Action a;
  a.kind = kind;
  a.head_pan = pan;
  a.head_tilt = tilt;
  return a;
}

TEST(TimeModel, MoveBaseAndHeadFormulas) {
  const TimeModel t;
  // 2 m at 0.3 m/s plus a quarter turn at 0.5 rad/s.
  const std::vector<core::Pose2> path = {{0, 0, 0}, {1, 0, 0}, {1, 1, core::kPi / 2}};
  EXPECT_NEAR(MoveBaseDuration(t, 0.0, path), 2.0 / 0.3 + (core::kPi / 2) / 0.5, 1e-9);
  // Turning the short way round: -170 deg -> 170 deg is 20 deg.
  const double a = 170.0 * core::kPi / 180.0;
  EXPECT_NEAR(MoveBaseDuration(t, -a, {{0, 0, a}}), (2 * core::kPi - 2 * a) / 0.5, 1e-9);
  core::RobotState at;
  at.head_height_m = 1.0;
  EXPECT_NEAR(MoveHeadDuration(t, at, 0.5, -0.3, 1.0), 0.5, 1e-12);
  at.head_pan = 0.2;
  EXPECT_NEAR(MoveHeadDuration(t, at, 0.2, -0.8, 1.0), 0.8, 1e-12);
  // The torso lift moves with the head joints: 0.35 m at 0.1 m/s takes 3.5 s, which
  // dominates the 0.8 rad tilt (0.8 s); lowering takes as long.
  EXPECT_NEAR(MoveHeadDuration(t, at, 0.2, -0.8, 1.35), 3.5, 1e-12);
  at.head_height_m = 1.35;
  EXPECT_NEAR(MoveHeadDuration(t, at, 0.2, 0.0, 1.0), 3.5, 1e-12);
}

TEST(Simulator, EachActionTakesItsTimeModelDuration) {
  Simulator sim(Layout(), Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
  const TimeModel t;
  // move_base: (1,2,0) -> (1.5,2,0) -> (1.85,2, 0.3): 0.85 m, 0.3 rad.
  auto r = sim.Execute(Move({{1, 2, 0}, {1.5, 2, 0}, {1.85, 2, 0.3}}));
  ASSERT_EQ(r.result.outcome, ActionOutcome::kSucceeded) << r.result.reason;
  EXPECT_NEAR(r.result.duration_s, 0.85 / t.base_speed_mps + 0.3 / t.turn_rate_radps, 1e-9);
  EXPECT_NEAR(sim.state().base.x, 1.85, 1e-12);
  // Face the table again.
  r = sim.Execute(Move({{1.85, 2, 0.3}, {1.85, 2, 0.0}}));
  EXPECT_NEAR(r.result.duration_s, 0.3 / t.turn_rate_radps, 1e-9);
  // move_head: 0.4 pan, -0.5 tilt -> 0.5 s.
  r = sim.Execute(Head(0.4, -0.5));
  ASSERT_EQ(r.result.outcome, ActionOutcome::kSucceeded);
  EXPECT_NEAR(r.result.duration_s, 0.5 / t.head_speed_radps, 1e-12);
  // detect: head back to (0, -0.3) = 0.4 s of motion + 2 s dwell.
  Action d = Head(0.0, -0.3, ActionKind::kDetect);
  r = sim.Execute(d);
  ASSERT_TRUE(r.observation.has_value());
  EXPECT_NEAR(r.result.duration_s, t.detect_dwell_s + 0.4 / t.head_speed_radps, 1e-12);
  // pick: the apple is 0.85 m away (reach 0.9 m).
  Action p;
  p.kind = ActionKind::kPick;
  p.object = "apple";
  p.surface = "table";
  r = sim.Execute(p);
  ASSERT_EQ(r.result.outcome, ActionOutcome::kSucceeded) << r.result.reason;
  EXPECT_DOUBLE_EQ(r.result.duration_s, t.pick_s);
  EXPECT_EQ(sim.state().held_object, "apple");
  Action pl;
  pl.kind = ActionKind::kPlace;
  pl.surface = "table";
  pl.target = {2.6, 2.2, 0.75};
  r = sim.Execute(pl);
  ASSERT_EQ(r.result.outcome, ActionOutcome::kSucceeded) << r.result.reason;
  EXPECT_DOUBLE_EQ(r.result.duration_s, t.place_s);
  const double total = sim.sim_time_s();
  EXPECT_NEAR(total, 0.85 / 0.3 + 0.3 / 0.5 + 0.3 / 0.5 + 0.5 + 2.4 + 8 + 8, 1e-9);
}

TEST(Simulator, MoveBaseRejectsCollisionsAndFarStarts) {
  Simulator sim(Layout(), Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
  // Straight through the table (x 2.4..3.6).
  auto r = sim.Execute(Move({{1, 2, 0}, {4.5, 2, 0}}));
  EXPECT_EQ(r.result.outcome, ActionOutcome::kFailed);
  EXPECT_NE(r.result.reason.find("surface 'table'"), std::string::npos) << r.result.reason;
  EXPECT_NEAR(sim.state().base.x, 1.0, 1e-12);  // did not move
  // Grazing: the disc edge (0.22 m) within 0.18 m of the table at y = 1.6 - 0.18.
  r = sim.Execute(Move({{1, 2, 0}, {1, 1.42, 0}, {4.5, 1.42, 0}}));
  EXPECT_EQ(r.result.outcome, ActionOutcome::kFailed);
  // 0.25 m clear of the table's edge passes.
  r = sim.Execute(Move({{1, 2, 0}, {1, 1.35, 0}, {4.5, 1.35, 0}}));
  EXPECT_EQ(r.result.outcome, ActionOutcome::kSucceeded) << r.result.reason;
  // Into the wall stub.
  r = sim.Execute(Move({{4.5, 1.35, 0}, {4.5, 3.5, 0}, {1.0, 3.5, 0}}));
  EXPECT_EQ(r.result.outcome, ActionOutcome::kFailed);
  EXPECT_NE(r.result.reason.find("wall 'stub'"), std::string::npos) << r.result.reason;
  // A path that does not start at the robot.
  r = sim.Execute(Move({{1, 2, 0}, {1, 1, 0}}));
  EXPECT_EQ(r.result.outcome, ActionOutcome::kFailed);
  EXPECT_NE(r.result.reason.find("starts"), std::string::npos);
}

TEST(Simulator, TheBaseDrivesOverACarpet) {
  // A 2 cm carpet across the robot's way (x 1.5..2.1) is driven over; with
  // robot.drive_over_height_m 0 it is an obstacle like any surface.
  auto r = core::ConfigReader::FromString(R"(name: carpet
robot_start: [1.0, 1.0, 0.0]
rooms:
  - {name: kitchen, min: [0, 0], max: [6, 4]}
surfaces:
  - {name: carpet, room: kitchen, center: [1.8, 1.0], size: [0.6, 1.6, 0.02]}
)",
                                          "carpet.yaml");
  const core::Household h = core::ParseLayout(r);
  Simulator sim(h, Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
  auto res = sim.Execute(Move({{1, 1, 0}, {3, 1, 0}}));
  EXPECT_EQ(res.result.outcome, ActionOutcome::kSucceeded) << res.result.reason;
  core::RobotConfig strict;
  strict.drive_over_height_m = 0.0;
  Simulator sim0(h, Exact(), core::CameraConfig{}, strict, 7);
  res = sim0.Execute(Move({{1, 1, 0}, {3, 1, 0}}));
  EXPECT_EQ(res.result.outcome, ActionOutcome::kFailed);
  EXPECT_NE(res.result.reason.find("surface 'carpet'"), std::string::npos) << res.result.reason;
}

TEST(Simulator, MoveHeadRespectsJointLimits) {
  Simulator sim(Layout(), Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
  EXPECT_EQ(sim.Execute(Head(2.0, 0.0)).result.outcome, ActionOutcome::kFailed);  // pan > 1.75
  EXPECT_EQ(sim.Execute(Head(0.0, 0.8)).result.outcome, ActionOutcome::kFailed);  // tilt > 0.52
  EXPECT_EQ(sim.Execute(Head(-3.0, -1.0)).result.outcome, ActionOutcome::kSucceeded);
  EXPECT_DOUBLE_EQ(sim.state().head_pan, -3.0);
}

TEST(Simulator, DetectReportsVisibleObjectsOnly) {
  const core::CameraConfig cam;
  Simulator sim(Layout(), Exact(), cam, core::RobotConfig{}, 7);
  double pan, tilt;
  core::AimHead(cam, sim.state().base, sim.state().head_height_m, {3.0, 2.0, 0.75}, &pan, &tilt);
  Action d = Head(pan, tilt, ActionKind::kDetect);
  d.object = "apple";
  d.surface = "table";
  auto r = sim.Execute(d);
  ASSERT_EQ(r.result.outcome, ActionOutcome::kSucceeded) << r.result.reason;
  ASSERT_EQ(r.observation->detections.size(), 2u);
  EXPECT_EQ(r.observation->detections[0].object_class, "apple");
  EXPECT_EQ(r.observation->detections[0].surface, "table");
  EXPECT_NEAR((r.observation->detections[0].position - Eigen::Vector3d(2.7, 2.0, 0.79)).norm(), 0,
              1e-12);
  EXPECT_EQ(r.observation->looked_at_surface, "table");
  // Looking away: nothing seen. The look itself succeeds: a miss is news, not a failure.
  r = sim.Execute(Head(-3.0, tilt, ActionKind::kDetect));
  EXPECT_TRUE(r.observation->detections.empty());
  d.head_pan = -3.0;
  r = sim.Execute(d);
  EXPECT_EQ(r.result.outcome, ActionOutcome::kSucceeded);
  ASSERT_TRUE(r.observation.has_value());
  EXPECT_TRUE(r.observation->detections.empty());
}

TEST(Simulator, TheRaisedHeadSeesAHighShelfTopThatTheLowHeadCannot) {
  // A 1.3 m top cabinet against the north wall with a cup at the back of its top (centre
  // 0.27 m behind the front edge at y = 4.55); the camera 0.95 m in front of the edge. From
  // 1.0 m it looks up at the front face: only 2 of the cup's 15 sample points (its front top
  // corners) clear the edge, under the 30 % needed. From 1.35 m (torso lifted) it looks down
  // onto the top and sees the whole cup.
  auto r = core::ConfigReader::FromString(R"(name: shelf
robot_start: [2.5, 3.55, 1.5707963267948966]
object_classes: [cup]
rooms:
  - {name: kitchen, min: [0, 0], max: [5, 5]}
surfaces:
  - {name: top_cabinet, room: kitchen, center: [2.5, 4.725], size: [1.0, 0.35, 1.3]}
walls:
  - {from: [5, 5], to: [0, 5]}
objects:
  - {name: cup, class: cup, surface: top_cabinet, position: [2.5, 4.82, 1.34], size: [0.08, 0.08, 0.08]}
)",
                                          "shelf.yaml");
  const core::Household h = core::ParseLayout(r);
  const core::CameraConfig cam;  // 1.0-1.35 m
  Simulator sim(h, Exact(), cam, core::RobotConfig{}, 7);
  EXPECT_DOUBLE_EQ(sim.state().head_height_m, cam.min_height_m);  // starts torso down
  for (const double height : {cam.min_height_m, cam.max_height_m}) {
    Action d;
    d.kind = ActionKind::kDetect;
    d.object = "cup";
    d.surface = "top_cabinet";
    d.head_height_m = height;
    core::AimHead(cam, sim.state().base, height, {2.5, 4.82, 1.34}, &d.head_pan, &d.head_tilt);
    const double from = sim.state().head_height_m;
    const auto res = sim.Execute(d);
    ASSERT_TRUE(res.observation.has_value());
    EXPECT_NEAR(res.observation->camera.position.z(), height, 1e-12);
    EXPECT_NEAR(sim.state().head_height_m, height, 1e-12);
    EXPECT_EQ(res.result.outcome, ActionOutcome::kSucceeded) << res.result.reason;
    EXPECT_EQ(res.observation->detections.size(), height > 1.2 ? 1u : 0u) << "head " << height;
    // The lift is charged: |d height| / lift speed when it dominates the head joints.
    const double lift_s = std::abs(height - from) / SimConfig{}.time.lift_speed_mps;
    EXPECT_GE(res.result.duration_s, SimConfig{}.time.detect_dwell_s + lift_s - 1e-9);
  }
  Action too_high;
  too_high.kind = ActionKind::kMoveHead;
  too_high.head_height_m = 1.6;
  const auto bad = sim.Execute(too_high);
  EXPECT_EQ(bad.result.outcome, ActionOutcome::kFailed);
  EXPECT_NE(bad.result.reason.find("head_height 1.6 m outside [1, 1.35]"), std::string::npos)
      << bad.result.reason;
}

TEST(Simulator, AnObjectHidesTheOneBehindIt) {
  core::Household h = Layout();
  // A cereal box between the camera and the apple.
  core::ObjectPlacement box;
  box.name = "box";
  box.cls = "mug";
  box.surface = "table";
  box.position = {2.5, 2.0, 0.9};
  box.half = {0.03, 0.12, 0.15};
  h.objects.push_back(box);
  const core::CameraConfig cam;
  Simulator sim(h, Exact(), cam, core::RobotConfig{}, 7);
  double pan, tilt;
  core::AimHead(cam, sim.state().base, sim.state().head_height_m, {2.7, 2.0, 0.79}, &pan, &tilt);
  auto r = sim.Execute(Head(pan, tilt, ActionKind::kDetect));
  bool apple = false, boxseen = false;
  for (const auto& det : r.observation->detections) {
    apple |= det.object_id == "apple";
    boxseen |= det.object_id == "box";
  }
  EXPECT_FALSE(apple);
  EXPECT_TRUE(boxseen);
}

TEST(Simulator, BestViewFractionFindsAnObjectInTheOpenAndNotOneWalledIn) {
  core::Household h = Layout();
  {
    Simulator sim(h, Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
    // The apple stands free on the table: some view around it sees (almost) all of it.
    EXPECT_GE(sim.BestViewFraction("apple"), 0.7);
    EXPECT_TRUE(sim.Findable("apple"));
    EXPECT_EQ(sim.BestViewFraction("no_such_object"), 0.0);
  }
  // Four 0.4 m boxes around the apple, 6 cm from it: from 0.9 m away even the raised camera
  // (1.35 m) looks at the apple's top (0.83 m) under the boxes' tops (1.15 m).
  const Eigen::Vector3d apple = h.objects[static_cast<size_t>(h.ObjectIndex("apple"))].position;
  const double d = 0.06 + 0.04 + 0.02;
  const Eigen::Vector2d offsets[] = {{d, 0}, {-d, 0}, {0, d}, {0, -d}};
  for (int k = 0; k < 4; ++k) {
    core::ObjectPlacement b;
    b.name = "wall" + std::to_string(k);
    b.cls = "banana";
    b.surface = "table";
    b.half = k < 2 ? Eigen::Vector3d(0.02, 0.14, 0.2) : Eigen::Vector3d(0.14, 0.02, 0.2);
    b.position = {apple.x() + offsets[k].x(), apple.y() + offsets[k].y(), 0.95};
    h.objects.push_back(b);
  }
  Simulator sim(h, Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
  EXPECT_LT(sim.BestViewFraction("apple"), Exact().detect_min_visible_fraction);
  EXPECT_FALSE(sim.Findable("apple"));
}

TEST(Simulator, NoiseAndFalseDetectionsAreSeeded) {
  SimConfig cfg;  // sigma 0.01 m
  const core::CameraConfig cam;
  double pan, tilt;
  core::AimHead(cam, {1, 2, 0}, cam.min_height_m, {3.0, 2.0, 0.75}, &pan, &tilt);
  const Action d = Head(pan, tilt, ActionKind::kDetect);
  Simulator a(Layout(), cfg, cam, core::RobotConfig{}, 42);
  Simulator b(Layout(), cfg, cam, core::RobotConfig{}, 42);
  const auto ra = a.Execute(d), rb = b.Execute(d);
  ASSERT_EQ(ra.observation->detections.size(), 2u);
  const Eigen::Vector3d pa = ra.observation->detections[0].position;
  EXPECT_EQ(pa, rb.observation->detections[0].position);
  EXPECT_GT((pa - Eigen::Vector3d(2.7, 2.0, 0.79)).norm(), 0.0);
  EXPECT_LT((pa - Eigen::Vector3d(2.7, 2.0, 0.79)).norm(), 0.1);
  cfg.p_false_negative = 1.0;
  Simulator fn(Layout(), cfg, cam, core::RobotConfig{}, 42);
  EXPECT_TRUE(fn.Execute(d).observation->detections.empty());
  cfg.p_false_negative = 0.0;
  cfg.p_false_positive = 1.0;
  Simulator fp(Layout(), cfg, cam, core::RobotConfig{}, 42);
  Action dt = d;
  dt.surface = "table";
  const auto rf = fp.Execute(dt);
  ASSERT_EQ(rf.observation->detections.size(), 3u);
  EXPECT_EQ(rf.observation->detections[2].object_class, "banana");  // the only unseen class
  EXPECT_EQ(rf.observation->detections[2].surface, "table");
}

TEST(Simulator, PickAndPlacePreconditions) {
  Simulator sim(Layout(), Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
  Action p;
  p.kind = ActionKind::kPick;
  p.object = "apple";
  auto r = sim.Execute(p);  // 1.7 m away
  EXPECT_EQ(r.result.outcome, ActionOutcome::kFailed);
  EXPECT_NE(r.result.reason.find("from the base"), std::string::npos) << r.result.reason;
  Action pl;
  pl.kind = ActionKind::kPlace;
  pl.surface = "table";
  pl.target = {2.6, 2.2, 0.75};
  EXPECT_EQ(sim.Execute(pl).result.outcome, ActionOutcome::kFailed);  // nothing held
  ASSERT_EQ(sim.Execute(Move({{1, 2, 0}, {2.0, 2, 0}})).result.outcome, ActionOutcome::kSucceeded);
  p.surface = "counter";
  EXPECT_EQ(sim.Execute(p).result.outcome, ActionOutcome::kFailed);  // wrong place
  p.surface = "table";
  ASSERT_EQ(sim.Execute(p).result.outcome, ActionOutcome::kSucceeded);
  p.object = "mug";
  r = sim.Execute(p);
  EXPECT_EQ(r.result.outcome, ActionOutcome::kFailed);
  EXPECT_NE(r.result.reason.find("not empty"), std::string::npos);
  pl.target = {2.6, 2.7, 0.75};  // beside the table (y max 2.4)
  EXPECT_EQ(sim.Execute(pl).result.outcome, ActionOutcome::kFailed);
  pl.target = {2.6, 2.2, 0.3};  // under the top
  EXPECT_EQ(sim.Execute(pl).result.outcome, ActionOutcome::kFailed);
  pl.target = {3.5, 2.2, 0.75};  // on the table but 1.5 m away
  EXPECT_EQ(sim.Execute(pl).result.outcome, ActionOutcome::kFailed);
  pl.target = {2.6, 2.2, 0.75};
  ASSERT_EQ(sim.Execute(pl).result.outcome, ActionOutcome::kSucceeded);
  const auto& apple = sim.truth().objects[sim.truth().ObjectIndex("apple")];
  EXPECT_NEAR(apple.position.z(), 0.79, 1e-12);
  EXPECT_NEAR(apple.position.y(), 2.2, 1e-12);
  EXPECT_TRUE(sim.state().held_object.empty());
}

TEST(Simulator, PickTakesTheObjectOfTheClassOnTheNamedSurface) {
  // Two apples: "apple" on the table, "apple_2" on the counter. A pick of class apple on the
  // counter takes apple_2 (the soak's pillow / pillow_2 household failed 101 picks before).
  std::string text = kLayout;
  text += "  - {name: apple_2, class: apple, surface: counter, position: [5.4, 0.5, 0.94]}\n";
  auto r = core::ConfigReader::FromString(text, "simtest2.yaml");
  Simulator sim(core::ParseLayout(r), Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
  ASSERT_EQ(sim.Execute(Move({{1, 2, 0}, {1, 0.9, 0}, {4.7, 0.9, 0}})).result.outcome,
            ActionOutcome::kSucceeded);
  Action p;
  p.kind = ActionKind::kPick;
  p.object = "apple";
  p.surface = "counter";
  p.target = {5.4, 0.5, 0.94};
  const auto res = sim.Execute(p);
  ASSERT_EQ(res.result.outcome, ActionOutcome::kSucceeded) << res.result.reason;
  EXPECT_EQ(sim.state().held_object, "apple_2");
  EXPECT_EQ(sim.truth().objects[sim.truth().ObjectIndex("apple")].surface, "table");
}

TEST(Simulator, ResentCommandsAreAnsweredWithoutActingAgain) {
  Simulator sim(Layout(), Exact(), core::CameraConfig{}, core::RobotConfig{}, 7);
  bool repeated = true;
  auto r1 = sim.ExecuteOnce(5, Move({{1, 2, 0}, {1.6, 2, 0}}), &repeated);
  EXPECT_FALSE(repeated);
  ASSERT_EQ(r1.result.outcome, ActionOutcome::kSucceeded);
  const double t = sim.sim_time_s();
  // The same id again (even with a different body): same answer, no motion, no time.
  auto r2 = sim.ExecuteOnce(5, Move({{1.6, 2, 0}, {1.6, 1, 0}}), &repeated);
  EXPECT_TRUE(repeated);
  EXPECT_EQ(r2.result.duration_s, r1.result.duration_s);
  EXPECT_NEAR(sim.state().base.y, 2.0, 1e-12);
  EXPECT_EQ(sim.sim_time_s(), t);
  auto r3 = sim.ExecuteOnce(6, Head(0.0, -0.4, ActionKind::kDetect), &repeated);
  EXPECT_FALSE(repeated);
  ASSERT_TRUE(r3.observation.has_value());
  EXPECT_EQ(r3.observation->command_id, 6);
}

TEST(Simulator, ConfigReadsEveryKeyAndRejectsUnknownOnes) {
  auto root = core::ConfigReader::FromString(
      "sim:\n  time: {base_speed_mps: 0.5, pick_s: 3}\n  p_false_negative: 0.1\n", "t.yaml");
  SimConfig c;
  core::ReadSection(root, "sim", &c);
  EXPECT_DOUBLE_EQ(c.time.base_speed_mps, 0.5);
  EXPECT_DOUBLE_EQ(c.time.pick_s, 3.0);
  EXPECT_DOUBLE_EQ(c.p_false_negative, 0.1);
  auto bad = core::ConfigReader::FromString("sim:\n  time: {speed: 1}\n", "t.yaml");
  EXPECT_THROW(core::ReadSection(bad, "sim", &c), core::ConfigError);
  auto from_file = core::ConfigReader::FromFile(std::string(COCO_SOURCE_DIR) + "/config/coco.yaml");
  SimConfig d;
  core::ReadSection(from_file, "sim", &d);
  EXPECT_DOUBLE_EQ(d.time.turn_rate_radps, TimeModel{}.turn_rate_radps);
}

}  // namespace
}  // namespace coco::sim
