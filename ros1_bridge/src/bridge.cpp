#include "bridge.h"

#include <actionlib/client/simple_action_client.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <ros/ros.h>
#include <spdlog/spdlog.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <deque>

#include "coco/core/util.h"
#include "coco/ros1_bridge/ros_codec.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::ros1_bridge {

using MoveBaseClient = actionlib::SimpleActionClient<move_base_msgs::MoveBaseAction>;

// The ROS side, created once the master answers.
struct Bridge::Ros {
  ros::NodeHandle nh;
  ros::Publisher head_pub, arm_pub, gripper_pub;
  ros::Subscriber pose_sub, joints_sub, detections_sub;
  std::unique_ptr<MoveBaseClient> move_base;
  tf2_ros::Buffer tf_buffer;
  std::unique_ptr<tf2_ros::TransformListener> tf_listener;
  struct Pending {
    coco_ros_msgs::DetectionArray::ConstPtr msg;
    double received_s;     // monotonic
    ros::Time stamp;       // header stamp, or the receive time if the publisher left it 0
  };
  std::deque<Pending> pending;
  bool warned_latest_tf = false;
  bool warned_pose_frame = false;
};

// The command being executed. One at a time: a new command preempts the old one.
struct Bridge::Active {
  enum class Phase { kWaitServer, kNavigating, kHead, kDwell, kSteps };
  int64_t id = 0;
  core::Action action;
  double start_s = 0.0;     // monotonic [s]
  double deadline_s = 0.0;  // monotonic [s]
  Phase phase = Phase::kHead;
  double phase_start_s = 0.0;
  // move_base
  std::vector<move_base_msgs::MoveBaseGoal> goals;
  size_t goal_index = 0;
  bool goal_sent = false;
  std::optional<actionlib::SimpleClientGoalState> goal_done;
  // move_head / detect (target_height_m < 0: the lift is not commanded)
  double target_pan = 0.0, target_tilt = 0.0, target_height_m = -1.0;
  double reached_s = -1.0;
  // detect: the dwell window in ROS time and what it collected
  ros::Time window_start, window_end;
  core::RobotState capture;
  std::vector<core::Detection> collected;
  // pick / place: arm and gripper motions in order
  struct Step {
    ros::Publisher* pub;
    trajectory_msgs::JointTrajectory traj;
    double wait_s;
  };
  std::vector<Step> steps;
  size_t step_index = 0;
  double step_end_s = 0.0;
  // A command waiting for the topic's first subscriber: messages published before a
  // subscriber has connected are lost (e.g. right after connecting to a master).
  struct Send {
    ros::Publisher* pub;
    trajectory_msgs::JointTrajectory traj;
    double since_s;
  };
  std::optional<Send> send;
  std::optional<Send> then_send;  // head + lift: the arm command goes right after the head's
  double budget_s = 0.0;  // head/detect: deadline = send time + budget
};

namespace {

// Numbers in reasons: 2 decimals ("1.00 s"), not std::to_string's 6.
std::string Fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

std::string Fmt2(double a, double b) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "(%.3f, %.3f)", a, b);
  return buf;
}

}  // namespace

Bridge::Bridge(BridgeOptions opts, transport::Bus* bus, transport::Loop* loop,
               transport::Heartbeat* heartbeat)
    : opts_(std::move(opts)), bus_(bus), heartbeat_(heartbeat), master_uri_(ros::master::getURI()) {
  opts_.known = opts_.known.KnownLayout();
  state_.head_height_m = opts_.camera.min_height_m;  // until joint_states says otherwise
  arm_joints_ = opts_.hsr.arm.carry_pose;
  // Never block forever inside a master call (roscpp retries indefinitely by default).
  ros::master::setRetryTimeout(ros::WallDuration(opts_.hsr.bridge.master_retry_s));
  bus_->Subscribe<coco_lcm::action_command_t>(
      transport::kActionCommand, [this](const coco_lcm::action_command_t& m) { OnCommand(m); });
  loop->AddTimer(opts_.hsr.bridge.spin_period_s, [this] { Tick(); });
  loop->AddTimer(opts_.hsr.bridge.state_period_s, [this] { PublishState(); });
  loop->AddTimer(opts_.hsr.bridge.world_period_s, [this] { PublishWorld(); });
  PublishWorld();
  if (heartbeat_) heartbeat_->set_status("degraded", "ROS master not contacted yet");
}

