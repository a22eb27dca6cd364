// coco_rviz: the stack's state as RViz topics (docs/hsr.md, "RViz").
//
//   coco_rviz [--hsr-config config/hsr.yaml] [--config config/coco.yaml] [--lcm-url URL]
//             [--log-level info] [name:=new]
//
//   LCM in : COCO_WORLD, COCO_BELIEF, COCO_PLAN_REQUEST (the target), COCO_PLAN,
//            COCO_OBSERVATION, COCO_ROBOT_STATE
//   ROS out: rviz.belief_topic, rviz.detections_topic, rviz.plan_markers_topic,
//            rviz.world_topic (visualization_msgs/MarkerArray) and rviz.plan_topic
//            (nav_msgs/Path), all latched, in frames.map (rviz_markers.h says what is drawn)
//
// A topic is republished when its input changed, at most once per rviz.period_s (a new layout
// at most once per rviz.world_period_s; the bridge's repeats of the same layout are ignored). It only publishes: nothing goes back to LCM. It waits for the
// ROS master at start; like coco_boxes_to_detections it does not re-register after a master
// restart (restart it with the master).
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"
#include <ros/ros.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <csignal>
#include <iostream>
#include <optional>
#include <thread>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco/ros1_bridge/rviz_markers.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::ros1_bridge {
namespace {

class RvizNode {
 public:
  RvizNode(HsrConfig hsr, core::CameraConfig cam, transport::Bus* bus, transport::Loop* loop)
      : hsr_(std::move(hsr)), cam_(cam) {
    const RvizConfig& c = hsr_.rviz;
    belief_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(c.belief_topic, 1, true);
    detections_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(c.detections_topic, 1, true);
    plan_pub_ = nh_.advertise<nav_msgs::Path>(c.plan_topic, 1, true);
    plan_markers_pub_ =
        nh_.advertise<visualization_msgs::MarkerArray>(c.plan_markers_topic, 1, true);
    world_pub_ = nh_.advertise<visualization_msgs::MarkerArray>(c.world_topic, 1, true);
    using namespace transport;
    bus->Subscribe<coco_lcm::world_layout_t>(
        kWorld, [this](const coco_lcm::world_layout_t& m) {
          // The bridge republishes the same layout every second: redraw only a new one.
          core::Household h = DecodeWorld(m);
          std::string text = core::LayoutToYaml(h);
          if (known_ && text == known_text_) return;
          known_ = std::move(h);
          known_text_ = std::move(text);
          world_dirty_ = belief_dirty_ = true;
        });
    bus->Subscribe<coco_lcm::belief_t>(kBelief, [this](const coco_lcm::belief_t& m) {
      belief_msg_ = m;
      belief_dirty_ = true;
    });
    bus->Subscribe<coco_lcm::plan_request_t>(kPlanRequest,
                                             [this](const coco_lcm::plan_request_t& m) {
                                               if (m.target_object != target_) {
                                                 target_ = m.target_object;
                                                 belief_dirty_ = true;
                                               }
                                             });
    bus->Subscribe<coco_lcm::plan_t>(kPlan, [this](const coco_lcm::plan_t& m) {
      core::Plan p = DecodePlan(m);
      if (p.status != core::PlanStatus::kSolved) return;  // the last solved plan stays shown
      plan_ = std::move(p);
      plan_dirty_ = true;
    });
    bus->Subscribe<coco_lcm::observation_t>(kObservation, [this](const coco_lcm::observation_t& m) {
      observation_ = DecodeObservation(m);
      detections_dirty_ = true;
    });
    bus->Subscribe<coco_lcm::robot_state_t>(kRobotState, [this](const coco_lcm::robot_state_t& m) {
      robot_ = DecodeRobotState(m);
      plan_markers_dirty_ = true;
    });
    loop->AddTimer(c.period_s, [this] { Publish(); });
    loop->AddTimer(c.world_period_s, [this] { PublishWorld(); });
  }

 private:
  std::string Object() const { return hsr_.rviz.object.empty() ? target_ : hsr_.rviz.object; }

