#include "coco/visibility/bullet_visibility.h"

#include <gtest/gtest.h>

#include <cmath>

namespace coco::visibility {
namespace {

using core::Box;
using core::CameraConfig;
using core::CameraFromRobot;
using core::Household;
using core::Pose2;

// One room, a table at x = 2 (top at 0.75 m), the robot at the origin facing +x.
Household TableScene() {
  Household h;
  h.name = "scene";
  core::Room r;
  r.name = "room";
  r.type = "room";
  r.bounds.min = {-1, -3};
  r.bounds.max = {5, 3};
  h.rooms.push_back(r);
  core::Surface s;
  s.name = "table";
  s.type = "table";
  s.room = "room";
  s.box.name = "table";
  s.box.center = {2.0, 0.0, 0.375};
  s.box.half = {0.6, 0.4, 0.375};
  h.surfaces.push_back(s);
  return h;
}

Box MakeBox(const std::string& name, Eigen::Vector3d c, Eigen::Vector3d half) {
  Box b;
  b.name = name;
  b.center = c;
  b.half = half;
  return b;
}

bool VisibleOne(const BulletVisibility& v, const core::CameraPose& pose, const Eigen::Vector3d& p) {
  std::vector<uint8_t> mask;
  v.Visible(pose, {p}, &mask);
  return mask.at(0) == 1;
}

TEST(BulletVisibility, PointOnSurfaceTopIsVisible) {
  const CameraConfig cam;
  BulletVisibility v(TableScene(), cam);
  const Eigen::Vector3d p(2.2, 0.1, 0.75);  // exactly on the table top
  double pan, tilt;
  AimHead(cam, {0, 0, 0}, 1.1, p, &pan, &tilt);
  EXPECT_TRUE(VisibleOne(v, CameraFromRobot(cam, {0, 0, 0}, pan, tilt, 1.1), p));
}

TEST(BulletVisibility, PointBehindABoxIsOccluded) {
  const CameraConfig cam;
  Household h = TableScene();
  // A 20 cm tall box at the table's near edge, between the camera and the point.
  h.obstacles.push_back(MakeBox("box", {1.6, 0.0, 0.85}, {0.03, 0.2, 0.1}));
  BulletVisibility v(h, cam);
  const Eigen::Vector3d behind(1.8, 0.0, 0.76);
  const Eigen::Vector3d beside(1.8, 0.35, 0.76);
  double pan, tilt;
  AimHead(cam, {0, 0, 0}, 1.1, behind, &pan, &tilt);
  const core::CameraPose pose = CameraFromRobot(cam, {0, 0, 0}, pan, tilt, 1.1);
  ASSERT_TRUE(core::InFrustum(cam, pose, behind));
  EXPECT_FALSE(VisibleOne(v, pose, behind));
  EXPECT_TRUE(VisibleOne(v, pose, beside));
  EXPECT_EQ(v.last_stats().in_frustum, 1);
  // Without the box the same point is visible: the box, not the table, hid it.
  BulletVisibility clear(TableScene(), cam);
  EXPECT_TRUE(VisibleOne(clear, pose, behind));
}

TEST(BulletVisibility, DynamicOccludersReplaceEachOther) {
  const CameraConfig cam;
  BulletVisibility v(TableScene(), cam);
  const Eigen::Vector3d p(1.8, 0.0, 0.76);
  double pan, tilt;
  AimHead(cam, {0, 0, 0}, 1.1, p, &pan, &tilt);
  const core::CameraPose pose = CameraFromRobot(cam, {0, 0, 0}, pan, tilt, 1.1);
  EXPECT_TRUE(VisibleOne(v, pose, p));
  v.SetDynamicOccluders({MakeBox("cereal", {1.6, 0.0, 0.9}, {0.04, 0.1, 0.15})});
  EXPECT_EQ(v.num_dynamic(), 1);
  EXPECT_FALSE(VisibleOne(v, pose, p));
  v.SetDynamicOccluders({MakeBox("elsewhere", {1.6, 2.0, 0.9}, {0.04, 0.1, 0.15})});
  EXPECT_EQ(v.num_dynamic(), 1);
  EXPECT_TRUE(VisibleOne(v, pose, p));
  v.SetDynamicOccluders({});
  EXPECT_EQ(v.num_dynamic(), 0);
}

TEST(BulletVisibility, OutsideFieldOfViewIsNotVisible) {
  const CameraConfig cam;
  BulletVisibility v(TableScene(), cam);
  const core::CameraPose pose = CameraFromRobot(cam, {0, 0, 0}, 0.0, 0.0, 1.1);
  // 40 deg to the left at 2 m, camera height: hfov/2 = 29 deg.
  const double a = 40.0 * core::kPi / 180.0;
  EXPECT_FALSE(VisibleOne(v, pose, {2 * std::cos(a), 2 * std::sin(a), 1.1}));
  EXPECT_EQ(v.last_stats().in_frustum, 0);
  // Behind the camera.
  EXPECT_FALSE(VisibleOne(v, pose, {-2.0, 0.0, 1.1}));
}

TEST(BulletVisibility, BeyondMaxRangeIsNotVisible) {
  const CameraConfig cam;  // max range 3.5 m
  Household h = TableScene();
  h.surfaces.clear();
  BulletVisibility v(h, cam);
  const core::CameraPose pose = CameraFromRobot(cam, {0, 0, 0}, 0.0, 0.0, 1.1);
  const Eigen::Vector3d c = pose.position;
  EXPECT_TRUE(VisibleOne(v, pose, c + Eigen::Vector3d(3.4, 0, 0)));
  EXPECT_FALSE(VisibleOne(v, pose, c + Eigen::Vector3d(3.6, 0, 0)));
  EXPECT_FALSE(VisibleOne(v, pose, c + Eigen::Vector3d(0.7, 0, 0)));  // nearer than 0.8 m
}

TEST(BulletVisibility, HeadPanChangesWhatIsVisible) {
  const CameraConfig cam;
  Household h = TableScene();
  BulletVisibility v(h, cam);
  const Pose2 base{2.0, -2.0, 0.0};  // beside the table, facing +x
  const Eigen::Vector3d on_table(2.0, 0.0, 0.75);
  double pan, tilt;
  AimHead(cam, base, 1.1, on_table, &pan, &tilt);
  EXPECT_NEAR(pan, core::kPi / 2, 0.05);
  EXPECT_FALSE(VisibleOne(v, CameraFromRobot(cam, base, 0.0, tilt, 1.1), on_table));
  EXPECT_TRUE(VisibleOne(v, CameraFromRobot(cam, base, pan, tilt, 1.1), on_table));
}

TEST(BulletVisibility, WallHidesTheNextRoom) {
  const CameraConfig cam;
  Household h = TableScene();
  Box wall = MakeBox("wall", {1.0, 0.0, 1.0}, {0.05, 2.0, 1.0});
  h.walls.push_back(wall);
  BulletVisibility v(h, cam);
  const Eigen::Vector3d p(2.0, 0.0, 0.75);
  double pan, tilt;
  AimHead(cam, {0, 0, 0}, 1.1, p, &pan, &tilt);
  EXPECT_FALSE(VisibleOne(v, CameraFromRobot(cam, {0, 0, 0}, pan, tilt, 1.1), p));
}

TEST(BulletVisibility, VisibleFractionIgnoresTheObjectItself) {
  const CameraConfig cam;
  Household h = TableScene();
  core::ObjectPlacement apple;
  apple.name = "apple";
  apple.cls = "apple";
  apple.surface = "table";
  apple.position = {2.0, 0.0, 0.79};
  h.object_classes = {"apple"};
  h.objects.push_back(apple);
  BulletVisibility v(h, cam, {true, 0.01});
  double pan, tilt;
  AimHead(cam, {0, 0, 0}, 1.1, apple.position, &pan, &tilt);
  const core::CameraPose pose = CameraFromRobot(cam, {0, 0, 0}, pan, tilt, 1.1);
  const Box box = ObjectBox(apple);
  const double self_ignored = v.VisibleFraction(pose, box, "apple");
  const double self_hit = v.VisibleFraction(pose, box, "");
  // Ignoring itself, the far-side corners are still visible through the object; only the
  // far bottom corners/face can be hidden by nothing else, so most points are visible.
  EXPECT_GT(self_ignored, 0.9);
  EXPECT_LT(self_hit, self_ignored);
  EXPECT_EQ(BoxSamplePoints(box).size(), 15u);
}

}  // namespace
}  // namespace coco::visibility
