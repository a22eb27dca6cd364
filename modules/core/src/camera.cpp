#include "coco/core/camera.h"

#include <algorithm>
#include <cmath>

namespace coco::core {

void CameraConfig::Read(ConfigReader& r) {
  r.Get("hfov_deg", &hfov_deg, Range::Between(1, 179));
  r.Get("vfov_deg", &vfov_deg, Range::Between(1, 179));
  r.Get("min_range_m", &min_range_m, Range::NonNegative());
  r.Get("max_range_m", &max_range_m, Range::Positive());
  if (r.Has("height_m"))
    r.Fail("height_m",
           "replaced by min_height_m and max_height_m (the head rises with the "
           "torso; docs/simulator.md)");
  r.Get("min_height_m", &min_height_m, Range::Positive());
  r.Get("max_height_m", &max_height_m, Range::Positive());
  r.Get("forward_m", &forward_m);
  if (max_range_m <= min_range_m) r.Fail("max_range_m", "must exceed min_range_m");
  if (max_height_m < min_height_m) r.Fail("max_height_m", "must be at least min_height_m");
}

void RobotConfig::Read(ConfigReader& r) {
  r.Get("base_radius_m", &base_radius_m, Range::Positive());
  r.Get("reach_m", &reach_m, Range::Positive());
  r.Get("min_reach_m", &min_reach_m, Range::NonNegative());
  r.Get("pan_min_rad", &pan_min_rad);
  r.Get("pan_max_rad", &pan_max_rad);
  r.Get("tilt_min_rad", &tilt_min_rad);
  r.Get("tilt_max_rad", &tilt_max_rad);
  r.Get("arm_max_height_m", &arm_max_height_m, Range::Positive());
  r.Get("drive_over_height_m", &drive_over_height_m, Range::Between(0.0, 0.2));
}

Eigen::Vector3d CameraPose::Forward() const {
  return {std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch)};
}

CameraPose CameraFromRobot(const CameraConfig& cam, const Pose2& base, double pan, double tilt,
                           double height_m) {
  CameraPose p;
  p.position = {base.x + cam.forward_m * std::cos(base.yaw),
                base.y + cam.forward_m * std::sin(base.yaw), height_m};
  p.yaw = WrapAngle(base.yaw + pan);
  p.pitch = tilt;
  return p;
}

double ClampHeight(const CameraConfig& cam, double height_m) {
  return std::min(cam.max_height_m, std::max(cam.min_height_m, height_m));
}

void AimHead(const CameraConfig& cam, const Pose2& base, double height_m,
             const Eigen::Vector3d& target, double* pan, double* tilt) {
  const CameraPose c = CameraFromRobot(cam, base, 0.0, 0.0, height_m);
  const Eigen::Vector3d d = target - c.position;
  *pan = WrapAngle(std::atan2(d.y(), d.x()) - base.yaw);
  *tilt = std::atan2(d.z(), d.head<2>().norm());
}

bool InFrustum(const CameraConfig& cam, const CameraPose& pose, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - pose.position;
  // Camera frame: x forward, y left, z up.
  const double cy = std::cos(pose.yaw), sy = std::sin(pose.yaw);
  const double cp = std::cos(pose.pitch), sp = std::sin(pose.pitch);
  const double xh = cy * d.x() + sy * d.y();  // along heading, horizontal
  const double yl = -sy * d.x() + cy * d.y();
  const double x = cp * xh + sp * d.z();
  const double z = -sp * xh + cp * d.z();
  if (x <= 0.0) return false;
  const double range = d.norm();
  if (range < cam.min_range_m || range > cam.max_range_m) return false;
  const double th = std::tan(0.5 * cam.hfov_deg * kPi / 180.0);
  const double tv = std::tan(0.5 * cam.vfov_deg * kPi / 180.0);
  return std::abs(yl) <= th * x && std::abs(z) <= tv * x;
}

void FrustumVisibility::Visible(const CameraPose& pose, const std::vector<Eigen::Vector3d>& points,
                                std::vector<uint8_t>* mask) const {
  mask->resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) (*mask)[i] = InFrustum(cam_, pose, points[i]) ? 1 : 0;
}

}  // namespace coco::core
