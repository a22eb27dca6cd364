#include "coco/core/geometry.h"

#include <Eigen/Geometry>
#include <cmath>

namespace coco::core {

double WrapAngle(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

Eigen::Vector3d Box::ToLocal(const Eigen::Vector3d& p) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector3d d = p - center;
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
}

Eigen::Vector3d Box::ToWorld(const Eigen::Vector3d& l) const {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return center + Eigen::Vector3d(c * l.x() - s * l.y(), s * l.x() + c * l.y(), l.z());
}

bool Box::Contains(const Eigen::Vector3d& p, double margin) const {
  const Eigen::Vector3d l = ToLocal(p);
  return std::abs(l.x()) <= half.x() + margin && std::abs(l.y()) <= half.y() + margin &&
         std::abs(l.z()) <= half.z() + margin;
}

bool Box::FootprintContains(const Eigen::Vector2d& p, double margin) const {
  const Eigen::Vector3d l = ToLocal({p.x(), p.y(), center.z()});
  return std::abs(l.x()) <= half.x() + margin && std::abs(l.y()) <= half.y() + margin;
}

std::array<Eigen::Vector2d, 4> Box::Corners2d() const {
  std::array<Eigen::Vector2d, 4> out;
  const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d w = ToWorld({sx[i] * half.x(), sy[i] * half.y(), 0.0});
    out[i] = w.head<2>();
  }
  return out;
}

double PathLength(const std::vector<Pose2>& path) {
  double len = 0.0;
  for (size_t i = 1; i < path.size(); ++i) len += (path[i].xy() - path[i - 1].xy()).norm();
  return len;
}

}  // namespace coco::core