Bridge::~Bridge() { Shutdown(); }

void Bridge::Shutdown() {
  if (shut_down_) return;
  shut_down_ = true;
  if (active_) {
    CancelRosGoal();
    Finish(core::ActionOutcome::kPreempted, "bridge shutting down");
  }
  if (ros_) {
    // Let the cancel message leave before the connections close.
    ros::spinOnce();
    ros::WallDuration(0.3).sleep();
    ros_.reset();
  }
  ros::shutdown();
}

// ---- ROS connection ---------------------------------------------------------------------

namespace {

// Whether a TCP connection to host:port opens within timeout_ms. roscpp's own master calls
// block until the kernel's TCP timeout (minutes) when the robot is off the network; this
// probe keeps the LCM loop (world, heartbeat, rejections) responsive meanwhile.
bool TcpReachable(const std::string& host, uint32_t port, int timeout_ms) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res) != 0) return false;
  bool ok = false;
  for (addrinfo* ai = res; ai && !ok; ai = ai->ai_next) {
    const int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK, ai->ai_protocol);
    if (fd < 0) continue;
    if (::connect(fd, ai->ai_addr, ai->ai_addrlen) == 0) {
      ok = true;
    } else if (errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      int err = 0;
      socklen_t len = sizeof(err);
      ok = ::poll(&p, 1, timeout_ms) == 1 &&
           ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) == 0 && err == 0;
    }
    ::close(fd);
  }
  ::freeaddrinfo(res);
  return ok;
}

// The master's process id (getPid), or -1 if it does not answer. A changed pid means the
// master was restarted: roscpp does not re-register with a new master by itself.
int MasterPid() {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getPid", args, result, payload, false)) return -1;
  return payload.getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<int>(payload) : 0;
}

}  // namespace

void Bridge::CheckMaster() {
  const double now = core::MonotonicSeconds();
  if (now < next_master_check_s_) return;
  next_master_check_s_ = now + opts_.hsr.bridge.master_retry_s;
  const int pid = TcpReachable(ros::master::getHost(), ros::master::getPort(), 500) ? MasterPid()
                                                                                  : -1;
  if (pid < 0) {
    // First failure and then every ~30 s, so a long outage does not flood the log.
    const int every = std::max(1, static_cast<int>(30.0 / opts_.hsr.bridge.master_retry_s));
    if (master_failures_ % every == 0) {
      spdlog::warn("ROS master at {} unreachable, retrying every {} s", master_uri_,
                   opts_.hsr.bridge.master_retry_s);
    }
    ++master_failures_;
    if (heartbeat_) {
      heartbeat_->set_status("degraded", "ROS master at " + master_uri_ + " unreachable");
    }
    master_up_ = false;
    return;
  }
  if (ros_ && pid != master_pid_) {
    // A new master: drop every ROS object, restart roscpp and register again.
    spdlog::warn("ROS master at {} was restarted (pid {} -> {}): re-registering", master_uri_,
                 master_pid_, pid);
    if (active_) Finish(core::ActionOutcome::kFailed, "ROS master restarted during the action");
    ros_.reset();
    ros::shutdown();
    pose_valid_ = head_valid_ = false;
  }
  if (!ros_) {
    Connect();
    master_pid_ = pid;
  }
  if (!master_up_) {
    master_failures_ = 0;
    master_up_ = true;
    spdlog::info("connected to ROS master at {}", master_uri_);
    if (heartbeat_) heartbeat_->set_status("ok");
  }
}

