// Message conversions of the ROS 1 bridge, checked against values worked out by hand.
// No ROS master: these are plain functions over message structs.
#include "coco/ros1_bridge/ros_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace coco::ros1_bridge {
namespace {

constexpr double kEps = 1e-9;

geometry_msgs::Quaternion Quat(double x, double y, double z, double w) {
  geometry_msgs::Quaternion q;
  q.x = x;
  q.y = y;
  q.z = z;
  q.w = w;
  return q;
}

core::Household Tiny() {
  core::ConfigReader r = core::ConfigReader::FromString(R"(name: tiny
object_classes: [apple, banana]
rooms:
  - {name: living_room, min: [0, 0], max: [4, 4]}
  - {name: kitchen, min: [4, 0], max: [8, 4]}
surfaces:
  - {name: coffee_table, room: living_room, center: [2, 2], size: [1.0, 0.6, 0.45]}
  - {name: shelf, room: kitchen, center: [6, 2], size: [0.8, 0.4, 1.2]}
)",
                                                        "tiny.yaml");
  return core::ParseLayout(r);
}

TEST(RosCodec, PoseStampedToPose2TakesTheQuaternionYaw) {
  geometry_msgs::Pose p;
  p.position.x = 1.5;
  p.position.y = -2.0;
  p.position.z = 0.3;  // dropped: the base is planar
  // yaw 0.5 rad: (z, w) = (sin 0.25, cos 0.25).
  p.orientation = Quat(0, 0, 0.24740395925452294, 0.96891242171064473);
  const core::Pose2 q = Pose2FromPose(p);
  EXPECT_NEAR(q.x, 1.5, kEps);
  EXPECT_NEAR(q.y, -2.0, kEps);
  EXPECT_NEAR(q.yaw, 0.5, kEps);
  // An unnormalised quaternion (x2) means the same rotation.
  p.orientation = Quat(0, 0, 2 * 0.7071067811865476, 2 * 0.7071067811865476);
  EXPECT_NEAR(Pose2FromPose(p).yaw, core::kPi / 2, kEps);
}

TEST(RosCodec, ZeroQuaternionIsRejectedNamingThePose) {
  geometry_msgs::Pose p;  // all zero, also w
  try {
    Pose2FromPose(p, "/global_pose");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "/global_pose: orientation quaternion is zero or not finite");
  }
}

TEST(RosCodec, Pose2ToPoseStampedAndBack) {
  const geometry_msgs::PoseStamped ps =
      PoseStampedFromPose2({3.0, 4.0, 3.0}, "map", ros::Time(12, 5));
  EXPECT_EQ(ps.header.frame_id, "map");
  EXPECT_EQ(ps.header.stamp, ros::Time(12, 5));
  EXPECT_NEAR(ps.pose.orientation.z, std::sin(1.5), kEps);  // 0.997495
  EXPECT_NEAR(ps.pose.orientation.w, std::cos(1.5), kEps);  // 0.070737
  EXPECT_EQ(ps.pose.orientation.x, 0.0);
  const core::Pose2 back = Pose2FromPose(ps.pose);
  EXPECT_NEAR(back.x, 3.0, kEps);
  EXPECT_NEAR(back.y, 4.0, kEps);
  EXPECT_NEAR(back.yaw, 3.0, kEps);
}

TEST(RosCodec, HeadTrajectoryHasBothJointsAndTheMoveTime) {
  HeadConfig cfg;
  cfg.move_time_s = 1.5;
  const auto t = HeadTrajectory(cfg, 0.3, -0.6);
  ASSERT_EQ(t.joint_names.size(), 2u);
  EXPECT_EQ(t.joint_names[0], "head_pan_joint");
  EXPECT_EQ(t.joint_names[1], "head_tilt_joint");
  ASSERT_EQ(t.points.size(), 1u);
  EXPECT_EQ(t.points[0].positions, (std::vector<double>{0.3, -0.6}));
  EXPECT_EQ(t.points[0].time_from_start, ros::Duration(1, 500000000));
  EXPECT_EQ(t.header.stamp, ros::Time(0));  // 0 = start now
}

