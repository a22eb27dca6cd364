// Shared by the planner tests on the HSR apartment (config/scenarios/hsr_apartment.yaml):
// the layout, the unit-test config (c_a = 1, so hand-worked costs are the paper's), requests
// with beliefs, an independent FCL check of base paths, and the apartment fixture.
#pragma once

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
namespace testing_apartment {

using core::ActionKind;

inline core::Household Apartment() {
  return core::LoadLayout(std::string(COCO_SOURCE_DIR) + "/config/scenarios/hsr_apartment.yaml")
      .KnownLayout();
}

// The hand-worked costs below use the paper's c_a = 1 (DetectCost = 1 / bel).
inline PlannerConfig Config() {
  PlannerConfig c;
  c.detect_cost.c_a = 1.0;
  c.domain_file = std::string(COCO_SOURCE_DIR) + "/config/pddl/domain.pddl";
  c.stream_file = std::string(COCO_SOURCE_DIR) + "/config/pddl/stream.pddl";
  return c;
}

// 4 x 4 particles per surface on its top face, equal weights (heaviest-first order is then the
// list order).
inline core::ObjectBelief Belief(const core::Household& h, std::vector<double> rooms,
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

inline PlanResult SolveReq(Planner& planner, const TestRequest& r) {
  return planner.Solve(r, r.belief);
}

inline TestRequest Request(const core::Household& h, const core::ObjectBelief& b) {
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
inline void ExpectPathsCollisionFree(const core::Household& h, const core::RobotConfig& robot,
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
inline void ExpectConsistent(const core::Household& h, const core::CameraConfig& cam,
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

inline std::vector<ActionKind> Kinds(const PlanResult& p) {
  std::vector<ActionKind> k;
  for (const auto& a : p.actions) k.push_back(a.kind);
  return k;
}

inline const core::Action* FirstDetect(const PlanResult& p) {
  for (const auto& a : p.actions)
    if (a.kind == ActionKind::kDetect) return &a;
  return nullptr;
}

// Where the base is when the plan reaches action `d`.
inline core::Pose2 BaseAt(const TestRequest& req, const PlanResult& p, const core::Action* d) {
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

}  // namespace testing_apartment
}  // namespace coco::planner
