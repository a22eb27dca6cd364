#include "coco/ros1_bridge/hsr_config.h"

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

void HsrConfig::Read(core::ConfigReader& r) {
  source = r.source();
  core::ReadSection(r, "frames", &frames);
  core::ReadSection(r, "navigation", &navigation);
  core::ReadSection(r, "head", &head);
  core::ReadSection(r, "arm", &arm);
  core::ReadSection(r, "gripper", &gripper);
  core::ReadSection(r, "perception", &perception);
  core::ReadSection(r, "bridge", &bridge);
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