TEST(RosCodec, ArmAndGripperTrajectories) {
  ArmConfig arm;
  const auto t = ArmTrajectory(arm, arm.pick_pose);
  ASSERT_EQ(t.joint_names.size(), 5u);
  EXPECT_EQ(t.joint_names[0], "arm_lift_joint");
  EXPECT_EQ(t.joint_names[4], "wrist_roll_joint");
  EXPECT_EQ(t.points[0].positions, arm.pick_pose);
  EXPECT_EQ(t.points[0].time_from_start, ros::Duration(3.0));
  EXPECT_THROW(ArmTrajectory(arm, {0.1, 0.2}), std::invalid_argument);
  GripperConfig g;
  const auto gt = GripperTrajectory(g, g.open_position);
  EXPECT_EQ(gt.joint_names, std::vector<std::string>{"hand_motor_joint"});
  EXPECT_EQ(gt.points[0].positions, std::vector<double>{1.2});
}

TEST(RosCodec, JointStatesGiveHeadPanTilt) {
  sensor_msgs::JointState js;
  js.name = {"arm_lift_joint", "head_tilt_joint", "wrist_roll_joint", "head_pan_joint"};
  js.position = {0.1, -0.4, 0.0, 1.2};
  HeadConfig cfg;
  double pan = 9, tilt = 9;
  ASSERT_TRUE(HeadFromJointState(js, cfg, &pan, &tilt));
  EXPECT_EQ(pan, 1.2);
  EXPECT_EQ(tilt, -0.4);
  // A joint-state message with only arm joints leaves the head unchanged.
  sensor_msgs::JointState arm_only;
  arm_only.name = {"arm_lift_joint"};
  arm_only.position = {0.2};
  EXPECT_FALSE(HeadFromJointState(arm_only, cfg, &pan, &tilt));
  EXPECT_EQ(pan, 1.2);
  EXPECT_TRUE(HeadReached(1.2, -0.4, 1.23, -0.38, 0.05));
  EXPECT_FALSE(HeadReached(1.2, -0.4, 1.26, -0.4, 0.05));
}

TEST(RosCodec, TheLiftJointGivesTheCameraHeight) {
  sensor_msgs::JointState js;
  js.name = {"head_pan_joint", "arm_lift_joint"};
  js.position = {0.0, 0.5};
  HeadConfig cfg;  // height_per_lift 0.5: the HSR torso rises by half the arm lift
  double h = 0;
  ASSERT_TRUE(HeadHeightFromJointState(js, cfg, 1.0, &h));
  EXPECT_NEAR(h, 1.25, 1e-12);
  EXPECT_NEAR(LiftForHeadHeight(cfg, 1.0, 1.35), 0.7, 1e-12);  // full lift for a 1.35 m camera
  sensor_msgs::JointState head_only;
  head_only.name = {"head_pan_joint"};
  head_only.position = {0.0};
  EXPECT_FALSE(HeadHeightFromJointState(head_only, cfg, 1.0, &h));
  EXPECT_NEAR(h, 1.25, 1e-12);  // unchanged
}

TEST(RosCodec, MoveBaseGoalIsTheFinalWaypointInMap) {
  const std::vector<core::Pose2> path = {{0, 0, 0}, {1, 0, 0}, {2, 1, core::kPi / 2}};
  const auto goals = MoveBaseGoals(path, false, "map");
  ASSERT_EQ(goals.size(), 1u);
  const auto& g = goals[0].target_pose;
  EXPECT_EQ(g.header.frame_id, "map");
  EXPECT_NEAR(g.pose.position.x, 2.0, kEps);
  EXPECT_NEAR(g.pose.position.y, 1.0, kEps);
  EXPECT_NEAR(g.pose.orientation.z, std::sqrt(0.5), kEps);
  EXPECT_NEAR(g.pose.orientation.w, std::sqrt(0.5), kEps);
  // With intermediate waypoints: every waypoint after the start, in order.
  const auto all = MoveBaseGoals(path, true, "map");
  ASSERT_EQ(all.size(), 2u);
  EXPECT_NEAR(all[0].target_pose.pose.position.x, 1.0, kEps);
  EXPECT_NEAR(all[1].target_pose.pose.position.x, 2.0, kEps);
  EXPECT_EQ(MoveBaseGoals({{5, 5, 0}}, true, "map").size(), 1u);
  EXPECT_THROW(MoveBaseGoals({}, false, "map"), std::invalid_argument);
}