void Bridge::Connect() {
  const HsrConfig& c = opts_.hsr;
  ros_ = std::make_unique<Ros>();
  Ros& r = *ros_;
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
                state_.base = Pose2FromPose(m->pose, cc.frames.pose_topic);
                pose_valid_ = true;
              } catch (const std::exception& e) {
                spdlog::warn("ignoring message: {}", e.what());
              }
            }));
  }
  r.joints_sub = r.nh.subscribe<sensor_msgs::JointState>(
      c.frames.joint_states_topic, 10,
      boost::function<void(const sensor_msgs::JointState::ConstPtr&)>(
          [this](const sensor_msgs::JointState::ConstPtr& m) {
            if (HeadFromJointState(*m, opts_.hsr.head, &state_.head_pan, &state_.head_tilt)) {
              head_valid_ = true;
            }
            if (HeadHeightFromJointState(*m, opts_.hsr.head, opts_.camera.min_height_m,
                                         &state_.head_height_m)) {
              lift_valid_ = true;
            }
            for (size_t j = 0; j < opts_.hsr.arm.joints.size(); ++j)
              JointPosition(*m, opts_.hsr.arm.joints[j], &arm_joints_[j]);
          }));
  r.detections_sub = r.nh.subscribe<coco_ros_msgs::DetectionArray>(
      c.perception.topic, 20,
      boost::function<void(const coco_ros_msgs::DetectionArray::ConstPtr&)>(
          [this](const coco_ros_msgs::DetectionArray::ConstPtr& m) {
            // Only a detect's dwell window uses detections; everything else is dropped here.
            if (active_ && active_->phase == Active::Phase::kDwell) {
              ros_->pending.push_back({m, core::MonotonicSeconds(),
                                       m->header.stamp.isZero() ? ros::Time::now()
                                                                : m->header.stamp});
            }
          }));
  // spin_thread=false: its callbacks run in our ros::spinOnce().
  r.move_base = std::make_unique<MoveBaseClient>(r.nh, c.navigation.action, false);
  r.tf_listener = std::make_unique<tf2_ros::TransformListener>(r.tf_buffer, r.nh, false);
  spdlog::info("ROS: move_base '{}', head '{}', arm '{}', gripper '{}', pose {} '{}', joints '{}', "
               "detections '{}'",
               c.navigation.action, c.head.topic, c.arm.topic, c.gripper.topic,
               c.frames.pose_source,
               c.frames.pose_source == "tf" ? c.frames.map + "->" + c.frames.base
                                            : c.frames.pose_topic,
               c.frames.joint_states_topic, c.perception.topic);
}

// ---- periodic work ----------------------------------------------------------------------

void Bridge::Tick() {
  if (shut_down_) return;
  CheckMaster();
  if (!ros_) return;
  ros::spinOnce();
  ProcessPendingDetections();
  Advance();
}

void Bridge::PublishState() {
  if (!ros_) return;
  const HsrConfig& c = opts_.hsr;
  if (c.frames.pose_source == "tf") {
    if (ros_->tf_buffer.canTransform(c.frames.map, c.frames.base, ros::Time(0))) {
      try {
        const auto t = ros_->tf_buffer.lookupTransform(c.frames.map, c.frames.base, ros::Time(0));
        state_.base = Pose2FromTransform(t.transform);
        pose_valid_ = true;
      } catch (const std::exception& e) {
        spdlog::warn("tf {} -> {}: {}", c.frames.map, c.frames.base, e.what());
      }
    }
  }
  // No pose yet: publishing a made-up one would mislead the estimator and planner.
  if (!pose_valid_) return;
  bus_->Publish(transport::kRobotState, transport::EncodeRobotState(state_, core::NowUtime()));
}

void Bridge::PublishWorld() {
  bus_->Publish(transport::kWorld, transport::EncodeWorld(opts_.known, core::NowUtime()));
}

// ---- commands ---------------------------------------------------------------------------

void Bridge::PublishStatus(int64_t id, core::ActionKind kind, const core::ActionResult& r) {
  bus_->Publish(transport::kActionStatus,
                transport::EncodeActionStatus(r, id, kind, core::NowUtime()));
  if (r.outcome != core::ActionOutcome::kRunning) {
    spdlog::info("command {} {}: {} after {:.2f} s{}{}", id, core::ToString(kind),
                 core::ToString(r.outcome), r.duration_s, r.reason.empty() ? "" : ": ", r.reason);
  }
}

