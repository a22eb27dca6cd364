#include "bridge.h"

#include <ros/ros.h>
#include <spdlog/spdlog.h>

#include <utility>

#include "coco/core/util.h"
#include "coco/ros1_bridge/ros_codec.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "hsr_actions.h"
#include "master_watchdog.h"
#include "ros_side.h"

namespace coco::ros1_bridge {

Bridge::Bridge(BridgeOptions opts, transport::Bus* bus, transport::Loop* loop,
               transport::Heartbeat* heartbeat)
    : opts_(std::move(opts)),
      bus_(bus),
      watchdog_(std::make_unique<MasterWatchdog>(opts_.hsr.bridge.master_retry_s, heartbeat)),
      measured_(std::make_unique<MeasuredState>()),
      server_(bus, this, opts_.camera),
      actions_(std::make_unique<HsrActions>(&opts_, &server_, measured_.get())) {
  opts_.known = opts_.known.KnownLayout();
  measured_->state.head_height_m = opts_.camera.min_height_m;  // until joint_states says otherwise
  measured_->arm_joints = opts_.hsr.arm.carry_pose;
  loop->AddTimer(opts_.hsr.bridge.spin_period_s, [this] { Tick(); });
  loop->AddTimer(opts_.hsr.bridge.state_period_s, [this] { PublishState(); });
  loop->AddTimer(opts_.hsr.bridge.world_period_s, [this] { PublishWorld(); });
  PublishWorld();
}

Bridge::~Bridge() { Shutdown(); }

void Bridge::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  actions_->Cancel(core::ActionOutcome::kPreempted, "bridge shutting down");
  if (ros_) {
    // Let the cancel message leave before the connections close.
    ros::spinOnce();
    ros::WallDuration(0.3).sleep();
    actions_->set_ros(nullptr);
    ros_.reset();
  }
  ros::shutdown();
}

// ---- ROS connection ---------------------------------------------------------------------

void Bridge::Connect() {
  const HsrConfig& c = opts_.hsr;
  ros_ = std::make_unique<RosSide>(&opts_.hsr);
  actions_->set_ros(ros_.get());
  RosSide& r = *ros_;
  r.head_pub = r.nh.advertise<trajectory_msgs::JointTrajectory>(c.head.topic, 1);
  r.arm_pub = r.nh.advertise<trajectory_msgs::JointTrajectory>(c.arm.topic, 1);
  r.gripper_pub = r.nh.advertise<trajectory_msgs::JointTrajectory>(c.gripper.topic, 1);
  // roscpp's subscribe(topic, q, lambda) is ambiguous: pass boost::function.
  if (c.frames.pose_source == "global_pose") {
    r.pose_sub = r.nh.subscribe<geometry_msgs::PoseStamped>(
        c.frames.pose_topic, 1,
        boost::function<void(const geometry_msgs::PoseStamped::ConstPtr&)>(
            [this](const geometry_msgs::PoseStamped::ConstPtr& m) {
              const HsrConfig& cc = opts_.hsr;
              if (!m->header.frame_id.empty() && m->header.frame_id != cc.frames.map &&
                  !ros_->warned_pose_frame) {
                ros_->warned_pose_frame = true;
                spdlog::warn("{} is in frame '{}', expected '{}' (frames.map): using it as is",
                             cc.frames.pose_topic, m->header.frame_id, cc.frames.map);
              }
              try {
                measured_->state.base = Pose2FromPose(m->pose, cc.frames.pose_topic);
                measured_->pose_valid = true;
              } catch (const std::exception& e) {
                spdlog::warn("ignoring message: {}", e.what());
              }
            }));
  }
  r.joints_sub = r.nh.subscribe<sensor_msgs::JointState>(
      c.frames.joint_states_topic, 10,
      boost::function<void(const sensor_msgs::JointState::ConstPtr&)>(
          [this](const sensor_msgs::JointState::ConstPtr& m) {
            MeasuredState& s = *measured_;
            if (HeadFromJointState(*m, opts_.hsr.head, &s.state.head_pan, &s.state.head_tilt)) {
              s.head_valid = true;
            }
            if (HeadHeightFromJointState(*m, opts_.hsr.head, opts_.camera.min_height_m,
                                         &s.state.head_height_m)) {
              s.lift_valid = true;
            }
            for (size_t j = 0; j < opts_.hsr.arm.joints.size(); ++j)
              JointPosition(*m, opts_.hsr.arm.joints[j], &s.arm_joints[j]);
            if (JointPosition(*m, opts_.hsr.gripper.joint, &s.hand_position))
              s.hand_received_s = core::MonotonicSeconds();
          }));
  r.detections_sub = r.nh.subscribe<coco_ros_msgs::DetectionArray>(
      c.perception.topic, 20,
      boost::function<void(const coco_ros_msgs::DetectionArray::ConstPtr&)>(
          [this](const coco_ros_msgs::DetectionArray::ConstPtr& m) {
            // Only a detect's dwell window uses detections; everything else is dropped here.
            if (actions_->dwell_window()) ros_->detections.Push(m);
          }));
  // spin_thread=false: its callbacks run in our ros::spinOnce().
  r.move_base = std::make_unique<MoveBaseClient>(r.nh, c.navigation.action, false);
  r.tf_listener = std::make_unique<tf2_ros::TransformListener>(r.tf_buffer, r.nh, false);
  spdlog::info(
      "ROS: move_base '{}', head '{}', arm '{}', gripper '{}', pose {} '{}', joints '{}', "
      "detections '{}'",
      c.navigation.action, c.head.topic, c.arm.topic, c.gripper.topic, c.frames.pose_source,
      c.frames.pose_source == "tf" ? c.frames.map + "->" + c.frames.base : c.frames.pose_topic,
      c.frames.joint_states_topic, c.perception.topic);
}

