#include "fake_hsr.h"

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <spdlog/spdlog.h>
#include <std_msgs/Int32.h>
#include <tf2_ros/transform_broadcaster.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include "coco/core/util.h"
#include "coco/ros1_bridge/ros_codec.h"
#include "coco/simulator/simulator.h"

namespace coco::ros1_bridge {

void FakeHsrConfig::Read(core::ConfigReader& r) {
  r.Get("base_speed_mps", &base_speed_mps, core::Range::NonNegative());
  r.Get("base_yaw_rate_radps", &base_yaw_rate_radps, core::Range::Positive());
  r.Get("publish_period_s", &publish_period_s, core::Range::Between(0.001, 1.0));
  r.Get("detection_period_s", &detection_period_s, core::Range::Positive());
  r.Get("camera_frame", &camera_frame);
  if (camera_frame.empty()) r.Fail("camera_frame", "must not be empty");
  r.Get("confidence", &confidence, core::Range::Unit());
  r.Get("noise_m", &noise_m, core::Range::NonNegative());
  r.Get("seed", &seed, core::Range::NonNegative());
  r.Get("held_hand_position", &held_hand_position);
  r.Get("miss_grasps", &miss_grasps, core::Range::NonNegative());
}

using MoveBaseServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

struct FakeHsr::Impl {
  FakeHsrOptions o;
  ros::NodeHandle nh;
  MoveBaseServer server;
  ros::Publisher joints_pub, pose_pub, detections_pub;
  ros::Subscriber head_sub, arm_sub, gripper_sub, miss_sub;
  tf2_ros::TransformBroadcaster tf;
  sim::Simulator sim;  // the true household + Bullet ground-truth visibility
  core::Rng rng;

  core::Pose2 base;
  double pan = 0.0, tilt = 0.0;
  // Head motion: linear from (pan0, tilt0) at t0 to the target at t1 (wall seconds).
  double pan0 = 0.0, tilt0 = 0.0, pan1 = 0.0, tilt1 = 0.0, head_t0 = 0.0, head_t1 = 0.0;
  std::map<std::string, double> joints;  // arm + gripper joints, jump to their commands
  bool goal_active = false;
  core::Pose2 goal;
  double last_step_s = 0.0, next_detection_s = 0.0;
  int64_t misses_left = 0;  // the next closes of the gripper that hold nothing
  int64_t grasps = 0;       // closes of the gripper so far

  explicit Impl(FakeHsrOptions opts)
      : o(std::move(opts)),
        server(nh, o.hsr.navigation.action, false),
        sim(o.truth, o.sim, o.camera, o.robot, static_cast<uint64_t>(o.fake.seed)),
        rng(core::DeriveSeed(static_cast<uint64_t>(o.fake.seed), "fake_hsr")) {
    base = o.truth.robot_start;
    for (const auto& j : o.hsr.arm.joints) joints[j] = 0.0;
    joints[o.hsr.gripper.joint] = o.hsr.gripper.closed_position;
    const HsrConfig& c = o.hsr;
    joints_pub = nh.advertise<sensor_msgs::JointState>(c.frames.joint_states_topic, 10);
    pose_pub = nh.advertise<geometry_msgs::PoseStamped>(c.frames.pose_topic, 10);
    detections_pub = nh.advertise<coco_ros_msgs::DetectionArray>(c.perception.topic, 10);
    // roscpp's subscribe(topic, q, lambda) is ambiguous: pass boost::function.
    using Traj = trajectory_msgs::JointTrajectory;
    using TrajCb = boost::function<void(const Traj::ConstPtr&)>;
    head_sub = nh.subscribe<Traj>(c.head.topic, 10,
                                  TrajCb([this](const Traj::ConstPtr& m) { OnHead(*m); }));
    arm_sub = nh.subscribe<Traj>(c.arm.topic, 10,
                                 TrajCb([this](const Traj::ConstPtr& m) { OnJoints(*m, "arm"); }));
    gripper_sub = nh.subscribe<Traj>(
        c.gripper.topic, 10, TrajCb([this](const Traj::ConstPtr& m) { OnJoints(*m, "gripper"); }));
    misses_left = o.fake.miss_grasps;
    miss_sub = ros::NodeHandle("~").subscribe<std_msgs::Int32>(
        "miss_grasps", 1,
        boost::function<void(const std_msgs::Int32::ConstPtr&)>(
            [this](const std_msgs::Int32::ConstPtr& m) {
              misses_left = std::max<int64_t>(0, m->data);
              spdlog::info("the next {} grasp(s) will miss", misses_left);
            }));
    server.registerGoalCallback([this] { OnGoal(); });
    server.registerPreemptCallback([this] { OnPreempt(); });
    server.start();
    spdlog::info("fake HSR '{}' at ({:.2f}, {:.2f}, {:.2f}); serving {}; {} true objects",
                 o.truth.name, base.x, base.y, base.yaw, c.navigation.action,
                 o.truth.objects.size());
  }

