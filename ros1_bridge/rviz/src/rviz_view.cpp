#include "coco/ros1_bridge/rviz_view.h"

#include <spdlog/spdlog.h>

#include "coco/ros1_bridge/rviz_markers.h"

namespace coco::ros1_bridge {

RvizPublishers::RvizPublishers(ros::NodeHandle* nh, const RvizConfig& c) {
  using visualization_msgs::MarkerArray;
  belief_ = nh->advertise<MarkerArray>(c.belief_topic, 1, true);
  detections_ = nh->advertise<MarkerArray>(c.detections_topic, 1, true);
  plan_ = nh->advertise<nav_msgs::Path>(c.plan_topic, 1, true);
  plan_markers_ = nh->advertise<MarkerArray>(c.plan_markers_topic, 1, true);
  world_ = nh->advertise<MarkerArray>(c.world_topic, 1, true);
  memory_ = nh->advertise<MarkerArray>(c.memory_topic, 1, true);
}

void RvizPublishers::Publish(const RvizOutputs& o) {
  if (o.belief) belief_.publish(*o.belief);
  if (o.detections) detections_.publish(*o.detections);
  if (o.plan) plan_.publish(*o.plan);
  if (o.plan_markers) plan_markers_.publish(*o.plan_markers);
  if (o.world) world_.publish(*o.world);
  if (o.memory) memory_.publish(*o.memory);
}

RvizView::RvizView(HsrConfig hsr, core::CameraConfig camera) : hsr_(std::move(hsr)), cam_(camera) {}

std::string RvizView::Object() const {
  return hsr_.rviz.object.empty() ? target_ : hsr_.rviz.object;
}

void RvizView::OnWorld(const core::Household& known) {
  std::string text = core::LayoutToYaml(known);
  if (known_ && text == known_text_) return;
  known_ = known;
  known_text_ = std::move(text);
  world_dirty_ = belief_dirty_ = true;
}

void RvizView::OnBelief(BeliefReader read, int64_t seq) {
  read_belief_ = std::move(read);
  belief_seq_ = seq;
  belief_dirty_ = true;
}

void RvizView::OnTarget(const std::string& target) {
  if (target == target_) return;
  target_ = target;
  belief_dirty_ = true;
}

void RvizView::OnPlan(const core::Plan& plan) {
  if (plan.status != core::PlanStatus::kSolved) return;  // the last solved plan stays shown
  plan_ = plan;
  plan_dirty_ = true;
}

void RvizView::OnObservation(const core::Observation& obs) {
  observation_ = obs;
  detections_dirty_ = true;
}

void RvizView::OnRobotState(const core::RobotState& robot) {
  robot_ = robot;
  plan_markers_dirty_ = true;
}

void RvizView::OnMemory(const core::MemorySummary& memory) {
  memory_ = memory;
  memory_dirty_ = true;
}

RvizOutputs RvizView::Tick(const ros::Time& now) {
  RvizOutputs out;
  if (memory_dirty_ && memory_) {
    memory_dirty_ = false;
    out.memory = MemoryMarkers(*memory_, hsr_.rviz, hsr_.frames.map, now);
  }
  const std::string& frame = hsr_.frames.map;
  if (belief_dirty_ && known_ && read_belief_) {
    belief_dirty_ = false;
    try {
      const core::BeliefState b = read_belief_(*known_);
      if (const core::ObjectBelief* o = ObjectToShow(b, Object())) {
        out.belief = BeliefMarkers(*known_, *o, hsr_.rviz, frame, now);
        if (++beliefs_ == 1)
          spdlog::info("first belief published on {} (object '{}', seq {})", hsr_.rviz.belief_topic,
                       o->object, b.seq);
      }
    } catch (const std::exception& e) {
      // A belief from another layout until the new COCO_WORLD arrives.
      spdlog::warn("belief seq {} not shown: {}", belief_seq_, e.what());
    }
  }
  if (detections_dirty_ && observation_) {
    detections_dirty_ = false;
    out.detections = DetectionMarkers(*observation_, Object(), cam_, hsr_.rviz, frame, now);
  }
  if (plan_dirty_ && plan_) {
    plan_dirty_ = false;
    plan_markers_dirty_ = true;
    out.plan = PlanPath(*plan_, frame, now);
  }
  if (plan_markers_dirty_ && (plan_ || robot_)) {
    plan_markers_dirty_ = false;
    out.plan_markers =
        PlanMarkers(plan_ ? *plan_ : core::Plan{}, robot_, cam_, hsr_.rviz, frame, now);
  }
  if (world_dirty_ && !world_published_) out.world = WorldTick(now);  // the first at once
  return out;
}

std::optional<visualization_msgs::MarkerArray> RvizView::WorldTick(const ros::Time& now) {
  if (!known_ || !world_dirty_) return std::nullopt;
  world_dirty_ = false;
  world_published_ = true;
  return WorldMarkers(*known_, hsr_.rviz, hsr_.frames.map, now);
}

}  // namespace coco::ros1_bridge
