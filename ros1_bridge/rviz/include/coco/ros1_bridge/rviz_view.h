// What coco_rviz shows, without its transport: the latest layout, belief, target, plan,
// observation and robot state, which topics changed, and the messages to publish now
// (rviz_markers.h draws them). The node only feeds LCM messages in and publishes what
// Tick() / WorldTick() return.
#pragma once

#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <visualization_msgs/MarkerArray.h>

#include <functional>
#include <optional>
#include <string>

#include "coco/core/belief.h"
#include "coco/core/camera.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/ros1_bridge/hsr_config.h"

namespace coco::ros1_bridge {

struct RvizOutputs {
  std::optional<visualization_msgs::MarkerArray> belief, detections, plan_markers, world, memory;
  std::optional<nav_msgs::Path> plan;
};

/// The five latched topics of config/hsr.yaml's rviz section.
class RvizPublishers {
 public:
  RvizPublishers(ros::NodeHandle* nh, const RvizConfig& cfg);
  /// Publishes every message `out` holds.
  void Publish(const RvizOutputs& out);

 private:
  ros::Publisher belief_, detections_, plan_, plan_markers_, world_, memory_;
};

class RvizView {
 public:
  /// A belief as received, read against a layout (throws if it does not fit).
  using BeliefReader = std::function<core::BeliefState(const core::Household& known)>;

  RvizView(HsrConfig hsr, core::CameraConfig camera);

  /// A layout; the same layout again (the bridge repeats it every second) changes nothing.
  void OnWorld(const core::Household& known);
  void OnBelief(BeliefReader read, int64_t seq);
  /// The target of the executor's plan requests (shown unless rviz.object names one).
  void OnTarget(const std::string& target);
  /// Only a solved plan replaces the one shown.
  void OnPlan(const core::Plan& plan);
  void OnObservation(const core::Observation& obs);
  void OnRobotState(const core::RobotState& robot);
  /// The household memory (COCO_MEMORY).
  void OnMemory(const core::MemorySummary& memory);

  /// Every rviz.period_s: the topics whose input changed (the first layout at once).
  RvizOutputs Tick(const ros::Time& now);
  /// Every rviz.world_period_s: a new layout, if there is one.
  std::optional<visualization_msgs::MarkerArray> WorldTick(const ros::Time& now);

 private:
  std::string Object() const;

  HsrConfig hsr_;
  core::CameraConfig cam_;
  std::optional<core::Household> known_;
  std::string known_text_;  // known_ as layout YAML (to tell a new layout from a repeat)
  BeliefReader read_belief_;
  int64_t belief_seq_ = 0;
  std::optional<core::Plan> plan_;
  std::optional<core::Observation> observation_;
  std::optional<core::RobotState> robot_;
  std::optional<core::MemorySummary> memory_;
  std::string target_;
  bool world_dirty_ = false, world_published_ = false, belief_dirty_ = false;
  bool detections_dirty_ = false, plan_dirty_ = false, plan_markers_dirty_ = false;
  bool memory_dirty_ = false;
  int64_t beliefs_ = 0;
};

}  // namespace coco::ros1_bridge
