// The robot's head camera: model, pose from base + head joints, and the frustum test.
// The ray-cast occlusion test lives behind VisibilityModel (implemented with Bullet in
// modules/visibility); everything here is pure geometry.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "coco/core/config.h"
#include "coco/core/geometry.h"

namespace coco::core {

/// HSR-like head RGB-D camera. Defaults: the HSR's Xtion PRO Live (58 x 45 deg,
/// 0.8-3.5 m depth). The head rises with the torso (HSR: arm_lift_joint lifts the torso by
/// half its travel), so the camera height is a robot configuration variable in
/// [min_height_m, max_height_m]: planned with every view, reported in the robot state.
struct CameraConfig {
  double hfov_deg = 58.0;      ///< horizontal field of view [deg]
  double vfov_deg = 45.0;      ///< vertical field of view [deg]
  double min_range_m = 0.8;    ///< nearest measurable depth [m]
  double max_range_m = 3.5;    ///< farthest measurable depth [m]
  double min_height_m = 1.0;   ///< optical centre above the floor, torso down [m]
  double max_height_m = 1.35;  ///< ... torso fully lifted [m]
  double forward_m = 0.05;     ///< optical centre ahead of the base centre [m]
  void Read(ConfigReader& r);
};

/// Robot geometry and joint limits shared by planner, simulator and bridge.
struct RobotConfig {
  double base_radius_m = 0.22;  ///< HSR base footprint radius [m]
  double reach_m = 0.9;         ///< max horizontal grasp/place reach from base centre [m]
  double min_reach_m = 0.25;    ///< min horizontal reach [m]
  double pan_min_rad = -3.84;   ///< head_pan_joint limits [rad]
  double pan_max_rad = 1.75;
  double tilt_min_rad = -1.57;  ///< head_tilt_joint limits [rad]
  double tilt_max_rad = 0.52;
  double arm_max_height_m = 1.35;  ///< highest surface top the gripper reaches [m]
  /// The base drives over boxes whose top is at most this high (carpets, rugs: Housekeep's
  /// carpet is 2 cm) instead of around them [m]; 0 = every box is an obstacle.
  double drive_over_height_m = 0.03;
  void Read(ConfigReader& r);
};

/// Camera optical frame in the map: position and viewing direction (yaw, pitch).
struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m], map
  double yaw = 0.0;                                    ///< [rad] about +z
  double pitch = 0.0;                                  ///< [rad], + = up
  Eigen::Vector3d Forward() const;
};

/// Camera pose for base pose `base`, head joints pan/tilt (tilt < 0 looks down) and camera
/// height `height_m` above the floor (the torso lift; see CameraConfig).
CameraPose CameraFromRobot(const CameraConfig& cam, const Pose2& base, double pan, double tilt,
                           double height_m);

/// Head pan/tilt that points the camera at `target` from base pose `base` with the camera at
/// `height_m` (unclamped).
void AimHead(const CameraConfig& cam, const Pose2& base, double height_m,
             const Eigen::Vector3d& target, double* pan, double* tilt);

/// `height_m` clamped to [cam.min_height_m, cam.max_height_m].
double ClampHeight(const CameraConfig& cam, double height_m);

/// Inside the frustum and depth range (no occlusion test).
bool InFrustum(const CameraConfig& cam, const CameraPose& pose, const Eigen::Vector3d& p);

/// Visibility of points: in the frustum, in range, and not occluded by known geometry.
/// Implementations: modules/visibility (Bullet). The estimator uses it for particles, the
/// simulator for ground truth.
class VisibilityModel {
 public:
  virtual ~VisibilityModel() = default;
  /// mask[i] = 1 iff points[i] is visible from `pose`.
  virtual void Visible(const CameraPose& pose, const std::vector<Eigen::Vector3d>& points,
                       std::vector<uint8_t>* mask) const = 0;
  /// Extra occluders beyond the static layout (e.g. already-detected objects). Replaces the
  /// previous set.
  virtual void SetDynamicOccluders(const std::vector<Box>& boxes) = 0;
};

/// Frustum and range only, no occlusion: for benchmarks that isolate a caller's own cost and
/// for builds without the Bullet visibility library.
class FrustumVisibility : public VisibilityModel {
 public:
  explicit FrustumVisibility(CameraConfig cam) : cam_(cam) {}
  void Visible(const CameraPose& pose, const std::vector<Eigen::Vector3d>& points,
               std::vector<uint8_t>* mask) const override;
  void SetDynamicOccluders(const std::vector<Box>&) override {}

 private:
  CameraConfig cam_;
};

}  // namespace coco::core