void Bridge::OnCommand(const coco_lcm::action_command_t& msg) {
  // Invalid content throws InvalidMessage: the Bus logs it with the channel and counts it.
  const core::Action a = transport::DecodeAction(msg);
  if (msg.command_id <= 0) {
    core::ActionResult r;  // as coco_sim
    r.outcome = core::ActionOutcome::kRejected;
    r.reason = "command_id must be > 0, got " + std::to_string(msg.command_id);
    PublishStatus(msg.command_id, a.kind, r);
    return;
  }
  if (active_ && active_->id == msg.command_id) return;  // duplicate delivery
  if (auto it = done_.find(msg.command_id); it != done_.end()) {
    spdlog::info("command {} was already executed: replaying its result", msg.command_id);
    if (it->second.observation) bus_->Publish(transport::kObservation, *it->second.observation);
    PublishState();
    bus_->Publish(transport::kActionStatus, it->second.status);
    return;
  }
  if (active_) {
    CancelRosGoal();
    Finish(core::ActionOutcome::kPreempted,
           "superseded by command " + std::to_string(msg.command_id));
  }
  if (!ros_ || !master_up_) {
    core::ActionResult r;
    r.outcome = core::ActionOutcome::kRejected;
    r.reason = "ROS master at " + master_uri_ + " unreachable";
    PublishStatus(msg.command_id, a.kind, r);
    return;
  }
  Start(msg.command_id, a);
}

bool Bridge::HeadInLimits(double pan, double tilt, std::string* why) const {
  const core::RobotConfig& rc = opts_.robot;
  if (pan < rc.pan_min_rad || pan > rc.pan_max_rad || tilt < rc.tilt_min_rad ||
      tilt > rc.tilt_max_rad) {
    *why = "head " + Fmt2(pan, tilt) + " outside limits pan [" + Fmt(rc.pan_min_rad) + ", " +
           Fmt(rc.pan_max_rad) + "], tilt [" + Fmt(rc.tilt_min_rad) + ", " +
           Fmt(rc.tilt_max_rad) + "] (robot.* in config/coco.yaml)";
    return false;
  }
  return true;
}

void Bridge::Start(int64_t id, const core::Action& a) {
  const HsrConfig& c = opts_.hsr;
  const double now = core::MonotonicSeconds();
  auto reject = [&](const std::string& why) {
    core::ActionResult r;
    r.outcome = core::ActionOutcome::kRejected;
    r.reason = why;
    PublishStatus(id, a.kind, r);
  };
  auto act = std::make_unique<Active>();
  act->id = id;
  act->action = a;
  act->start_s = now;
  act->phase_start_s = now;
  switch (a.kind) {
    case core::ActionKind::kMoveBase:
      act->goals = MoveBaseGoals(a.path, c.navigation.send_intermediate_waypoints, c.frames.map);
      act->phase = Active::Phase::kWaitServer;
      act->deadline_s = now + (a.timeout_s > 0 ? a.timeout_s : c.navigation.timeout_s);
      break;
    case core::ActionKind::kMoveHead:
    case core::ActionKind::kDetect: {
      double pan = a.head_pan, tilt = a.head_tilt;
      if (a.kind == core::ActionKind::kDetect && c.perception.aim == "target") {
        if (!pose_valid_) return reject("no robot pose yet on " + c.frames.pose_topic);
        core::AimHead(opts_.camera, state_.base,
                      a.head_height_m > 0.0 ? a.head_height_m : state_.head_height_m, a.target,
                      &pan, &tilt);
      }
      std::string why;
      if (!HeadInLimits(pan, tilt, &why)) return reject(why);
      act->target_pan = pan;
      act->target_tilt = tilt;
      // The camera height (torso lift): commanded through the arm controller, the other arm
      // joints held where joint_states last put them.
      std::optional<Active::Send> lift;
      if (a.head_height_m > 0.0) {
        const double h = a.head_height_m;
        if (h < opts_.camera.min_height_m - 1e-9 || h > opts_.camera.max_height_m + 1e-9)
          return reject("head_height " + Fmt(h) + " m outside [" + Fmt(opts_.camera.min_height_m) +
                        ", " + Fmt(opts_.camera.max_height_m) + "] (camera.*_height_m)");
        if (!lift_valid_ || std::abs(h - state_.head_height_m) > c.head.lift_tolerance_m) {
          std::vector<double> pose = arm_joints_;
          for (size_t j = 0; j < pose.size(); ++j)
            if (c.arm.joints[j] == c.head.lift_joint)
              pose[j] = LiftForHeadHeight(c.head, opts_.camera.min_height_m, h);
          act->target_height_m = h;
          lift = Active::Send{&ros_->arm_pub, ArmTrajectory(c.arm, pose), now};
        }
      }
      act->phase = Active::Phase::kHead;
      // detect: the head, the dwell, the tf wait and 1 s of slack.
      const double head_budget =
          a.kind == core::ActionKind::kDetect
              ? c.head.timeout_s + c.perception.dwell_s + c.perception.tf_wait_s + 1.0
              : c.head.timeout_s;
      act->budget_s =
          a.timeout_s > 0 ? a.timeout_s : head_budget + (lift ? c.arm.move_time_s : 0.0);
      act->deadline_s = now + 2.0 * c.bridge.subscriber_wait_s + act->budget_s;
      act->send = Active::Send{&ros_->head_pub, HeadTrajectory(c.head, pan, tilt), now};
      act->then_send = std::move(lift);
      break;
    }
    case core::ActionKind::kPick:
    case core::ActionKind::kPlace: {
      const bool pick = a.kind == core::ActionKind::kPick;
      if (pick && !state_.held_object.empty()) {
        return reject("already holding '" + state_.held_object + "'");
      }
      if (!pick && state_.held_object.empty()) return reject("not holding an object");
      const double arm_wait = c.arm.move_time_s + c.bridge.pick_place_settle_s;
      const double grip_wait = c.gripper.move_time_s + c.bridge.pick_place_settle_s;
      auto arm = [&](const std::vector<double>& pose) {
        return Active::Step{&ros_->arm_pub, ArmTrajectory(c.arm, pose), arm_wait};
      };
      auto grip = [&](double pos) {
        return Active::Step{&ros_->gripper_pub, GripperTrajectory(c.gripper, pos), grip_wait};
      };
      if (pick) {
        act->steps = {grip(c.gripper.open_position), arm(c.arm.pick_pose),
                      grip(c.gripper.closed_position), arm(c.arm.carry_pose)};
      } else {
        act->steps = {arm(c.arm.place_pose), grip(c.gripper.open_position), arm(c.arm.carry_pose)};
      }
      double total = 0.0;
      for (const auto& s : act->steps) total += s.wait_s;
      act->phase = Active::Phase::kSteps;
      act->deadline_s =
          now + std::max(a.timeout_s, total + 5.0 + act->steps.size() * c.bridge.subscriber_wait_s);
      act->send = Active::Send{act->steps[0].pub, act->steps[0].traj, now};
      break;
    }
  }
  active_ = std::move(act);
  core::ActionResult running;
  running.outcome = core::ActionOutcome::kRunning;
  PublishStatus(id, a.kind, running);
  spdlog::info("command {} {} started", id, core::ToString(a.kind));
}

