// Collision checks for the robot base against the known static layout, with FCL 0.7.
// The base is an upright cylinder (radius from RobotConfig, plus a clearance) from the floor
// to `robot_height_m`; walls, surfaces and obstacles are FCL boxes in one broadphase manager
// that is built once per layout and reused for every query.
#pragma once

#include <Eigen/Core>

#include <map>
#include <memory>
#include <vector>

#include "coco/core/geometry.h"
#include "coco/core/household.h"

namespace fcl {
template <typename S>
class CollisionObject;
}  // namespace fcl

namespace coco::planner {

class CollisionWorld {
 public:
  /// `robot_height_m`: height of the base cylinder [m]; boxes entirely above it are ignored,
  /// and so are boxes whose top is at most `drive_over_m` (carpets: the base drives over).
  CollisionWorld(const core::Household& known, double robot_height_m, double drive_over_m = 0.0);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// The base disc of `radius_m` centred at `xy` (map) touches nothing and lies within the
  /// household bounds.
  bool Free(const Eigen::Vector2d& xy, double radius_m) const;
  /// Every point of segment a-b is Free, checked at most `step_m` apart (closer checks are
  /// skipped where the FCL clearance proves them free).
  bool SegmentFree(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double radius_m,
                   double step_m) const;
  bool PathFree(const std::vector<core::Pose2>& path, double radius_m, double step_m) const;
  /// Distance from the disc at `xy` to the nearest box [m] (<= 0 when touching; -1 outside
  /// the bounds).
  double Clearance(const Eigen::Vector2d& xy, double radius_m) const;
  const core::Rect& bounds() const { return bounds_; }
  int64_t num_checks() const { return checks_; }

 private:
  struct Impl;
  std::unique_ptr<fcl::CollisionObject<double>>& Robot(double radius_m) const;
  std::unique_ptr<Impl> impl_;
  core::Rect bounds_;
  double height_;
  mutable int64_t checks_ = 0;
};

}  // namespace coco::planner
