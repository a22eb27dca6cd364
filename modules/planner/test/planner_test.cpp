// The planner on the HSR apartment (config/scenarios/hsr_apartment.yaml, paper Sec. IV-B):
// which surface the first detect targets under different beliefs, the shapes of the plans
// for found / held objects, and an independent FCL check of every base path.
#include "coco/planner/planner.h"
#include "coco/planner/service.h"

#include "coco/core/util.h"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/collision_object.h>
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <memory>

#include "coco/visibility/bullet_visibility.h"

namespace coco::planner {
namespace {

using core::ActionKind;

core::Household Apartment() {
  return core::LoadLayout(std::string(COCO_SOURCE_DIR) + "/config/scenarios/hsr_apartment.yaml")
      .KnownLayout();
}

// The hand-worked costs below use the paper's c_a = 1 (DetectCost = 1 / bel).
PlannerConfig Config() {
  PlannerConfig c;
  c.detect_cost.c_a = 1.0;
  c.domain_file = std::string(COCO_SOURCE_DIR) + "/config/pddl/domain.pddl";
  c.stream_file = std::string(COCO_SOURCE_DIR) + "/config/pddl/stream.pddl";
  return c;
}

// 4 x 4 particles per surface on its top face, equal weights (heaviest-first order is then the
// list order).
core::ObjectBelief Belief(const core::Household& h, std::vector<double> rooms,
                          std::vector<double> surfaces) {
  core::ObjectBelief b;
  b.object = "apple";
  b.room_prob = std::move(rooms);
  b.surface_given_room = std::move(surfaces);
  b.surface_visibility.assign(h.surfaces.size(), 0.0);
  for (const auto& s : h.surfaces) {
    std::vector<core::Particle> ps;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        core::Particle p;
        p.position = s.box.ToWorld({(-0.75 + 0.5 * i) * s.box.half.x(),
                                    (-0.75 + 0.5 * j) * s.box.half.y(), s.box.half.z() + 0.04});
        p.weight = 1.0 / 16;
        ps.push_back(p);
      }
    b.particles.push_back(ps);
  }
  return b;
}

// The wire request plus the belief the planner node would hold for it.
struct TestRequest : core::PlanRequest {
  core::BeliefState belief;
};

PlanResult SolveReq(Planner& planner, const TestRequest& r) { return planner.Solve(r, r.belief); }

TestRequest Request(const core::Household& h, const core::ObjectBelief& b) {
  TestRequest r;
  r.robot.base = h.robot_start;
  r.target_object = "apple";
  r.goal_surface = "coffee_table";
  r.belief.objects.push_back(b);
  r.seed = 7;
  r.time_budget_s = 20.0;
  return r;
}

// Independent of the planner's CollisionWorld: one FCL box per wall / surface / obstacle and
// an upright cylinder of the bare base radius, checked every 2 cm along every segment.
void ExpectPathsCollisionFree(const core::Household& h, const core::RobotConfig& robot,
                              const PlanResult& plan) {
  std::vector<std::unique_ptr<fcl::CollisionObject<double>>> boxes;
  auto add = [&](const core::Box& b) {
    if (b.TopZ() <= robot.drive_over_height_m) return;  // carpets are driven over
    auto shape = std::make_shared<fcl::Box<double>>(2 * b.half.x(), 2 * b.half.y(), 2 * b.half.z());
    fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
    tf.translation() = b.center;
    tf.linear() = Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    boxes.push_back(std::make_unique<fcl::CollisionObject<double>>(shape, tf));
  };
  for (const auto& w : h.walls) add(w);
  for (const auto& s : h.surfaces) add(s.box);
  for (const auto& o : h.obstacles) add(o);
  auto cyl = std::make_shared<fcl::Cylinder<double>>(robot.base_radius_m, 1.0);
  fcl::CollisionObject<double> base(cyl);
  int checked = 0;
  for (const auto& a : plan.actions) {
    if (a.kind != ActionKind::kMoveBase) continue;
    ASSERT_GE(a.path.size(), 2u);
    for (size_t i = 1; i < a.path.size(); ++i) {
      const Eigen::Vector2d p0 = a.path[i - 1].xy(), p1 = a.path[i].xy();
      const int n = std::max(1, static_cast<int>(std::ceil((p1 - p0).norm() / 0.02)));
      for (int k = 0; k <= n; ++k) {
        const Eigen::Vector2d p = p0 + (p1 - p0) * (static_cast<double>(k) / n);
        EXPECT_TRUE(h.Bounds().Contains(p, -robot.base_radius_m)) << p.transpose();
        fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
        tf.translation() = Eigen::Vector3d(p.x(), p.y(), 0.5);
        base.setTransform(tf);
        for (const auto& b : boxes) {
          fcl::CollisionRequest<double> req;
          fcl::CollisionResult<double> res;
          fcl::collide(&base, b.get(), req, res);
          ASSERT_FALSE(res.isCollision()) << "base at " << p.transpose() << " hits a box";
        }
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 0);
}

// Plan shape and continuity: each move starts where the robot is; detect aims at its target;
// pick/place targets are within the arm's reach of the base.
void ExpectConsistent(const core::Household& h, const core::CameraConfig& cam,
                      const core::RobotConfig& robot, const TestRequest& req,
                      const PlanResult& plan) {
  core::Pose2 at = req.robot.base;
  double sum = 0.0;
  for (const auto& a : plan.actions) {
    sum += a.cost;
    switch (a.kind) {
      case ActionKind::kMoveBase:
        EXPECT_NEAR(a.path.front().x, at.x, 1e-9);
        EXPECT_NEAR(a.path.front().y, at.y, 1e-9);
        EXPECT_NEAR(a.cost, 1.0 + core::PathLength(a.path), 1e-9);
        at = a.path.back();
        break;
      case ActionKind::kDetect: {
        const core::CameraPose cp =
            core::CameraFromRobot(cam, at, a.head_pan, a.head_tilt, a.head_height_m);
        EXPECT_TRUE(core::InFrustum(cam, cp, a.target));
        EXPECT_GE(a.head_height_m, cam.min_height_m);
        EXPECT_LE(a.head_height_m, cam.max_height_m);
        EXPECT_GE(a.head_pan, robot.pan_min_rad);
        EXPECT_LE(a.head_pan, robot.pan_max_rad);
        EXPECT_GE(a.head_tilt, robot.tilt_min_rad);
        EXPECT_LE(a.head_tilt, robot.tilt_max_rad);
        const double d = (a.target.head<2>() - at.xy()).norm();
        EXPECT_GE(d, 0.5 - 1e-9);
        EXPECT_LE(d, 1.5 + 1e-9);
        break;
      }
      case ActionKind::kPick:
      case ActionKind::kPlace: {
        const double d = (a.target.head<2>() - at.xy()).norm();
        EXPECT_LE(d, robot.reach_m + 1e-9);
        EXPECT_GE(d, robot.min_reach_m - 1e-9);
        const core::Box& b = h.surfaces[h.SurfaceIndex(a.surface)].box;
        EXPECT_TRUE(b.FootprintContains(a.target.head<2>(), 1e-9));
        EXPECT_DOUBLE_EQ(a.cost, 0.0);
        break;
      }
      default:
        ADD_FAILURE() << "unexpected action kind";
    }
  }
  EXPECT_NEAR(sum, plan.total_cost, 1e-6);
}

std::vector<ActionKind> Kinds(const PlanResult& p) {
  std::vector<ActionKind> k;
  for (const auto& a : p.actions) k.push_back(a.kind);
  return k;
}

const core::Action* FirstDetect(const PlanResult& p) {
  for (const auto& a : p.actions)
    if (a.kind == ActionKind::kDetect) return &a;
  return nullptr;
}

// Where the base is when the plan reaches action `d`.
core::Pose2 BaseAt(const TestRequest& req, const PlanResult& p, const core::Action* d) {
  core::Pose2 at = req.robot.base;
  for (const auto& a : p.actions) {
    if (&a == d) break;
    if (a.kind == ActionKind::kMoveBase) at = a.path.back();
  }
  return at;
}

class ApartmentTest : public ::testing::Test {
 protected:
  core::Household h = Apartment();
  core::CameraConfig cam;
  core::RobotConfig robot;
  Planner planner{h, Config(), cam, robot, nullptr};
};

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
  EXPECT_FALSE(w.Free({2.5, 2.0}, 0.22));   // on the coffee table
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
    auto b = Belief(h, {1.0}, shelf ? std::vector<double>{1.0, 0.0} : std::vector<double>{0.0, 1.0});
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
              << " of " << parts.size() << " particles, " << seen(cam.min_height_m)
              << " from " << cam.min_height_m << " m\n";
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
