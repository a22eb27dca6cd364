#include "coco/ros1_bridge/hsr_config.h"

#include <algorithm>

namespace coco::ros1_bridge {
namespace {

using core::Presence;
using core::Range;

// ROS graph names: non-empty, no whitespace (roscpp would throw InvalidNameException later,
// far from the config line).
void GetName(core::ConfigReader& r, const std::string& key, std::string* value) {
  r.Get(key, value);
  if (value->empty()) r.Fail(key, "must not be empty");
  if (value->find_first_of(" \t\n") != std::string::npos) r.Fail(key, "must not contain spaces");
}

void GetPose(core::ConfigReader& r, const std::string& key, size_t n, std::vector<double>* v) {
  r.Get(key, v, n, Presence::kOptional);
}

}  // namespace

void FramesConfig::Read(core::ConfigReader& r) {
  GetName(r, "map", &map);
  GetName(r, "base", &base);
  r.GetChoice("pose_source", &pose_source, {"global_pose", "tf"});
  GetName(r, "pose_topic", &pose_topic);
  GetName(r, "joint_states_topic", &joint_states_topic);
}

void NavigationConfig::Read(core::ConfigReader& r) {
  GetName(r, "action", &action);
  r.Get("send_intermediate_waypoints", &send_intermediate_waypoints);
  r.Get("timeout_s", &timeout_s, Range::Positive());
  r.Get("server_wait_s", &server_wait_s, Range::NonNegative());
}

void HeadConfig::Read(core::ConfigReader& r) {
  GetName(r, "topic", &topic);
  GetName(r, "pan_joint", &pan_joint);
  GetName(r, "tilt_joint", &tilt_joint);
  r.Get("move_time_s", &move_time_s, Range::Positive());
  r.Get("tolerance_rad", &tolerance_rad, Range::Positive());
  r.GetChoice("done_when", &done_when, {"joint_states", "time"});
  r.Get("settle_s", &settle_s, Range::NonNegative());
  r.Get("timeout_s", &timeout_s, Range::Positive());
  if (timeout_s < move_time_s) r.Fail("timeout_s", "must be at least head.move_time_s");
  GetName(r, "lift_joint", &lift_joint);
  r.Get("height_per_lift", &height_per_lift, Range::Positive());
  r.Get("lift_tolerance_m", &lift_tolerance_m, Range::Positive());
}

void ArmConfig::Read(core::ConfigReader& r) {
  GetName(r, "topic", &topic);
  r.Get("joints", &joints);
  if (joints.empty()) r.Fail("joints", "must list at least one joint");
  GetPose(r, "carry_pose", joints.size(), &carry_pose);
  GetPose(r, "pick_pose", joints.size(), &pick_pose);
  GetPose(r, "place_pose", joints.size(), &place_pose);
  // A changed joint list with default poses would silently send the wrong vector length.
  auto check = [&](const char* key, const std::vector<double>& v) {
    if (v.size() != joints.size()) {
      r.Fail(key, "has " + std::to_string(v.size()) + " values but arm.joints lists " +
                      std::to_string(joints.size()) + " joints");
    }
  };
  check("carry_pose", carry_pose);
  check("pick_pose", pick_pose);
  check("place_pose", place_pose);
  r.Get("move_time_s", &move_time_s, Range::Positive());
}

void GripperConfig::Read(core::ConfigReader& r) {
  GetName(r, "topic", &topic);
  GetName(r, "joint", &joint);
  r.Get("open_position", &open_position);
  r.Get("closed_position", &closed_position);
  r.Get("move_time_s", &move_time_s, Range::Positive());
  if (open_position == closed_position)
    r.Fail("closed_position", "must differ from gripper.open_position");
  r.Get("grasp_check", &grasp_check);
  r.Get("empty_threshold", &empty_threshold);
  if (grasp_check && (empty_threshold - closed_position) * (open_position - empty_threshold) <= 0)
    r.Fail("empty_threshold",
           "must lie strictly between gripper.closed_position and "
           "gripper.open_position");
  r.Get("grasp_check_wait_s", &grasp_check_wait_s, Range::NonNegative());
}

void PerceptionConfig::Read(core::ConfigReader& r) {
  GetName(r, "topic", &topic);
  r.Get("dwell_s", &dwell_s, Range::Positive());
  r.Get("min_confidence", &min_confidence, Range::Unit());
  r.Get("merge_radius_m", &merge_radius_m, Range::NonNegative());
  r.Get("tf_wait_s", &tf_wait_s, Range::NonNegative());
  r.Get("tf_fallback_latest", &tf_fallback_latest);
  r.Get("surface_margin_m", &surface_margin_m, Range::NonNegative());
  r.Get("surface_above_m", &surface_above_m, Range::Positive());
  r.GetChoice("aim", &aim, {"command", "target"});
}

void BridgeConfig::Read(core::ConfigReader& r) {
  r.Get("layout_file", &layout_file);
  r.Get("spin_period_s", &spin_period_s, Range::Between(0.001, 1.0));
  r.Get("state_period_s", &state_period_s, Range::Positive());
  r.Get("world_period_s", &world_period_s, Range::Positive());
  r.Get("master_retry_s", &master_retry_s, Range::Positive());
  r.Get("pick_place_settle_s", &pick_place_settle_s, Range::NonNegative());
  r.Get("subscriber_wait_s", &subscriber_wait_s, Range::NonNegative());
}

void BoxesConfig::Read(core::ConfigReader& r) {
  GetName(r, "boxes_topic", &boxes_topic);
  r.Get("object_count_topic", &object_count_topic);  // "" = off
  if (object_count_topic.find_first_of(" \t\n") != std::string::npos) {
    r.Fail("object_count_topic", "must not contain spaces");
  }
  GetName(r, "depth_topic", &depth_topic);
  GetName(r, "camera_info_topic", &camera_info_topic);
  r.Get("sync_slop_s", &sync_slop_s, Range::NonNegative());
  r.Get("frame_buffer_s", &frame_buffer_s, Range::Positive());
  r.Get("box_wait_s", &box_wait_s, Range::NonNegative());
  r.Get("center_fraction", &center_fraction, Range{0.0, 1.0, true});
  r.Get("min_valid_fraction", &min_valid_fraction, Range::Unit());
  r.Get("min_depth_m", &min_depth_m, Range::NonNegative());
  r.Get("max_depth_m", &max_depth_m, Range::Positive());
  if (max_depth_m <= min_depth_m) r.Fail("max_depth_m", "must be greater than boxes.min_depth_m");
  r.Get("tf_wait_s", &tf_wait_s, Range::NonNegative());
  r.Get("stats_period_s", &stats_period_s, Range::Positive());
  r.Get("log_throttle_s", &log_throttle_s, Range::NonNegative());
  if (auto table = r.OptionalSection("classes")) {
    classes.clear();
    for (const std::string& detector_class : table->Keys()) {
      std::string cls;
      table->Get(detector_class, &cls, Presence::kRequired);
      if (cls.empty()) table->Fail(detector_class, "must name a Housekeep class");
      classes[detector_class] = cls;
    }
    table->Finish();
    if (classes.empty()) r.Fail("classes", "must map at least one detector class");
  }
}

void RvizConfig::Read(core::ConfigReader& r) {
  GetName(r, "belief_topic", &belief_topic);
  GetName(r, "detections_topic", &detections_topic);
  GetName(r, "plan_topic", &plan_topic);
  GetName(r, "plan_markers_topic", &plan_markers_topic);
  GetName(r, "world_topic", &world_topic);
  GetName(r, "memory_topic", &memory_topic);
  r.Get("period_s", &period_s, Range::Positive());
  r.Get("world_period_s", &world_period_s, Range::Positive());
  r.Get("object", &object);  // "" = the plan requests' target
  r.Get("bar_max_height_m", &bar_max_height_m, Range::Positive());
  r.Get("bar_min_height_m", &bar_min_height_m, Range::Positive());
  r.Get("bar_diameter_m", &bar_diameter_m, Range::Positive());
  r.Get("text_height_m", &text_height_m, Range::Positive());
  r.Get("particle_size_m", &particle_size_m, Range::Positive());
  r.Get("detection_size_m", &detection_size_m, Range::Positive());
  r.Get("view_range_m", &view_range_m, Range::NonNegative());
}

void HsrConfig::Read(core::ConfigReader& r) {
  source = r.source();
  core::ReadSection(r, "frames", &frames);
  core::ReadSection(r, "navigation", &navigation);
  core::ReadSection(r, "head", &head);
  core::ReadSection(r, "arm", &arm);
  if (std::find(arm.joints.begin(), arm.joints.end(), head.lift_joint) == arm.joints.end())
    throw core::ConfigError(r.source() + ": key 'head.lift_joint': '" + head.lift_joint +
                            "' must be one of arm.joints (it is commanded through the arm "
                            "controller)");
  core::ReadSection(r, "gripper", &gripper);
  core::ReadSection(r, "perception", &perception);
  core::ReadSection(r, "bridge", &bridge);
  core::ReadSection(r, "boxes", &boxes);
  core::ReadSection(r, "rviz", &rviz);
  r.Ignore("fake_hsr");  // read by coco_fake_hsr (fake_hsr/fake_hsr.h)
}

HsrConfig LoadHsrConfig(const std::string& path) {
  core::ConfigReader r = core::ConfigReader::FromFile(path);
  HsrConfig cfg;
  cfg.Read(r);
  r.Finish();
  return cfg;
}

HsrConfig ParseHsrConfig(const std::string& text, const std::string& source_name) {
  core::ConfigReader r = core::ConfigReader::FromString(text, source_name);
  HsrConfig cfg;
  cfg.Read(r);
  r.Finish();
  return cfg;
}

}  // namespace coco::ros1_bridge