TEST(RosCodec, GoalStatesBecomeActionResults) {
  using S = actionlib::SimpleClientGoalState;
  auto r = ActionResultFromGoalState(S(S::SUCCEEDED), 4.25);
  EXPECT_EQ(r.outcome, core::ActionOutcome::kSucceeded);
  EXPECT_EQ(r.duration_s, 4.25);
  EXPECT_EQ(r.reason, "");
  r = ActionResultFromGoalState(S(S::ABORTED, "no path"), 1.0);
  EXPECT_EQ(r.outcome, core::ActionOutcome::kFailed);
  EXPECT_EQ(r.reason, "move_base aborted: no path");
  EXPECT_EQ(ActionResultFromGoalState(S(S::PREEMPTED), 1).outcome, core::ActionOutcome::kPreempted);
  EXPECT_EQ(ActionResultFromGoalState(S(S::RECALLED), 1).outcome, core::ActionOutcome::kPreempted);
  EXPECT_EQ(ActionResultFromGoalState(S(S::REJECTED), 1).outcome, core::ActionOutcome::kRejected);
  EXPECT_EQ(ActionResultFromGoalState(S(S::LOST), 1).outcome, core::ActionOutcome::kFailed);
  EXPECT_EQ(ActionResultFromGoalState(S(S::ACTIVE), 1).outcome, core::ActionOutcome::kRunning);
}

TEST(RosCodec, DetectionIsTransformedIntoTheMap) {
  coco_ros_msgs::Detection d;
  d.class_label = "apple";
  d.confidence = 0.8f;
  d.pose.pose.position.x = 1.0;
  d.pose.pose.orientation.w = 1.0;
  // map <- frame: translate (1, 2, 0.5), yaw +90 deg. (1,0,0) rotates to (0,1,0).
  geometry_msgs::Transform t;
  t.translation.x = 1.0;
  t.translation.y = 2.0;
  t.translation.z = 0.5;
  t.rotation = Quat(0, 0, std::sqrt(0.5), std::sqrt(0.5));
  const core::Detection c = DetectionToCore(d, t);
  EXPECT_EQ(c.object_class, "apple");
  EXPECT_EQ(c.object_id, "apple");  // no instance label: the class
  EXPECT_NEAR(c.confidence, 0.8, 1e-6);
  EXPECT_NEAR(c.position.x(), 1.0, kEps);
  EXPECT_NEAR(c.position.y(), 3.0, kEps);
  EXPECT_NEAR(c.position.z(), 0.5, kEps);
  d.class_label = "";
  EXPECT_THROW(DetectionToCore(d, t), std::invalid_argument);
}

TEST(RosCodec, OpticalFrameLooksAlongTheCamera) {
  // Camera at (2, 1, 1.1) looking along +x, level: optical z = +x, x = -y (right), y = -z.
  core::CameraPose cam;
  cam.position = {2.0, 1.0, 1.1};
  const Eigen::Isometry3d m = OpticalFrameInMap(cam);
  const Eigen::Vector3d p = m * Eigen::Vector3d(0.1, 0.2, 2.0);
  EXPECT_NEAR(p.x(), 4.0, kEps);
  EXPECT_NEAR(p.y(), 0.9, kEps);
  EXPECT_NEAR(p.z(), 0.9, kEps);
  // Yaw 90 deg, pitch -0.5: 2 m along optical z is 2 * (0, cos 0.5, -sin 0.5) from the centre.
  cam.yaw = core::kPi / 2;
  cam.pitch = -0.5;
  const Eigen::Vector3d q = OpticalFrameInMap(cam) * Eigen::Vector3d(0, 0, 2.0);
  EXPECT_NEAR(q.x(), 2.0, kEps);
  EXPECT_NEAR(q.y(), 1.0 + 2 * 0.8775825618903728, kEps);
  EXPECT_NEAR(q.z(), 1.1 - 2 * 0.479425538604203, kEps);
  // The fake HSR's inverse and the bridge's transform round-trip through a ROS Transform.
  const Eigen::Vector3d target(3.0, 2.5, 0.8);
  const auto det = DetectionInFrame("banana", "banana_1", 0.9, target, OpticalFrameInMap(cam),
                                    "head_rgbd_sensor_rgb_frame", ros::Time(7));
  EXPECT_EQ(det.pose.header.frame_id, "head_rgbd_sensor_rgb_frame");
  const core::Detection back = DetectionToCore(det, FromIsometry(OpticalFrameInMap(cam)));
  EXPECT_EQ(back.object_id, "banana_1");
  EXPECT_NEAR((back.position - target).norm(), 0.0, 1e-9);
}

