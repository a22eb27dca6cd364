#include "coco/ros1_bridge/ros_codec.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace coco::ros1_bridge {
namespace {

Eigen::Quaterniond ToQuat(const geometry_msgs::Quaternion& q, const std::string& what) {
  const double n2 = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  if (!std::isfinite(n2) || n2 < 1e-12) {
    throw std::invalid_argument(what + ": orientation quaternion is zero or not finite");
  }
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized();
}

double YawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                    1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

geometry_msgs::Quaternion YawQuat(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

}  // namespace

core::Pose2 Pose2FromPose(const geometry_msgs::Pose& p, const std::string& what) {
  if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y)) {
    throw std::invalid_argument(what + ": position is not finite");
  }
  return {p.position.x, p.position.y, core::WrapAngle(YawOf(ToQuat(p.orientation, what)))};
}

core::Pose2 Pose2FromTransform(const geometry_msgs::Transform& t) {
  geometry_msgs::Pose p;
  p.position.x = t.translation.x;
  p.position.y = t.translation.y;
  p.position.z = t.translation.z;
  p.orientation = t.rotation;
  return Pose2FromPose(p, "transform");
}

geometry_msgs::Pose PoseFromPose2(const core::Pose2& p) {
  geometry_msgs::Pose out;
  out.position.x = p.x;
  out.position.y = p.y;
  out.orientation = YawQuat(p.yaw);
  return out;
}

geometry_msgs::PoseStamped PoseStampedFromPose2(const core::Pose2& p, const std::string& frame,
                                                const ros::Time& stamp) {
  geometry_msgs::PoseStamped out;
  out.header.frame_id = frame;
  out.header.stamp = stamp;
  out.pose = PoseFromPose2(p);
  return out;
}

Eigen::Isometry3d ToIsometry(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = ToQuat(t.rotation, "transform").toRotationMatrix();
  iso.translation() = Eigen::Vector3d(t.translation.x, t.translation.y, t.translation.z);
  return iso;
}

geometry_msgs::Transform FromIsometry(const Eigen::Isometry3d& t) {
  geometry_msgs::Transform out;
  out.translation.x = t.translation().x();
  out.translation.y = t.translation().y();
  out.translation.z = t.translation().z();
  const Eigen::Quaterniond q(t.linear());
  out.rotation.x = q.x();
  out.rotation.y = q.y();
  out.rotation.z = q.z();
  out.rotation.w = q.w();
  return out;
}

Eigen::Isometry3d OpticalFrameInMap(const core::CameraPose& cam) {
  const Eigen::Vector3d forward = cam.Forward();
  const Eigen::Vector3d left(-std::sin(cam.yaw), std::cos(cam.yaw), 0.0);
  const Eigen::Vector3d up = forward.cross(left);
  Eigen::Matrix3d r;
  r.col(0) = -left;    // optical x: right
  r.col(1) = -up;      // optical y: down
  r.col(2) = forward;  // optical z: viewing direction
  Eigen::Isometry3d iso = Eigen::Isometry3d::Identity();
  iso.linear() = r;
  iso.translation() = cam.position;
  return iso;
}

trajectory_msgs::JointTrajectory OnePointTrajectory(const std::vector<std::string>& joints,
                                                    const std::vector<double>& positions,
                                                    double move_time_s) {
  if (joints.size() != positions.size()) {
    throw std::invalid_argument("trajectory: " + std::to_string(joints.size()) + " joints but " +
                                std::to_string(positions.size()) + " positions");
  }
  trajectory_msgs::JointTrajectory t;
  t.joint_names = joints;
  trajectory_msgs::JointTrajectoryPoint pt;
  pt.positions = positions;
  pt.velocities.assign(positions.size(), 0.0);
  pt.time_from_start = ros::Duration(move_time_s);
  t.points.push_back(pt);
  return t;
}

trajectory_msgs::JointTrajectory HeadTrajectory(const HeadConfig& cfg, double pan, double tilt) {
  return OnePointTrajectory({cfg.pan_joint, cfg.tilt_joint}, {pan, tilt}, cfg.move_time_s);
}

trajectory_msgs::JointTrajectory ArmTrajectory(const ArmConfig& cfg,
                                               const std::vector<double>& pose) {
  return OnePointTrajectory(cfg.joints, pose, cfg.move_time_s);
}

