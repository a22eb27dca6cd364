// The planner on the HSR apartment (config/scenarios/hsr_apartment.yaml, paper Sec. IV-B):
// which surface the first detect targets under different beliefs, the shapes of the plans
// for found / held objects, and an independent FCL check of every base path.
#include "planner_fixture.h"

namespace coco::planner {
namespace {

using namespace testing_apartment;  // NOLINT: the fixture helpers of this test file
using core::ActionKind;

TEST_F(ApartmentTest, UniformOverSurfacesDetectsTheGoalSurfaceFirst) {
  // bel = 1/3 for every surface (room 2/3 x 1/2, 1/3 x 1): every DetectCost is 3, so all
  // surfaces are of highest belief and motion decides. The coffee table is closest to the
  // start (1, 1) and is the goal surface: seeing the apple there ends the task (determinised
  // detect adds (At ?o ?s)), so the plan is move + detect. The paper's Baseline, with a
  // uniform prior, also looks at the coffee table first (real-world appendix).
  const auto b = Belief(h, {2.0 / 3, 1.0 / 3}, {0.5, 0.5, 1.0});
  const TestRequest req = Request(h, b);
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  EXPECT_EQ(Kinds(p), (std::vector<ActionKind>{ActionKind::kMoveBase, ActionKind::kDetect}));
  const core::Action* d = FirstDetect(p);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->surface, "coffee_table");
  EXPECT_EQ(d->room, "living_room");
  EXPECT_NEAR(d->cost, 3.0, 1e-9);
  ExpectConsistent(h, cam, robot, req, p);
  ExpectPathsCollisionFree(h, robot, p);
}

TEST_F(ApartmentTest, UniformOverRoomsTradesBeliefAgainstMotion) {
  // bel(kitchen, table) = 0.5 x 1 (DetectCost 2) > bel(living, coffee) = 0.25 (DetectCost 4).
  // Any plan that detects on the table first costs at least (hand-computed lower bounds,
  // halfdiag = half footprint diagonal): move to within 1.5 m of the table:
  // 1 + (|(1,1)-(7.2,2)| - 1.5 - 0.72) = 1 + (6.28 - 2.22) = 5.06; detect 2; a move to the
  // pick pose >= 1; a move to within reach of the coffee table:
  // 1 + (4.7 - 0.9 - 0.72 - 0.9 - 0.58) = 2.6. Total >= 10.66. Detecting on the coffee table
  // from the start costs 4 + 1 + (a few metres) and already reaches the goal: cheaper.
  const auto b = Belief(h, {0.5, 0.5}, {0.5, 0.5, 1.0});
  const TestRequest req = Request(h, b);
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  const core::Action* d = FirstDetect(p);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->surface, "coffee_table");
  EXPECT_DOUBLE_EQ(d->cost, 4.0);
  EXPECT_LT(p.total_cost, 10.66);
  ExpectConsistent(h, cam, robot, req, p);
  ExpectPathsCollisionFree(h, robot, p);
}

TEST(PlanService, ARepeatedRequestIsAnsweredWithItsPlanNotPlannedAgain) {
  // The executor sends a request again when its plan does not come (LCM is UDP: the request
  // or the plan was lost). The planner answers it from the plan it made (same id, same
  // content): no second search (up to plan_budget_s) on a loaded robot. The same id with
  // other content (an executor restarted from an old state) is planned anew.
  const core::Household h = Apartment();
  PlanService s(Config(), core::CameraConfig{}, core::RobotConfig{}, nullptr);
  ASSERT_TRUE(s.SetWorld(h));
  core::BeliefState b;
  b.objects.push_back(Belief(h, {0.5, 0.5}, {0.5, 0.5, 1.0}));
  s.SetBelief([b](const core::Household&) { return b; });
  core::PlanRequest req = Request(h, b.objects[0]);
  req.request_id = 4;
  req.belief_seq = 0;
  s.Submit(req, 0.0);
  s.Submit(req, 0.0);  // duplicated on the way while it waits: one plan
  const auto first = s.Poll(0.0);
  ASSERT_TRUE(first.has_value());
  EXPECT_FALSE(s.Poll(0.0).has_value());
  s.Submit(req, 2.0);  // its plan was lost: sent again
  const auto again = s.Poll(2.0);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(s.replayed(), 1);
  EXPECT_EQ(again->request_id, 4);
  EXPECT_EQ(again->planning_time_s, first->planning_time_s);  // the stored plan, not a new search
  ASSERT_EQ(again->actions.size(), first->actions.size());
  req.robot.base.x += 1.0;  // same id, another robot pose: a new request
  s.Submit(req, 3.0);
  const auto other = s.Poll(3.0);
  ASSERT_TRUE(other.has_value());
  EXPECT_EQ(s.replayed(), 1);
}

