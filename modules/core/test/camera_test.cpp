#include "coco/core/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace coco::core {
namespace {

TEST(Camera, FrustumAndRange) {
  CameraConfig cam;
  const Pose2 base{0, 0, 0};
  const CameraPose pose = CameraFromRobot(cam, base, 0.0, 0.0, 1.1);
  EXPECT_TRUE(InFrustum(cam, pose, {2.0, 0.0, 1.1}));
  EXPECT_FALSE(InFrustum(cam, pose, {-2.0, 0.0, 1.1}));  // behind
  EXPECT_FALSE(InFrustum(cam, pose, {5.0, 0.0, 1.1}));   // beyond max range
  EXPECT_FALSE(InFrustum(cam, pose, {0.5, 0.0, 1.1}));   // nearer than min range
  // 58 deg hfov: 25 deg off-axis is in, 35 deg is out.
  const double in = 25.0 * kPi / 180, out = 35.0 * kPi / 180;
  EXPECT_TRUE(InFrustum(cam, pose, {2 * std::cos(in), 2 * std::sin(in), 1.1}));
  EXPECT_FALSE(InFrustum(cam, pose, {2 * std::cos(out), 2 * std::sin(out), 1.1}));
}

TEST(Camera, PanTurnsTheView) {
  CameraConfig cam;
  const Pose2 base{0, 0, 0};
  const Eigen::Vector3d left(0.0, 2.0, 1.1);
  EXPECT_FALSE(InFrustum(cam, CameraFromRobot(cam, base, 0.0, 0.0, 1.1), left));
  EXPECT_TRUE(InFrustum(cam, CameraFromRobot(cam, base, kPi / 2, 0.0, 1.1), left));
}

TEST(Camera, AimHeadPointsAtTarget) {
  CameraConfig cam;
  const Pose2 base{1, 1, 0.3};
  const Eigen::Vector3d target(2.5, 2.0, 0.75);
  double pan, tilt;
  AimHead(cam, base, 1.1, target, &pan, &tilt);
  const CameraPose pose = CameraFromRobot(cam, base, pan, tilt, 1.1);
  const Eigen::Vector3d dir = (target - pose.position).normalized();
  EXPECT_NEAR(dir.dot(pose.Forward()), 1.0, 1e-9);
  EXPECT_LT(tilt, 0.0);
}

}  // namespace
}  // namespace coco::core
