#include "hsr_actions.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "coco/core/robot_limits.h"
#include "coco/core/util.h"
#include "coco/ros1_bridge/ros_codec.h"

namespace coco::ros1_bridge {

// The command being executed. One at a time: a new command preempts the old one.
struct HsrActions::Active {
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
  // detect: the robot at capture, the dwell window and what it collected
  core::RobotState capture;
  DetectionWindow window;
  // pick / place: arm and gripper motions in order
  struct Step {
    ros::Publisher* pub;
    trajectory_msgs::JointTrajectory traj;
    double wait_s;
  };
  std::vector<Step> steps;
  size_t step_index = 0;
  double step_end_s = 0.0;
  // pick: the gripper close step, checked against the hand joint once it has waited
  // (gripper.grasp_check); -1 = no check. A miss still runs the remaining steps (the arm back
  // to the carry pose), then the pick FAILS with grasp_miss.
  int grasp_step = -1;
  bool grasp_checked = false;
  std::string grasp_miss;
  // A command waiting for the topic's first subscriber: messages published before a
  // subscriber has connected are lost (e.g. right after connecting to a master).
  struct Send {
    ros::Publisher* pub;
    trajectory_msgs::JointTrajectory traj;
    double since_s;
  };
  std::optional<Send> send;
  std::optional<Send> then_send;  // head + lift: the arm command goes right after the head's
  double budget_s = 0.0;          // head/detect: deadline = send time + budget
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

HsrActions::HsrActions(const BridgeOptions* opts, transport::ActionServer* server,
                       MeasuredState* measured)
    : opts_(opts), server_(server), measured_(measured) {}

HsrActions::~HsrActions() = default;

DetectionWindow* HsrActions::dwell_window() {
  return active_ && active_->phase == Active::Phase::kDwell ? &active_->window : nullptr;
}

std::string HsrActions::Start(int64_t id, const core::Action& a) {
  const HsrConfig& c = opts_->hsr;
  const double now = core::MonotonicSeconds();
  const MeasuredState& m = *measured_;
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
        if (!m.pose_valid) return "no robot pose yet on " + c.frames.pose_topic;
        core::AimHead(opts_->camera, m.state.base,
                      a.head_height_m > 0.0 ? a.head_height_m : m.state.head_height_m, a.target,
                      &pan, &tilt);
      }
      constexpr auto kNumbers = core::ReasonNumbers::kFixed;
      if (std::string why = core::CheckHeadLimits(opts_->robot, pan, tilt, kNumbers); !why.empty())
        return why;
      act->target_pan = pan;
      act->target_tilt = tilt;
      // The camera height (torso lift): commanded through the arm controller, the other arm
      // joints held where joint_states last put them.
      std::optional<Active::Send> lift;
      if (a.head_height_m > 0.0) {
        const double h = a.head_height_m;
        if (std::string why = core::CheckHeadHeight(opts_->camera, h, kNumbers); !why.empty())
          return why;
        if (!m.lift_valid || std::abs(h - m.state.head_height_m) > c.head.lift_tolerance_m) {
          std::vector<double> pose = m.arm_joints;
          for (size_t j = 0; j < pose.size(); ++j)
            if (c.arm.joints[j] == c.head.lift_joint)
              pose[j] = LiftForHeadHeight(c.head, opts_->camera.min_height_m, h);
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
      if (pick && !m.state.held_object.empty()) {
        return "already holding '" + m.state.held_object + "'";
      }
      if (!pick && m.state.held_object.empty()) return "not holding an object";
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
        if (c.gripper.grasp_check) act->grasp_step = 2;
      } else {
        act->steps = {arm(c.arm.place_pose), grip(c.gripper.open_position), arm(c.arm.carry_pose)};
      }
      double total = act->grasp_step >= 0 ? c.gripper.grasp_check_wait_s : 0.0;
      for (const auto& s : act->steps) total += s.wait_s;
      act->phase = Active::Phase::kSteps;
      act->deadline_s =
          now + std::max(a.timeout_s, total + 5.0 + act->steps.size() * c.bridge.subscriber_wait_s);
      act->send = Active::Send{act->steps[0].pub, act->steps[0].traj, now};
      break;
    }
    default:  // a row of the action table (coco/core/actions.h) the HSR cannot do yet
      return std::string("no HSR behaviour for action '") + core::ToString(a.kind) + "'";
  }
  active_ = std::move(act);
  return "";
}

void HsrActions::CancelRosGoal() {
  if (active_ && active_->action.kind == core::ActionKind::kMoveBase && active_->goal_sent &&
      !active_->goal_done && ros_) {
    ros_->move_base->cancelGoal();
    spdlog::info("command {}: move_base goal cancelled", active_->id);
  }
}

void HsrActions::Cancel(core::ActionOutcome outcome, const std::string& reason) {
  if (!active_) return;
  CancelRosGoal();
  Finish(outcome, reason);
}