TEST(PlanService, WaitsForAWorldWithTheGoalSurfaceThenForTheBelief) {
  // The soak lost a task when the new household's COCO_WORLD was lost in a flood: the
  // requests for the new goal surface were answered at once against the old layout and the
  // executor gave up after 5 of them (in 25 ms). Now such a request waits world_wait_s.
  const core::Household h = Apartment();
  PlannerConfig cfg = Config();
  cfg.belief_wait_s = 0.5;
  cfg.world_wait_s = 3.0;
  PlanService s(cfg, core::CameraConfig{}, core::RobotConfig{}, nullptr);
  core::PlanRequest req = Request(h, Belief(h, {0.5, 0.5}, {0.5, 0.5, 1.0}));
  req.request_id = 1;
  req.belief_seq = 0;
  s.Submit(req, 0.0);
  EXPECT_FALSE(s.Poll(1.0).has_value());  // no world yet: beyond belief_wait_s, within world_wait_s
  const auto none = s.Poll(3.0);
  ASSERT_TRUE(none.has_value());
  EXPECT_EQ(none->status, PlanStatus::kInvalidInput);

  const core::BeliefState b = [&] {
    core::BeliefState x;
    x.objects.push_back(Belief(h, {0.5, 0.5}, {0.5, 0.5, 1.0}));
    return x;
  }();
  ASSERT_TRUE(s.SetWorld(h));
  s.SetBelief([b](const core::Household&) { return b; });
  req.request_id = 2;
  req.goal_surface = "garage_shelf";  // a surface of the next household, not of this one
  s.Submit(req, 10.0);
  EXPECT_FALSE(s.Poll(11.0).has_value());
  const auto late = s.Poll(13.0);
  ASSERT_TRUE(late.has_value());
  EXPECT_EQ(late->status, PlanStatus::kInvalidInput);
  EXPECT_NE(late->reason.find("garage_shelf"), std::string::npos) << late->reason;

  req.request_id = 3;
  req.goal_surface = "coffee_table";
  s.Submit(req, 20.0);
  const auto ok = s.Poll(20.0);  // world and belief both there: at once
  ASSERT_TRUE(ok.has_value());
  EXPECT_EQ(ok->status, PlanStatus::kSolved) << ok->reason;
  EXPECT_EQ(ok->request_id, 3);
}

TEST_F(ApartmentTest, DetectCarriesTheBeliefItWasChargedFor) {
  // c_a = 4: DetectCost(coffee table) = 4 / (0.5 x 0.5) = 16, and the detect action reports
  // bel = 0.25 itself (the executor used to report 1 / cost = 1/16, off by c_a).
  PlannerConfig c = Config();
  c.detect_cost.c_a = 4.0;
  Planner p4(h, c, cam, robot, nullptr);
  const PlanResult p = SolveReq(p4, Request(h, Belief(h, {0.5, 0.5}, {0.5, 0.5, 1.0})));
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  for (const auto& a : p.actions) {
    if (a.kind != core::ActionKind::kDetect) {
      EXPECT_EQ(a.belief, 0.0);
      continue;
    }
    const double bel = a.surface == "table" ? 0.5 : 0.25;
    EXPECT_DOUBLE_EQ(a.belief, bel) << a.surface;
    EXPECT_DOUBLE_EQ(a.cost, 4.0 / bel) << a.surface;
    EXPECT_DOUBLE_EQ(a.cost, core::DetectCost(bel, 4.0, c.detect_cost.max));
  }
  ASSERT_NE(FirstDetect(p), nullptr);
}