void Bridge::CancelRosGoal() {
  if (active_ && active_->action.kind == core::ActionKind::kMoveBase && active_->goal_sent &&
      !active_->goal_done && ros_) {
    ros_->move_base->cancelGoal();
    spdlog::info("command {}: move_base goal cancelled", active_->id);
  }
}

void Bridge::Finish(core::ActionOutcome outcome, const std::string& reason) {
  if (!active_) return;
  core::ActionResult r;
  r.outcome = outcome;
  r.reason = reason;
  r.duration_s = core::MonotonicSeconds() - active_->start_s;
  if (outcome == core::ActionOutcome::kSucceeded) {
    const core::ActionKind kind = active_->action.kind;
    if (kind == core::ActionKind::kPick) state_.held_object = active_->action.object;
    if (kind == core::ActionKind::kPlace) state_.held_object.clear();
  }
  const auto id = active_->id;
  const auto kind = active_->action.kind;
  active_.reset();
  // As coco_sim: the robot state before the final status, since the executor plans from the
  // state it holds when the status arrives (e.g. held_object after a pick).
  PublishState();
  PublishStatus(id, kind, r);
  Done& d = done_[id];
  d.status = transport::EncodeActionStatus(r, id, kind, core::NowUtime());
  d.observation = std::move(last_observation_);
  last_observation_.reset();
  done_order_.push_back(id);
  if (done_order_.size() > kMaxDone) {
    done_.erase(done_order_.front());
    done_order_.pop_front();
  }
}