  void OnGoal() {
    const auto g = server.acceptNewGoal();
    const HsrConfig& c = o.hsr;
    if (g->target_pose.header.frame_id != c.frames.map) {
      spdlog::warn("move_base goal in frame '{}', expected '{}': aborted",
                   g->target_pose.header.frame_id, c.frames.map);
      server.setAborted(move_base_msgs::MoveBaseResult(), "goal frame must be " + c.frames.map);
      goal_active = false;
      return;
    }
    const core::Pose2 p = Pose2FromPose(g->target_pose.pose, "move_base goal");
    std::string what;
    if (o.truth.RoomAt(p.xy()) < 0) {
      spdlog::info("move_base goal ({:.2f}, {:.2f}) outside every room: aborted", p.x, p.y);
      server.setAborted(move_base_msgs::MoveBaseResult(), "goal outside the map");
      goal_active = false;
      return;
    }
    if (sim.BaseCollides(p, &what)) {
      spdlog::info("move_base goal ({:.2f}, {:.2f}) in collision with {}: aborted", p.x, p.y, what);
      server.setAborted(move_base_msgs::MoveBaseResult(), "goal in collision with " + what);
      goal_active = false;
      return;
    }
    goal = p;
    goal_active = true;
    spdlog::info("move_base goal accepted: ({:.2f}, {:.2f}, {:.2f})", p.x, p.y, p.yaw);
  }

  void OnPreempt() {
    if (server.isActive()) {
      spdlog::info("move_base goal preempted (cancel or new goal) at ({:.2f}, {:.2f})", base.x,
                   base.y);
      server.setPreempted();
    }
    goal_active = false;
  }

  void OnHead(const trajectory_msgs::JointTrajectory& m) {
    if (m.points.empty()) return;
    const auto& pt = m.points.back();
    double p1 = pan, t1 = tilt;
    for (size_t i = 0; i < m.joint_names.size() && i < pt.positions.size(); ++i) {
      if (m.joint_names[i] == o.hsr.head.pan_joint) p1 = pt.positions[i];
      if (m.joint_names[i] == o.hsr.head.tilt_joint) t1 = pt.positions[i];
    }
    p1 = std::clamp(p1, o.robot.pan_min_rad, o.robot.pan_max_rad);
    t1 = std::clamp(t1, o.robot.tilt_min_rad, o.robot.tilt_max_rad);
    const double now = core::MonotonicSeconds();
    pan0 = pan;
    tilt0 = tilt;
    pan1 = p1;
    tilt1 = t1;
    head_t0 = now;
    head_t1 = now + std::max(0.0, pt.time_from_start.toSec());
    spdlog::info("head command pan={:.3f} tilt={:.3f} in {:.2f} s", p1, t1, head_t1 - head_t0);
  }

  void OnJoints(const trajectory_msgs::JointTrajectory& m, const char* what) {
    if (m.points.empty()) return;
    const auto& pt = m.points.back();
    std::string text;
    const GripperConfig& g = o.hsr.gripper;
    for (size_t i = 0; i < m.joint_names.size() && i < pt.positions.size(); ++i) {
      double pos = pt.positions[i];
      text += " " + m.joint_names[i] + "=" + std::to_string(pos);
      if (m.joint_names[i] == g.joint) pos = GripperReaches(pos, &text);
      joints[m.joint_names[i]] = pos;
    }
    spdlog::info("{} command{}", what, text);
  }

  // Where the hand stops for a commanded position: closing (towards closed_position) stops
  // on the object at held_hand_position, unless this grasp is told to miss.
  double GripperReaches(double commanded, std::string* text) {
    const GripperConfig& g = o.hsr.gripper;
    const double dir = g.closed_position < g.open_position ? -1.0 : 1.0;  // closing direction
    const auto it = joints.find(g.joint);
    const double now_pos = it == joints.end() ? g.open_position : it->second;
    if ((commanded - now_pos) * dir <= 0.0) return commanded;  // opening or not moving
    ++grasps;
    if (misses_left > 0) {
      --misses_left;
      *text += " (grasp " + std::to_string(grasps) + ": missed on purpose, closed on nothing; " +
               std::to_string(misses_left) + " more to miss)";
      return commanded;
    }
    const double held =
        (commanded - o.fake.held_hand_position) * dir > 0.0 ? o.fake.held_hand_position : commanded;
    *text += " (grasp " + std::to_string(grasps) + ": stops on the object at " +
             std::to_string(held) + ")";
    return held;
  }