TEST_F(ApartmentTest, DetectCostDividesByTheShareOfTheBeliefTheViewSees) {
  // bel(living, coffee table) = 0.9 x 1. Of the coffee table's 16 particles, 8 on its top
  // carry 0.8 of the weight and 8 50 m under the floor 0.2: no camera on the ring around
  // the table sees those, so a view's share is at most 0.8 and DetectCost (c_a = 1) is at
  // least 1 / (0.9 x 0.8) = 1.39, against 1 / 0.9 = 1.11 without the share. The share is
  // recomputed here from the plan's base pose and head (frustum only: no Bullet model).
  auto b = Belief(h, {0.9, 0.1}, {1.0, 0.0, 1.0});
  for (int i = 0; i < 16; ++i) {
    core::Particle& pt = b.particles[0][i];
    pt.weight = i < 8 ? 0.1 : 0.025;
    if (i >= 8) pt.position.z() = -50.0;
  }
  const TestRequest req = Request(h, b);
  for (const bool view_share : {true, false}) {
    PlannerConfig c = Config();
    c.detect_cost.view_share = view_share;
    Planner ps(h, c, cam, robot, nullptr);
    const PlanResult p = SolveReq(ps, req);
    ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
    const core::Action* d = FirstDetect(p);
    ASSERT_NE(d, nullptr);
    ASSERT_EQ(d->surface, "coffee_table");
    EXPECT_DOUBLE_EQ(d->belief, 0.9);  // the report stays bel(x_r, x_s)
    const core::CameraPose cp =
        core::CameraFromRobot(cam, BaseAt(req, p, d), d->head_pan, d->head_tilt, d->head_height_m);
    double seen = 0.0;
    for (const auto& pt : b.particles[0])
      if (core::InFrustum(cam, cp, pt.position)) seen += pt.weight;
    if (!view_share) {
      EXPECT_DOUBLE_EQ(d->cost, 1.0 / 0.9);
      continue;
    }
    EXPECT_GT(seen, 0.0);
    EXPECT_LE(seen, 0.8 + 1e-12);
    EXPECT_NEAR(d->cost, 1.0 / (0.9 * seen), 1e-9) << "share " << seen;
    EXPECT_GE(d->cost, 1.0 / (0.9 * 0.8) - 1e-9);
  }
}

TEST_F(ApartmentTest, UniformBeliefFromTheKitchenStillLooksAtTheGoalSurface) {
  // All surfaces 1/3 (DetectCost 3), robot at the far side of the kitchen table
  // (8.4, 2.0, pi). Looking at the table first costs at least 3 + 1 (move) + 1 (to the pick
  // pose) + 1 + (4.7 - 0.9 - 0.72 - 0.9 - 0.58 = 1.6) = 9.6 and is not done unless the apple
  // is there; looking at the coffee table costs 3 + 1 + (|(8.4,2)-(2.5,2)| - 1.5 - 0.58
  // = 3.82 at least, through the doorway) and ends the task when it succeeds. With real
  // samples the coffee-table plan is about 3 + 1 + 5 = 9, the table plan about 12 or more.
  const auto b = Belief(h, {2.0 / 3, 1.0 / 3}, {0.5, 0.5, 1.0});
  TestRequest req = Request(h, b);
  req.robot.base = {8.4, 2.0, core::kPi};
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  const core::Action* d = FirstDetect(p);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->surface, "coffee_table");
  EXPECT_EQ(Kinds(p), (std::vector<ActionKind>{ActionKind::kMoveBase, ActionKind::kDetect}));
  ExpectConsistent(h, cam, robot, req, p);
  ExpectPathsCollisionFree(h, robot, p);
}

TEST_F(ApartmentTest, NonGoalSurfaceOfHighestBeliefIsLookedAtThenPickAndPlace) {
  // bel(coffee table) = 0, bench 0.5 x 0.25 = 0.125 (DetectCost 8), table 0.5 x 1 = 0.5
  // (DetectCost 2) with the robot at the table: the table plan (about 2 + 2 + 2 + 6 = 12)
  // beats any bench plan (8 + 1 + 7 + ... > 16).
  const auto b = Belief(h, {0.5, 0.5}, {0.0, 0.25, 1.0});
  TestRequest req = Request(h, b);
  req.robot.base = {8.4, 2.0, core::kPi};
  if (getenv("PLANNER_DEBUG")) spdlog::set_level(spdlog::level::debug);
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  const core::Action* d = FirstDetect(p);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->surface, "table");
  EXPECT_DOUBLE_EQ(d->cost, 2.0);
  EXPECT_EQ(Kinds(p), (std::vector<ActionKind>{ActionKind::kMoveBase, ActionKind::kDetect,
                                               ActionKind::kMoveBase, ActionKind::kPick,
                                               ActionKind::kMoveBase, ActionKind::kPlace}));
  EXPECT_EQ(p.actions.back().surface, "coffee_table");
  ExpectConsistent(h, cam, robot, req, p);
  ExpectPathsCollisionFree(h, robot, p);
}

TEST_F(ApartmentTest, ConcentratedBeliefDetectsTheKitchenTable) {
  // bel(kitchen, table) = 0.9: DetectCost 1.11 against 1 / (0.1 x 0.5) = 20 elsewhere.
  const auto b = Belief(h, {0.1, 0.9}, {0.5, 0.5, 1.0});
  const TestRequest req = Request(h, b);
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  const core::Action* d = FirstDetect(p);
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->surface, "table");
  EXPECT_NEAR(d->cost, 1.0 / 0.9, 1e-9);
  // The belief pose is the heaviest particle (all equal: the first one).
  EXPECT_TRUE(d->target.isApprox(b.particles[2][0].position));
  ExpectConsistent(h, cam, robot, req, p);
  ExpectPathsCollisionFree(h, robot, p);
  // The kitchen is behind the divider: the first move cannot be a straight line.
  EXPECT_GT(p.actions[0].path.size(), 2u);
}