void Bridge::Advance() {
  if (!active_) return;
  Active& a = *active_;
  const HsrConfig& c = opts_.hsr;
  const double now = core::MonotonicSeconds();
  if (a.send) {
    if (a.send->pub->getNumSubscribers() == 0) {
      if (now - a.send->since_s > c.bridge.subscriber_wait_s) {
        // Nothing moved yet: rejected; part of a pick/place done: failed.
        const bool first = a.phase != Active::Phase::kSteps || a.step_index == 0;
        return Finish(first ? core::ActionOutcome::kRejected : core::ActionOutcome::kFailed,
                      "no subscriber on " + a.send->pub->getTopic() + " after " +
                          Fmt(c.bridge.subscriber_wait_s) +
                          " s (is the controller running?)");
      }
      return;
    }
    a.send->pub->publish(a.send->traj);
    a.send.reset();
    if (a.then_send) {  // the lift after the head: both move at once
      a.send = std::move(a.then_send);
      a.send->since_s = now;
      a.then_send.reset();
      return;
    }
    a.phase_start_s = now;
    if (a.phase == Active::Phase::kHead) a.deadline_s = now + a.budget_s;
    if (a.phase == Active::Phase::kSteps) a.step_end_s = now + a.steps[a.step_index].wait_s;
    return;
  }
  switch (a.phase) {
    case Active::Phase::kWaitServer:
      if (ros_->move_base->isServerConnected()) {
        a.phase = Active::Phase::kNavigating;
        a.phase_start_s = now;
      } else if (now - a.phase_start_s > c.navigation.server_wait_s) {
        return Finish(core::ActionOutcome::kRejected,
                      "move_base action server '" + c.navigation.action + "' not connected after " +
                          Fmt(c.navigation.server_wait_s) + " s");
      } else {
        return;
      }
      [[fallthrough]];
    case Active::Phase::kNavigating: {
      const bool next_goal = a.goal_done &&
                             *a.goal_done == actionlib::SimpleClientGoalState::SUCCEEDED &&
                             a.goal_index + 1 < a.goals.size();
      if (!a.goal_sent || next_goal) {
        if (a.goal_sent) ++a.goal_index;
        a.goal_done.reset();
        a.goal_sent = true;
        const int64_t id = a.id;
        const size_t index = a.goal_index;
        ros_->move_base->sendGoal(
            a.goals[index],
            [this, id, index](const actionlib::SimpleClientGoalState& s,
                              const move_base_msgs::MoveBaseResultConstPtr&) {
              // Callbacks of a superseded goal must not touch the current command.
              if (active_ && active_->id == id && active_->goal_index == index) {
                active_->goal_done = s;
              }
            });
        const auto& p = a.goals[index].target_pose.pose.position;
        spdlog::info("command {}: move_base goal {}/{} to ({:.2f}, {:.2f})", a.id, index + 1,
                     a.goals.size(), p.x, p.y);
        return;
      }
      if (a.goal_done) {
        const core::ActionResult r = ActionResultFromGoalState(*a.goal_done, now - a.start_s);
        return Finish(r.outcome, r.reason);
      }
      if (now > a.deadline_s) {
        CancelRosGoal();
        return Finish(core::ActionOutcome::kFailed,
                      "move_base timed out after " + Fmt(now - a.start_s) + " s");
      }
      return;
    }
    case Active::Phase::kHead:
      return AdvanceHead(now);
    case Active::Phase::kDwell: {
      const bool window_over = ros::Time::now() >= a.window_end;
      // Arrays stamped inside the window may still wait for tf (at most tf_wait_s).
      bool waiting = false;
      for (const auto& p : ros_->pending) {
        if (p.stamp <= a.window_end) waiting = true;
      }
      if (window_over && !waiting) {
        const core::Observation o = MakeObservation(a.id, a.capture, opts_.camera, a.action.surface,
                                                    a.collected, opts_.known, c.perception);
        last_observation_ = transport::EncodeObservation(o, opts_.camera, core::NowUtime());
        bus_->Publish(transport::kObservation, *last_observation_);
        spdlog::info("command {}: observation with {} detection(s) from {} raw", a.id,
                     o.detections.size(), a.collected.size());
        return Finish(core::ActionOutcome::kSucceeded, "");
      }
      if (now > a.deadline_s) return Finish(core::ActionOutcome::kFailed, "detect timed out");
      return;
    }
    case Active::Phase::kSteps:
      if (now >= a.step_end_s) {
        if (++a.step_index >= a.steps.size()) return Finish(core::ActionOutcome::kSucceeded, "");
        a.send = Active::Send{a.steps[a.step_index].pub, a.steps[a.step_index].traj, now};
      } else if (now > a.deadline_s) {
        return Finish(core::ActionOutcome::kFailed, "arm/gripper timed out");
      }
      return;
  }
}