  void Publish() {
    const std::string& frame = hsr_.frames.map;
    const ros::Time now = ros::Time::now();
    if (belief_dirty_ && known_ && belief_msg_) {
      belief_dirty_ = false;
      try {
        const core::BeliefState b = transport::DecodeBelief(*belief_msg_, *known_);
        if (const core::ObjectBelief* o = ObjectToShow(b, Object())) {
          belief_pub_.publish(BeliefMarkers(*known_, *o, hsr_.rviz, frame, now));
          if (++beliefs_ == 1)
            spdlog::info("first belief published on {} (object '{}', seq {})",
                         hsr_.rviz.belief_topic, o->object, b.seq);
        }
      } catch (const std::exception& e) {
        // A belief from another layout until the new COCO_WORLD arrives.
        spdlog::warn("belief seq {} not shown: {}", belief_msg_->seq, e.what());
      }
    }
    if (detections_dirty_ && observation_) {
      detections_dirty_ = false;
      detections_pub_.publish(DetectionMarkers(*observation_, Object(), cam_, hsr_.rviz, frame, now));
    }
    if (plan_dirty_ && plan_) {
      plan_dirty_ = false;
      plan_markers_dirty_ = true;
      plan_pub_.publish(PlanPath(*plan_, frame, now));
    }
    if (plan_markers_dirty_ && (plan_ || robot_)) {
      plan_markers_dirty_ = false;
      plan_markers_pub_.publish(PlanMarkers(plan_ ? *plan_ : core::Plan{}, robot_, cam_, hsr_.rviz,
                                            frame, now));
    }
    if (world_dirty_ && !world_published_) PublishWorld();  // the first at once
  }

  // A new layout: at most once per world_period_s.
  void PublishWorld() {
    if (!known_ || !world_dirty_) return;
    world_dirty_ = false;
    world_published_ = true;
    world_pub_.publish(WorldMarkers(*known_, hsr_.rviz, hsr_.frames.map, ros::Time::now()));
  }

  HsrConfig hsr_;
  core::CameraConfig cam_;
  ros::NodeHandle nh_;
  ros::Publisher belief_pub_, detections_pub_, plan_pub_, plan_markers_pub_, world_pub_;
  std::optional<core::Household> known_;
  std::string known_text_;  // known_ as layout YAML (to tell a new layout from a repeat)
  std::optional<coco_lcm::belief_t> belief_msg_;
  std::optional<core::Plan> plan_;
  std::optional<core::Observation> observation_;
  std::optional<core::RobotState> robot_;
  std::string target_;
  bool world_dirty_ = false, world_published_ = false, belief_dirty_ = false;
  bool detections_dirty_ = false, plan_dirty_ = false, plan_markers_dirty_ = false;
  int64_t beliefs_ = 0;
};

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

}  // namespace
}  // namespace coco::ros1_bridge

int main(int argc, char** argv) {
  // ros::init consumes name:=value remappings; transport::Loop handles SIGINT/SIGTERM.
  ros::init(argc, argv, "coco_rviz", ros::init_options::NoSigintHandler);
  CLI::App app{"coco_rviz: belief, particles, detections and plan as RViz topics"};
  std::string hsr_path = "config/hsr.yaml", coco_path = "config/coco.yaml", url;
  std::string log_level = "info";
  app.add_option("--hsr-config", hsr_path, "frames and the rviz section (config/hsr.yaml)");
  app.add_option("--config", coco_path, "module config (the camera section: frustums)");
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_rviz", log_level);
    coco::ros1_bridge::HsrConfig hsr = coco::ros1_bridge::LoadHsrConfig(hsr_path);
    coco::core::ConfigReader root = coco::core::ConfigReader::FromFile(coco_path);
    root.FinishSections(coco::core::KnownConfigSections());
    coco::core::CameraConfig cam;
    coco::core::ReadSection(root, "camera", &cam);
    // Until the master answers, SIGINT/SIGTERM end the wait (the loop's handler is not set yet).
    std::signal(SIGINT, coco::ros1_bridge::OnSignal);
    std::signal(SIGTERM, coco::ros1_bridge::OnSignal);
    bool said = false;
    while (!coco::ros1_bridge::g_stop && !ros::master::check()) {
      if (!said) spdlog::warn("waiting for the ROS master at {}", ros::master::getURI());
      said = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    if (coco::ros1_bridge::g_stop) return 0;
    coco::transport::Bus bus(url);
    coco::transport::Loop loop(&bus);
    coco::transport::Heartbeat heartbeat(&bus, &loop, "coco_rviz");
    coco::ros1_bridge::RvizNode node(hsr, cam, &bus, &loop);
    spdlog::info("LCM on {}; ROS master {}; publishing {}, {}, {}, {}, {} in '{}'", bus.url(),
                 ros::master::getURI(), hsr.rviz.belief_topic, hsr.rviz.detections_topic,
                 hsr.rviz.plan_topic, hsr.rviz.plan_markers_topic, hsr.rviz.world_topic,
                 hsr.frames.map);
    const int rc = loop.Run();
    ros::shutdown();
    spdlog::info("stopped");
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "coco_rviz: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