TEST(RosCodec, DetectionFrameFallsBackToTheHeader) {
  coco_ros_msgs::DetectionArray a;
  a.header.frame_id = "cam";
  coco_ros_msgs::Detection d;
  EXPECT_EQ(DetectionFrame(d, a), "cam");
  d.pose.header.frame_id = "other";
  EXPECT_EQ(DetectionFrame(d, a), "other");
}

core::Detection Det(const std::string& cls, double conf, Eigen::Vector3d p) {
  core::Detection d;
  d.object_class = cls;
  d.object_id = cls;
  d.confidence = conf;
  d.position = p;
  return d;
}

TEST(RosCodec, RepeatedDetectionsDuringTheDwellMerge) {
  const auto out = MergeDetections({Det("apple", 0.5, {1, 1, 1}), Det("apple", 0.9, {1.1, 1, 1}),
                                    Det("banana", 0.6, {1, 1, 1}), Det("apple", 0.7, {3, 3, 3})},
                                   0.15);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].object_class, "apple");
  EXPECT_NEAR(out[0].position.x(), 1.05, kEps);  // mean of 1.0 and 1.1
  EXPECT_NEAR(out[0].confidence, 0.9, kEps);     // max
  EXPECT_EQ(out[1].object_class, "banana");
  EXPECT_NEAR(out[2].position.x(), 3.0, kEps);
}

TEST(RosCodec, SurfaceUnderADetection) {
  const core::Household h = Tiny();
  // coffee_table: footprint [1.5,2.5] x [1.7,2.3], top 0.45; shelf top 1.2.
  EXPECT_EQ(SurfaceUnder(h, {2.3, 2.1, 0.5}, 0.1, 0.4), "coffee_table");
  EXPECT_EQ(SurfaceUnder(h, {2.55, 2.1, 0.5}, 0.1, 0.4), "coffee_table");  // within margin
  EXPECT_EQ(SurfaceUnder(h, {2.3, 2.1, 1.0}, 0.1, 0.4), "");               // 0.55 m above the top
  EXPECT_EQ(SurfaceUnder(h, {6.0, 2.0, 1.25}, 0.1, 0.4), "shelf");
  EXPECT_EQ(SurfaceUnder(h, {5.0, 3.0, 0.5}, 0.1, 0.4), "");
}

TEST(RosCodec, ObservationUsesTheMeasuredHeadAndFiltersWeakDetections) {
  core::RobotState robot;
  robot.base = {1.0, 2.0, core::kPi / 2};
  robot.head_pan = 0.3;
  robot.head_tilt = -0.4;
  robot.head_height_m = 1.25;  // torso half lifted (from arm_lift_joint)
  core::CameraConfig cam;      // forward 0.05 m
  PerceptionConfig cfg;        // min_confidence 0.3
  const core::Observation o = MakeObservation(
      42, robot, cam, "coffee_table",
      {Det("apple", 0.95, {2.2, 2.0, 0.5}), Det("banana", 0.1, {2.0, 2.0, 0.5})}, Tiny(), cfg);
  EXPECT_EQ(o.command_id, 42);
  EXPECT_EQ(o.looked_at_surface, "coffee_table");
  // Camera: base + 0.05 m along yaw 90 deg, at the measured 1.25 m; yaw = base yaw + pan;
  // pitch = tilt.
  EXPECT_NEAR(o.camera.position.x(), 1.0, kEps);
  EXPECT_NEAR(o.camera.position.y(), 2.05, kEps);
  EXPECT_NEAR(o.camera.position.z(), 1.25, kEps);
  EXPECT_NEAR(o.camera.yaw, core::kPi / 2 + 0.3, kEps);
  EXPECT_NEAR(o.camera.pitch, -0.4, kEps);
  ASSERT_EQ(o.detections.size(), 1u);
  EXPECT_EQ(o.detections[0].object_class, "apple");
  EXPECT_EQ(o.detections[0].surface, "coffee_table");
}

}  // namespace
}  // namespace coco::ros1_bridge
