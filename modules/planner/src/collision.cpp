#include "coco/planner/collision.h"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/narrowphase/collision_object.h>

#include <cmath>

namespace coco::planner {

struct CollisionWorld::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObject<double>>> boxes;
  fcl::DynamicAABBTreeCollisionManager<double> manager;
  // One cylinder per radius in use (the planner uses one or two radii).
  mutable std::map<double, std::unique_ptr<fcl::CollisionObject<double>>> robots;
};

CollisionWorld::CollisionWorld(const core::Household& known, double robot_height_m,
                               double drive_over_m)
    : impl_(std::make_unique<Impl>()), bounds_(known.Bounds()), height_(robot_height_m) {
  auto add = [&](const core::Box& b) {
    if (b.BottomZ() >= height_) return;    // above the robot: cannot touch the base
    if (b.TopZ() <= drive_over_m) return;  // flat on the floor: driven over
    auto shape = std::make_shared<fcl::Box<double>>(2 * b.half.x(), 2 * b.half.y(), 2 * b.half.z());
    fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
    tf.translation() = b.center;
    tf.linear() = Eigen::AngleAxisd(b.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    impl_->boxes.push_back(std::make_unique<fcl::CollisionObject<double>>(shape, tf));
    impl_->boxes.back()->computeAABB();
  };
  for (const auto& w : known.walls) add(w);
  for (const auto& s : known.surfaces) add(s.box);
  for (const auto& o : known.obstacles) add(o);
  std::vector<fcl::CollisionObject<double>*> objs;
  for (auto& b : impl_->boxes) objs.push_back(b.get());
  impl_->manager.registerObjects(objs);
  impl_->manager.setup();
}

CollisionWorld::~CollisionWorld() = default;

std::unique_ptr<fcl::CollisionObject<double>>& CollisionWorld::Robot(double radius_m) const {
  auto& robot = impl_->robots[radius_m];
  if (!robot) {
    auto shape = std::make_shared<fcl::Cylinder<double>>(radius_m, height_);
    robot = std::make_unique<fcl::CollisionObject<double>>(shape);
  }
  return robot;
}

bool CollisionWorld::Free(const Eigen::Vector2d& xy, double radius_m) const {
  ++checks_;
  if (!bounds_.Contains(xy, -radius_m)) return false;
  auto& robot = Robot(radius_m);
  fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
  tf.translation() = Eigen::Vector3d(xy.x(), xy.y(), 0.5 * height_);  // cylinder centred on z
  robot->setTransform(tf);
  robot->computeAABB();
  fcl::DefaultCollisionData<double> data;
  impl_->manager.collide(robot.get(), &data, fcl::DefaultCollisionFunction<double>);
  return !data.result.isCollision();
}

double CollisionWorld::Clearance(const Eigen::Vector2d& xy, double radius_m) const {
  ++checks_;
  if (!bounds_.Contains(xy, -radius_m)) return -1.0;
  auto& robot = Robot(radius_m);
  fcl::Transform3<double> tf = fcl::Transform3<double>::Identity();
  tf.translation() = Eigen::Vector3d(xy.x(), xy.y(), 0.5 * height_);
  robot->setTransform(tf);
  robot->computeAABB();
  fcl::DefaultDistanceData<double> data;
  impl_->manager.distance(robot.get(), &data, fcl::DefaultDistanceFunction<double>);
  return data.result.min_distance;
}

bool CollisionWorld::SegmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                 double radius_m, double step_m) const {
  // Conservative advancement: where the disc has clearance c it can translate c without
  // touching anything, so the next check is max(c, step) further on (the bounds are a
  // rectangle, so both ends inside means the segment is). Where c < step this is the plain
  // check every step_m, confirmed with an exact collision query.
  const double len = (b - a).norm();
  if (!bounds_.Contains(a, -radius_m) || !bounds_.Contains(b, -radius_m)) return false;
  const Eigen::Vector2d dir = len > 0 ? Eigen::Vector2d((b - a) / len) : Eigen::Vector2d::Zero();
  double s = 0.0;
  for (;;) {
    const Eigen::Vector2d p = a + dir * std::min(s, len);
    const double c = Clearance(p, radius_m);
    if (c <= 1e-9 && !Free(p, radius_m)) return false;
    if (s >= len) return true;
    s = std::min(len, s + std::max(c, step_m));
  }
}

bool CollisionWorld::PathFree(const std::vector<core::Pose2>& path, double radius_m,
                              double step_m) const {
  if (path.size() == 1) return Free(path[0].xy(), radius_m);
  for (size_t i = 1; i < path.size(); ++i)
    if (!SegmentFree(path[i - 1].xy(), path[i].xy(), radius_m, step_m)) return false;
  return true;
}

}  // namespace coco::planner