void Bridge::AdvanceHead(double now) {
  Active& a = *active_;
  const HsrConfig& c = opts_.hsr;
  bool done = false;
  const bool lifting = a.target_height_m > 0.0;
  if (c.head.done_when == "time") {
    const double move = lifting ? std::max(c.head.move_time_s, c.arm.move_time_s) : c.head.move_time_s;
    done = now - a.phase_start_s >= move + c.head.settle_s;
  } else if (head_valid_ &&
             HeadReached(state_.head_pan, state_.head_tilt, a.target_pan, a.target_tilt,
                         c.head.tolerance_rad) &&
             (!lifting || (lift_valid_ && std::abs(state_.head_height_m - a.target_height_m) <=
                                              c.head.lift_tolerance_m))) {
    if (a.reached_s < 0) a.reached_s = now;
    done = now - a.reached_s >= c.head.settle_s;
  } else {
    a.reached_s = -1.0;
  }
  if (!done) {
    if (now > a.deadline_s) {
      Finish(core::ActionOutcome::kFailed,
             "head did not reach " + Fmt2(a.target_pan, a.target_tilt) + " within " +
                 Fmt(now - a.start_s) + " s (at " +
                 (head_valid_ ? Fmt2(state_.head_pan, state_.head_tilt)
                              : "unknown: nothing on " + c.frames.joint_states_topic) +
                 ")");
    }
    return;
  }
  if (a.action.kind == core::ActionKind::kMoveHead) {
    return Finish(core::ActionOutcome::kSucceeded, "");
  }
  // detect: the head is settled; collect detections for dwell_s.
  a.phase = Active::Phase::kDwell;
  a.phase_start_s = now;
  a.window_start = ros::Time::now();
  a.window_end = a.window_start + ros::Duration(c.perception.dwell_s);
  a.capture = state_;
  a.collected.clear();
  ros_->pending.clear();
}

void Bridge::ProcessPendingDetections() {
  Ros& r = *ros_;
  const HsrConfig& c = opts_.hsr;
  const double now = core::MonotonicSeconds();
  while (!r.pending.empty()) {
    const Ros::Pending& p = r.pending.front();
    const auto& msg = *p.msg;
    const bool waited_out = now - p.received_s >= c.perception.tf_wait_s;
    // Resolve every frame of the array at its stamp (or, after tf_wait_s, the latest).
    std::vector<core::Detection> converted;
    bool ready = true, drop = false;
    for (const auto& d : msg.detections) {
      const std::string frame = DetectionFrame(d, msg);
      geometry_msgs::Transform t;
      t.rotation.w = 1.0;
      if (frame != c.frames.map) {
        const ros::Time stamp = d.pose.header.stamp.isZero() ? p.stamp : d.pose.header.stamp;
        std::string err;
        if (r.tf_buffer.canTransform(c.frames.map, frame, stamp, &err)) {
          t = r.tf_buffer.lookupTransform(c.frames.map, frame, stamp).transform;
        } else if (!waited_out) {
          ready = false;
          break;
        } else if (c.perception.tf_fallback_latest &&
                   r.tf_buffer.canTransform(c.frames.map, frame, ros::Time(0))) {
          if (!r.warned_latest_tf) {
            r.warned_latest_tf = true;
            spdlog::warn("no tf {} -> {} at detection stamps ({}); using the latest transform",
                         c.frames.map, frame, err);
          }
          t = r.tf_buffer.lookupTransform(c.frames.map, frame, ros::Time(0)).transform;
        } else {
          spdlog::warn("dropping detections on {}: no tf {} -> {} ({})", c.perception.topic,
                       c.frames.map, frame, err);
          drop = true;
          break;
        }
      }
      try {
        converted.push_back(DetectionToCore(d, t));
      } catch (const std::exception& e) {
        spdlog::warn("ignoring a detection on {}: {}", c.perception.topic, e.what());
      }
    }
    if (!ready) return;  // wait for tf; keep order
    if (!drop && active_ && active_->phase == Active::Phase::kDwell) {
      if (p.stamp >= active_->window_start && p.stamp <= active_->window_end) {
        active_->collected.insert(active_->collected.end(), converted.begin(), converted.end());
      }
    }
    r.pending.pop_front();
  }
}

}  // namespace coco::ros1_bridge