TEST_F(ApartmentTest, HeaviestParticleIsTheBeliefPose) {
  auto b = Belief(h, {0.1, 0.9}, {0.5, 0.5, 1.0});
  b.particles[2][5].weight = 0.5;
  const PlanResult p = SolveReq(planner, Request(h, b));
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  const core::Action* d = FirstDetect(p);
  ASSERT_NE(d, nullptr);
  EXPECT_TRUE(d->target.isApprox(b.particles[2][5].position));
}

TEST_F(ApartmentTest, FoundObjectIsPickedWithoutDetect) {
  auto b = Belief(h, {0.1, 0.9}, {0.5, 0.5, 1.0});
  b.found = true;
  b.found_surface = 2;
  b.found_position = {6.9, 1.8, 0.79};
  const TestRequest req = Request(h, b);
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  EXPECT_EQ(Kinds(p), (std::vector<ActionKind>{ActionKind::kMoveBase, ActionKind::kPick,
                                               ActionKind::kMoveBase, ActionKind::kPlace}));
  EXPECT_TRUE(p.actions[1].target.isApprox(b.found_position));
  EXPECT_EQ(p.actions[1].surface, "table");
  EXPECT_EQ(p.actions[3].surface, "coffee_table");
  ExpectConsistent(h, cam, robot, req, p);
  ExpectPathsCollisionFree(h, robot, p);
}

TEST(Carpet, AnAppleOnACornerCarpetIsPicked) {
  // The generator's 1.6 x 0.9 m, 2 cm carpet in a room corner (benchmark household 6r12s
  // 13993675533462999173): every base pose within reach of an apple near the corner is on the
  // carpet. With the carpet an obstacle the pick has no plan (the episode ended "stuck");
  // driven over (robot.drive_over_height_m) it is picked from on the carpet.
  auto r = core::ConfigReader::FromString(R"(name: corner_carpet
robot_start: [2.5, 2.5, 0.0]
rooms:
  - {name: playroom, min: [0, 0], max: [5, 5]}
surfaces:
  - {name: carpet, room: playroom, center: [4.55, 4.2], yaw: 1.5707963267948966, size: [1.6, 0.9, 0.02]}
  - {name: table, room: playroom, center: [1.5, 1.5], size: [1.0, 0.6, 0.75]}
walls:
  - {from: [0, 0], to: [5, 0]}
  - {from: [5, 0], to: [5, 5]}
  - {from: [5, 5], to: [0, 5]}
  - {from: [0, 5], to: [0, 0]}
)",
                                          "corner_carpet.yaml");
  const core::Household h = core::ParseLayout(r);
  core::CameraConfig cam;
  auto b = Belief(h, {1.0}, {0.5, 0.5});
  b.found = true;
  b.found_surface = 0;
  b.found_position = {4.78, 4.75, 0.06};  // 0.17 m from each wall
  TestRequest req = Request(h, b);
  req.goal_surface = "table";
  core::RobotConfig robot;
  Planner planner(h, Config(), cam, robot, nullptr);
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  EXPECT_EQ(Kinds(p), (std::vector<ActionKind>{ActionKind::kMoveBase, ActionKind::kPick,
                                               ActionKind::kMoveBase, ActionKind::kPlace}));
  ExpectPathsCollisionFree(h, robot, p);
  core::RobotConfig strict = robot;
  strict.drive_over_height_m = 0.0;
  Planner blocked(h, Config(), cam, strict, nullptr);
  EXPECT_NE(SolveReq(blocked, req).status, PlanStatus::kSolved);
  CollisionWorld on(h, 1.0, robot.drive_over_height_m), off(h, 1.0, 0.0);
  EXPECT_TRUE(on.Free({4.55, 4.2}, 0.22));
  EXPECT_FALSE(off.Free({4.55, 4.2}, 0.22));
}

TEST_F(ApartmentTest, HeldObjectIsPlaced) {
  auto req = Request(h, Belief(h, {0.5, 0.5}, {0.5, 0.5, 1.0}));
  req.robot.base = {7.0, 1.0, 0.0};
  req.robot.held_object = "apple";
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  EXPECT_EQ(Kinds(p), (std::vector<ActionKind>{ActionKind::kMoveBase, ActionKind::kPlace}));
  EXPECT_EQ(p.actions[1].surface, "coffee_table");
  const core::Box& top = h.surfaces[0].box;
  EXPECT_NEAR(p.actions[1].target.z(), top.TopZ(), 1e-9);
  ExpectConsistent(h, cam, robot, req, p);
  ExpectPathsCollisionFree(h, robot, p);
}