void Bridge::Disconnect() {
  actions_->Finish(core::ActionOutcome::kFailed, "ROS master restarted during the action");
  actions_->set_ros(nullptr);
  ros_.reset();
  ros::shutdown();
  measured_->pose_valid = measured_->head_valid = false;
}

// ---- periodic work ----------------------------------------------------------------------

void Bridge::Tick() {
  if (shut_down_) return;
  watchdog_->Check(
      ros_ != nullptr, [this] { Disconnect(); }, [this] { Connect(); });
  if (!ros_) return;
  ros::spinOnce();
  ros_->detections.Process(ros_->tf_buffer, actions_->dwell_window());
  actions_->Advance();
}

void Bridge::PublishState() {
  if (!ros_) return;
  const HsrConfig& c = opts_.hsr;
  if (c.frames.pose_source == "tf") {
    if (ros_->tf_buffer.canTransform(c.frames.map, c.frames.base, ros::Time(0))) {
      try {
        const auto t = ros_->tf_buffer.lookupTransform(c.frames.map, c.frames.base, ros::Time(0));
        measured_->state.base = Pose2FromTransform(t.transform);
        measured_->pose_valid = true;
      } catch (const std::exception& e) {
        spdlog::warn("tf {} -> {}: {}", c.frames.map, c.frames.base, e.what());
      }
    }
  }
  // No pose yet: publishing a made-up one would mislead the estimator and planner.
  if (!measured_->pose_valid) return;
  bus_->Publish(transport::kRobotState,
                transport::EncodeRobotState(measured_->state, core::NowUtime()));
}

void Bridge::PublishWorld() {
  bus_->Publish(transport::kWorld, transport::EncodeWorld(opts_.known, core::NowUtime()));
}

// ---- commands (transport::ActionServer's backend) ---------------------------------------

std::string Bridge::Accept(int64_t id, const core::Action& action) {
  if (!ros_ || !watchdog_->up()) return "ROS master at " + watchdog_->uri() + " unreachable";
  return actions_->Start(id, action);
}

std::optional<transport::ActionDone> Bridge::Run(int64_t id, const core::Action& action) {
  spdlog::info("command {} {} started", id, core::ToString(action.kind));
  return std::nullopt;  // HsrActions finishes it through the server
}

void Bridge::Preempt(int64_t /*id*/, const std::string& reason) {
  actions_->Cancel(core::ActionOutcome::kPreempted, reason);
}

}  // namespace coco::ros1_bridge