  void Step() {
    const double now = core::MonotonicSeconds();
    const double dt = last_step_s > 0 ? now - last_step_s : 0.0;
    last_step_s = now;
    // Base: straight line, yaw turned at the same time.
    if (goal_active) {
      const Eigen::Vector2d d = goal.xy() - base.xy();
      const double dyaw = core::WrapAngle(goal.yaw - base.yaw);
      const double sp = o.fake.base_speed_mps;
      if (sp <= 0.0) {
        base = goal;
      } else {
        const double step = sp * dt;
        if (d.norm() <= step) {
          base.x = goal.x;
          base.y = goal.y;
        } else {
          base.x += d.x() / d.norm() * step;
          base.y += d.y() / d.norm() * step;
        }
        const double turn = o.fake.base_yaw_rate_radps * dt;
        base.yaw = std::abs(dyaw) <= turn ? goal.yaw
                                          : core::WrapAngle(base.yaw + std::copysign(turn, dyaw));
      }
      const bool there = (goal.xy() - base.xy()).norm() < 1e-9 &&
                         std::abs(core::WrapAngle(goal.yaw - base.yaw)) < 1e-9;
      if (there) {
        goal_active = false;
        server.setSucceeded(move_base_msgs::MoveBaseResult(), "reached");
        spdlog::info("move_base goal reached");
      }
    }
    // Head: linear interpolation over the commanded time.
    if (now >= head_t1) {
      pan = pan1;
      tilt = tilt1;
    } else {
      const double s = (now - head_t0) / std::max(1e-9, head_t1 - head_t0);
      pan = pan0 + s * (pan1 - pan0);
      tilt = tilt0 + s * (tilt1 - tilt0);
    }
    Publish(now);
  }

  // The camera rises with the torso: height from the lift joint (jumps to its command).
  double HeadHeight() const {
    const auto it = joints.find(o.hsr.head.lift_joint);
    return o.camera.min_height_m +
           o.hsr.head.height_per_lift * (it == joints.end() ? 0.0 : it->second);
  }

  void Publish(double now) {
    const HsrConfig& c = o.hsr;
    const ros::Time stamp = ros::Time::now();
    sensor_msgs::JointState js;
    js.header.stamp = stamp;
    js.name = {c.head.pan_joint, c.head.tilt_joint};
    js.position = {pan, tilt};
    for (const auto& [name, pos] : joints) {
      js.name.push_back(name);
      js.position.push_back(pos);
    }
    joints_pub.publish(js);
    pose_pub.publish(PoseStampedFromPose2(base, c.frames.map, stamp));
    // tf: map -> base_footprint -> camera optical frame (the HSR's chain is longer; the
    // composition is what matters to the bridge).
    const core::CameraPose cam = core::CameraFromRobot(o.camera, base, pan, tilt, HeadHeight());
    Eigen::Isometry3d map_base = Eigen::Isometry3d::Identity();
    map_base.translation() = Eigen::Vector3d(base.x, base.y, 0.0);
    map_base.linear() = Eigen::AngleAxisd(base.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Isometry3d map_cam = OpticalFrameInMap(cam);
    geometry_msgs::TransformStamped t1, t2;
    t1.header.stamp = t2.header.stamp = stamp;
    t1.header.frame_id = c.frames.map;
    t1.child_frame_id = c.frames.base;
    t1.transform = FromIsometry(map_base);
    t2.header.frame_id = c.frames.base;
    t2.child_frame_id = o.fake.camera_frame;
    t2.transform = FromIsometry(map_base.inverse() * map_cam);
    tf.sendTransform(std::vector<geometry_msgs::TransformStamped>{t1, t2});

    if (now < next_detection_s) return;
    next_detection_s = now + o.fake.detection_period_s;
    core::RobotState s = sim.state();
    s.base = base;
    s.head_pan = pan;
    s.head_tilt = tilt;
    s.head_height_m = HeadHeight();
    sim.set_state(s);
    coco_ros_msgs::DetectionArray arr;
    arr.header.stamp = stamp;
    arr.header.frame_id = o.fake.camera_frame;
    std::normal_distribution<double> noise(0.0, o.fake.noise_m);
    for (const auto& obj : sim.truth().objects) {
      if (sim.ObjectVisibleFraction(obj.name) < o.sim.detect_min_visible_fraction) continue;
      Eigen::Vector3d p = obj.position;
      if (o.fake.noise_m > 0) p += Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      arr.detections.push_back(DetectionInFrame(obj.cls.empty() ? obj.name : obj.cls, obj.name,
                                                o.fake.confidence, p, map_cam, o.fake.camera_frame,
                                                stamp));
    }
    detections_pub.publish(arr);
  }
};

FakeHsr::FakeHsr(FakeHsrOptions opts) : impl_(std::make_unique<Impl>(std::move(opts))) {}
FakeHsr::~FakeHsr() = default;

void FakeHsr::Run() {
  ros::WallRate rate(1.0 / impl_->o.fake.publish_period_s);
  while (ros::ok()) {
    ros::spinOnce();
    impl_->Step();
    rate.sleep();
  }
}

}  // namespace coco::ros1_bridge