TEST_F(ApartmentTest, ObjectAlreadyOnGoalGivesEmptyPlan) {
  auto b = Belief(h, {0.5, 0.5}, {0.5, 0.5, 1.0});
  b.found = true;
  b.found_surface = 0;
  b.found_position = {2.5, 2.0, 0.49};
  const PlanResult p = SolveReq(planner, Request(h, b));
  EXPECT_EQ(p.status, PlanStatus::kSolved);
  EXPECT_TRUE(p.actions.empty());
  EXPECT_DOUBLE_EQ(p.total_cost, 0.0);
}

TEST_F(ApartmentTest, InvalidInputsAndTimeout) {
  const auto b = Belief(h, {0.5, 0.5}, {0.5, 0.5, 1.0});
  auto req = Request(h, b);
  req.goal_surface = "sofa";
  PlanResult p = SolveReq(planner, req);
  EXPECT_EQ(p.status, PlanStatus::kInvalidInput);
  EXPECT_STREQ(core::ToString(p.status), "invalid input");
  EXPECT_EQ(p.reason, "goal surface 'sofa' is not in the layout");
  req = Request(h, b);
  req.target_object = "pear";
  EXPECT_EQ(SolveReq(planner, req).reason, "belief has no entry for target 'pear'");
  req = Request(h, b);
  req.robot.base = {2.5, 2.0, 0.0};  // inside the coffee table
  EXPECT_EQ(SolveReq(planner, req).status, PlanStatus::kInvalidInput);
  req = Request(h, b);
  req.belief.objects[0].surface_given_room.pop_back();
  EXPECT_EQ(SolveReq(planner, req).status, PlanStatus::kInvalidInput);
  req = Request(h, b);
  req.time_budget_s = 1e-7;
  p = SolveReq(planner, req);
  EXPECT_EQ(p.status, PlanStatus::kTimeout) << p.reason;
  EXPECT_STREQ(core::ToString(p.status), "timeout");
}

TEST_F(ApartmentTest, UnreachableGoalSurfaceIsNoPlan) {
  // A goal surface above arm_max_height_m: inverse kinematics always fails.
  core::Household tall = h;
  tall.surfaces[0].box.center.z() = 0.9;
  tall.surfaces[0].box.half.z() = 0.6;  // top at 1.5 m > 1.35 m
  Planner p2(tall, Config(), cam, robot, nullptr);
  // bel(coffee table) = 0: a detect there cannot end the task, a place is needed.
  const PlanResult p = SolveReq(p2, Request(tall, Belief(tall, {0.5, 0.5}, {0.0, 1.0, 1.0})));
  EXPECT_EQ(p.status, PlanStatus::kNoPlan) << p.reason;
  EXPECT_GT(p.stream_failures, 0);
}

TEST_F(ApartmentTest, SameSeedSameSkeleton) {
  if (getenv("PLANNER_DEBUG")) spdlog::set_level(spdlog::level::debug);
  const auto b = Belief(h, {0.1, 0.9}, {0.5, 0.5, 1.0});
  const PlanResult p1 = SolveReq(planner, Request(h, b));
  Planner other(h, Config(), cam, robot, nullptr);  // fresh caches, same answer
  const PlanResult p2 = SolveReq(other, Request(h, b));
  ASSERT_EQ(p1.actions.size(), p2.actions.size());
  for (size_t i = 0; i < p1.actions.size(); ++i) {
    EXPECT_EQ(p1.actions[i].kind, p2.actions[i].kind);
    EXPECT_EQ(p1.actions[i].surface, p2.actions[i].surface);
    EXPECT_TRUE(p1.actions[i].target.isApprox(p2.actions[i].target));
    // Streams sample from per-instance seeds; grid paths, OMPL (per-query seed) and the
    // shortcutting are deterministic, so even the waypoints repeat.
    ASSERT_EQ(p1.actions[i].path.size(), p2.actions[i].path.size());
    for (size_t k = 0; k < p1.actions[i].path.size(); ++k) {
      EXPECT_DOUBLE_EQ(p1.actions[i].path[k].x, p2.actions[i].path[k].x);
      EXPECT_DOUBLE_EQ(p1.actions[i].path[k].y, p2.actions[i].path[k].y);
    }
  }
}

}  // namespace
}  // namespace coco::planner
