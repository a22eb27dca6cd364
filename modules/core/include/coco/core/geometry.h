// Planar-yaw geometry for a 2.5-D household: every box rotates about +z only.
// All positions are in the map frame, metres; angles in radians.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace coco::core {

constexpr double kPi = 3.14159265358979323846;

/// Wraps an angle to (-pi, pi].
double WrapAngle(double a);

/// A planar pose: x [m], y [m], yaw [rad], map frame.
struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double yaw = 0.0;
  Eigen::Vector2d xy() const { return {x, y}; }
};

/// An oriented box (yaw about +z), map frame.
struct Box {
  std::string name;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d half = Eigen::Vector3d::Zero();    ///< half extents along box axes [m]
  double yaw = 0.0;                                  ///< [rad]

  double TopZ() const { return center.z() + half.z(); }
  double BottomZ() const { return center.z() - half.z(); }
  /// Point expressed in the box frame (origin at the centre).
  Eigen::Vector3d ToLocal(const Eigen::Vector3d& p) const;
  Eigen::Vector3d ToWorld(const Eigen::Vector3d& local) const;
  /// Inclusive containment, `margin` [m] grows the box on every side.
  bool Contains(const Eigen::Vector3d& p, double margin = 0.0) const;
  /// Footprint corners, counter-clockwise.
  std::array<Eigen::Vector2d, 4> Corners2d() const;
  /// Whether the 2-D footprint, grown by `margin`, contains (x, y).
  bool FootprintContains(const Eigen::Vector2d& p, double margin = 0.0) const;
};

/// Axis-aligned rectangle in the plane.
struct Rect {
  Eigen::Vector2d min = Eigen::Vector2d::Zero();
  Eigen::Vector2d max = Eigen::Vector2d::Zero();
  bool Contains(const Eigen::Vector2d& p, double margin = 0.0) const {
    return p.x() >= min.x() - margin && p.x() <= max.x() + margin && p.y() >= min.y() - margin &&
           p.y() <= max.y() + margin;
  }
  Eigen::Vector2d Center() const { return 0.5 * (min + max); }
};

/// Length of a polyline of planar poses (xy only) [m].
double PathLength(const std::vector<Pose2>& path);

}  // namespace coco::core