trajectory_msgs::JointTrajectory GripperTrajectory(const GripperConfig& cfg, double position) {
  return OnePointTrajectory({cfg.joint}, {position}, cfg.move_time_s);
}

std::string GraspMissReason(const GripperConfig& cfg, double position) {
  const bool closes_down = cfg.closed_position < cfg.open_position;
  const bool empty =
      closes_down ? position <= cfg.empty_threshold : position >= cfg.empty_threshold;
  if (!empty) return "";
  char buf[192];
  std::snprintf(buf, sizeof(buf),
                "grasp missed: %s at %.3f rad after closing (at or %s %.3f rad: nothing held)",
                cfg.joint.c_str(), position, closes_down ? "below" : "above", cfg.empty_threshold);
  return buf;
}

bool JointPosition(const sensor_msgs::JointState& js, const std::string& joint, double* position) {
  for (size_t i = 0; i < js.name.size() && i < js.position.size(); ++i) {
    if (js.name[i] == joint && std::isfinite(js.position[i])) {
      *position = js.position[i];
      return true;
    }
  }
  return false;
}

bool HeadFromJointState(const sensor_msgs::JointState& js, const HeadConfig& cfg, double* pan,
                        double* tilt) {
  double p = 0.0, t = 0.0;
  if (!JointPosition(js, cfg.pan_joint, &p) || !JointPosition(js, cfg.tilt_joint, &t)) return false;
  *pan = p;
  *tilt = t;
  return true;
}

bool HeadHeightFromJointState(const sensor_msgs::JointState& js, const HeadConfig& cfg,
                              double min_height_m, double* height_m) {
  double lift = 0.0;
  if (!JointPosition(js, cfg.lift_joint, &lift)) return false;
  *height_m = min_height_m + cfg.height_per_lift * lift;
  return true;
}

double LiftForHeadHeight(const HeadConfig& cfg, double min_height_m, double height_m) {
  return (height_m - min_height_m) / cfg.height_per_lift;
}

bool HeadReached(double pan, double tilt, double target_pan, double target_tilt,
                 double tolerance_rad) {
  return std::abs(pan - target_pan) <= tolerance_rad &&
         std::abs(tilt - target_tilt) <= tolerance_rad;
}

std::vector<move_base_msgs::MoveBaseGoal> MoveBaseGoals(const std::vector<core::Pose2>& path,
                                                        bool send_intermediate_waypoints,
                                                        const std::string& map_frame) {
  if (path.empty()) throw std::invalid_argument("move_base: the path has no waypoints");
  std::vector<move_base_msgs::MoveBaseGoal> goals;
  const size_t first =
      send_intermediate_waypoints ? std::min<size_t>(1, path.size() - 1) : path.size() - 1;
  for (size_t i = first; i < path.size(); ++i) {
    move_base_msgs::MoveBaseGoal g;
    g.target_pose = PoseStampedFromPose2(path[i], map_frame, ros::Time(0));
    goals.push_back(g);
  }
  return goals;
}

core::ActionResult ActionResultFromGoalState(const actionlib::SimpleClientGoalState& state,
                                             double duration_s) {
  using S = actionlib::SimpleClientGoalState;
  core::ActionResult r;
  r.duration_s = duration_s;
  const std::string text = state.getText();
  auto why = [&](const std::string& what) { return text.empty() ? what : what + ": " + text; };
  switch (state.state_) {
    case S::SUCCEEDED:
      r.outcome = core::ActionOutcome::kSucceeded;
      break;
    case S::PREEMPTED:
    case S::RECALLED:
      r.outcome = core::ActionOutcome::kPreempted;
      r.reason = why("move_base goal " + state.toString());
      break;
    case S::REJECTED:
      r.outcome = core::ActionOutcome::kRejected;
      r.reason = why("move_base rejected the goal");
      break;
    case S::ABORTED:
      r.outcome = core::ActionOutcome::kFailed;
      r.reason = why("move_base aborted");
      break;
    case S::LOST:
      r.outcome = core::ActionOutcome::kFailed;
      r.reason = why("move_base goal lost (server gone?)");
      break;
    case S::PENDING:
    case S::ACTIVE:
      r.outcome = core::ActionOutcome::kRunning;
      break;
  }
  return r;
}