void HsrActions::Finish(core::ActionOutcome outcome, const std::string& reason,
                        std::optional<core::Observation> observation) {
  if (!active_) return;
  core::ActionResult r;
  r.outcome = outcome;
  r.reason = reason;
  r.duration_s = core::MonotonicSeconds() - active_->start_s;
  if (outcome == core::ActionOutcome::kSucceeded) {
    const core::ActionSpec& spec = core::SpecOf(active_->action.kind);
    core::RobotState& s = measured_->state;
    if (spec.Has(core::kFlagPicks)) s.held_object = active_->action.object;
    if (spec.Has(core::kFlagPlaces)) s.held_object.clear();
  }
  const int64_t id = active_->id;
  active_.reset();
  server_->Finish(id, transport::ActionDone{r, std::move(observation)});
}

void HsrActions::Advance() {
  if (!active_) return;
  Active& a = *active_;
  const HsrConfig& c = opts_->hsr;
  const double now = core::MonotonicSeconds();
  if (a.send) {
    if (a.send->pub->getNumSubscribers() == 0) {
      if (now - a.send->since_s > c.bridge.subscriber_wait_s) {
        // Nothing moved yet: rejected; part of a pick/place done: failed.
        const bool first = a.phase != Active::Phase::kSteps || a.step_index == 0;
        return Finish(first ? core::ActionOutcome::kRejected : core::ActionOutcome::kFailed,
                      "no subscriber on " + a.send->pub->getTopic() + " after " +
                          Fmt(c.bridge.subscriber_wait_s) + " s (is the controller running?)");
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
            a.goals[index], [this, id, index](const actionlib::SimpleClientGoalState& s,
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
      const bool window_over = ros::Time::now() >= a.window.end;
      // Arrays stamped inside the window may still wait for tf (at most tf_wait_s).
      if (window_over && !ros_->detections.Waiting(a.window.end)) {
        const core::Observation o =
            MakeObservation(a.id, a.capture, opts_->camera, a.action.surface, a.window.collected,
                            opts_->known, c.perception);
        spdlog::info("command {}: observation with {} detection(s) from {} raw", a.id,
                     o.detections.size(), a.window.collected.size());
        return Finish(core::ActionOutcome::kSucceeded, "", o);
      }
      if (now > a.deadline_s) return Finish(core::ActionOutcome::kFailed, "detect timed out");
      return;
    }
    case Active::Phase::kSteps:
      if (now >= a.step_end_s) {
        if (static_cast<int>(a.step_index) == a.grasp_step && !a.grasp_checked) {
          // The hand joint as measured after the close step has waited (a message that
          // arrived before then may show the hand still closing).
          const MeasuredState& m = *measured_;
          if (m.hand_received_s < a.step_end_s) {
            if (now - a.step_end_s <= c.gripper.grasp_check_wait_s && now <= a.deadline_s) return;
            a.grasp_miss = "cannot check the grasp: no " + c.gripper.joint + " on " +
                           c.frames.joint_states_topic + " within " +
                           Fmt(c.gripper.grasp_check_wait_s) + " s after closing";
          } else {
            a.grasp_miss = GraspMissReason(c.gripper, m.hand_position);
          }
          a.grasp_checked = true;
          if (a.grasp_miss.empty()) {
            spdlog::info("command {}: holding '{}' ({} at {:.3f} rad)", a.id, a.action.object,
                         c.gripper.joint, m.hand_position);
          } else {
            spdlog::warn("command {}: {}; arm back to the carry pose, then FAILED", a.id,
                         a.grasp_miss);
          }
        }
        if (++a.step_index >= a.steps.size()) {
          if (!a.grasp_miss.empty()) return Finish(core::ActionOutcome::kFailed, a.grasp_miss);
          return Finish(core::ActionOutcome::kSucceeded, "");
        }
        a.send = Active::Send{a.steps[a.step_index].pub, a.steps[a.step_index].traj, now};
      } else if (now > a.deadline_s) {
        return Finish(core::ActionOutcome::kFailed, "arm/gripper timed out");
      }
      return;
  }
}

void HsrActions::AdvanceHead(double now) {
  Active& a = *active_;
  const HsrConfig& c = opts_->hsr;
  const MeasuredState& m = *measured_;
  bool done = false;
  const bool lifting = a.target_height_m > 0.0;
  if (c.head.done_when == "time") {
    const double move =
        lifting ? std::max(c.head.move_time_s, c.arm.move_time_s) : c.head.move_time_s;
    done = now - a.phase_start_s >= move + c.head.settle_s;
  } else if (m.head_valid &&
             HeadReached(m.state.head_pan, m.state.head_tilt, a.target_pan, a.target_tilt,
                         c.head.tolerance_rad) &&
             (!lifting || (m.lift_valid && std::abs(m.state.head_height_m - a.target_height_m) <=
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
                 (m.head_valid ? Fmt2(m.state.head_pan, m.state.head_tilt)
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
  a.window.start = ros::Time::now();
  a.window.end = a.window.start + ros::Duration(c.perception.dwell_s);
  a.capture = m.state;
  a.window.collected.clear();
  ros_->detections.Clear();
}

}  // namespace coco::ros1_bridge