core::Detection DetectionToCore(const coco_ros_msgs::Detection& d,
                                const geometry_msgs::Transform& map_from_frame) {
  if (d.class_label.empty()) throw std::invalid_argument("detection: class_label is empty");
  const auto& p = d.pose.pose.position;
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) {
    throw std::invalid_argument("detection '" + d.class_label + "': position is not finite");
  }
  core::Detection out;
  out.object_class = d.class_label;
  out.object_id = d.object_id.empty() ? d.class_label : d.object_id;
  out.confidence = std::clamp(static_cast<double>(d.confidence), 0.0, 1.0);
  out.position = ToIsometry(map_from_frame) * Eigen::Vector3d(p.x, p.y, p.z);
  return out;
}

std::string DetectionFrame(const coco_ros_msgs::Detection& d,
                           const coco_ros_msgs::DetectionArray& array) {
  return d.pose.header.frame_id.empty() ? array.header.frame_id : d.pose.header.frame_id;
}

std::vector<core::Detection> MergeDetections(const std::vector<core::Detection>& in,
                                             double radius_m) {
  struct Cluster {
    core::Detection d;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
  };
  std::vector<Cluster> clusters;
  for (const auto& d : in) {
    Cluster* match = nullptr;
    for (auto& c : clusters) {
      if (c.d.object_class == d.object_class && c.d.object_id == d.object_id &&
          (c.sum / c.n - d.position).norm() < radius_m) {
        match = &c;
        break;
      }
    }
    if (!match) {
      clusters.push_back({d, Eigen::Vector3d::Zero(), 0});
      match = &clusters.back();
    }
    match->sum += d.position;
    ++match->n;
    match->d.confidence = std::max(match->d.confidence, d.confidence);
  }
  std::vector<core::Detection> out;
  for (auto& c : clusters) {
    c.d.position = c.sum / c.n;
    out.push_back(c.d);
  }
  return out;
}

std::string SurfaceUnder(const core::Household& known, const Eigen::Vector3d& p, double margin_m,
                         double above_m) {
  std::string best;
  double best_top = -1e9;
  for (const auto& s : known.surfaces) {
    const double top = s.box.TopZ();
    if (!s.box.FootprintContains(p.head<2>(), margin_m)) continue;
    if (p.z() < top - margin_m || p.z() > top + above_m) continue;
    if (top > best_top) {
      best_top = top;
      best = s.name;
    }
  }
  return best;
}

core::Observation MakeObservation(int64_t command_id, const core::RobotState& robot,
                                  const core::CameraConfig& cam, const std::string& surface,
                                  const std::vector<core::Detection>& detections,
                                  const core::Household& known, const PerceptionConfig& cfg) {
  core::Observation o;
  o.command_id = command_id;
  o.robot = robot;
  o.camera = core::CameraOf(cam, robot);
  o.looked_at_surface = surface;
  std::vector<core::Detection> kept;
  for (const auto& d : detections) {
    if (d.confidence >= cfg.min_confidence) kept.push_back(d);
  }
  o.detections = MergeDetections(kept, cfg.merge_radius_m);
  for (auto& d : o.detections) {
    if (d.surface.empty()) {
      d.surface = SurfaceUnder(known, d.position, cfg.surface_margin_m, cfg.surface_above_m);
    }
  }
  return o;
}

coco_ros_msgs::Detection DetectionInFrame(const std::string& cls, const std::string& id,
                                          double confidence, const Eigen::Vector3d& p_map,
                                          const Eigen::Isometry3d& map_from_frame,
                                          const std::string& frame, const ros::Time& stamp) {
  coco_ros_msgs::Detection d;
  d.class_label = cls;
  d.object_id = id;
  d.confidence = static_cast<float>(confidence);
  const Eigen::Vector3d p = map_from_frame.inverse() * p_map;
  d.pose.header.frame_id = frame;
  d.pose.header.stamp = stamp;
  d.pose.pose.position.x = p.x();
  d.pose.pose.position.y = p.y();
  d.pose.pose.position.z = p.z();
  d.pose.pose.orientation.w = 1.0;
  return d;
}

}  // namespace coco::ros1_bridge
