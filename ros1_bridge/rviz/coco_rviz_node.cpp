// coco_rviz: the stack's state as RViz topics (docs/hsr.md, "RViz").
//
//   coco_rviz [--hsr-config FILE] [--config FILE] [--lcm-url URL] [name:=new]
//   LCM in : COCO_WORLD, COCO_BELIEF, COCO_PLAN_REQUEST (the target), COCO_PLAN,
//            COCO_OBSERVATION, COCO_ROBOT_STATE, COCO_MEMORY
//   ROS out: rviz.belief_topic, rviz.detections_topic, rviz.plan_markers_topic,
//            rviz.world_topic, rviz.memory_topic (visualization_msgs/MarkerArray) and
//            rviz.plan_topic (nav_msgs/Path), all latched, in frames.map (rviz_markers.h says what
//            is drawn)
//
// What is republished when: rviz_view.h. Nothing goes back to LCM. It waits for the ROS master
// at start and, like coco_boxes_to_detections, does not re-register after a master restart.
#include <ros/ros.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>

#include "coco/core/cli.h"
#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco/ros1_bridge/ros_master.h"
#include "coco/ros1_bridge/rviz_view.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::ros1_bridge {
namespace {

// Wiring only: LCM messages into the RvizView, its outputs onto latched ROS topics.
void Wire(const HsrConfig& hsr, RvizView* view, ros::NodeHandle* nh, transport::Bus* bus,
          transport::Loop* loop) {
  const RvizConfig& c = hsr.rviz;
  auto out = std::make_shared<RvizPublishers>(nh, c);
  using namespace transport;
  namespace L = coco_lcm;
  bus->Subscribe<L::world_layout_t>(kWorld, [=](const auto& m) { view->OnWorld(DecodeWorld(m)); });
  bus->Subscribe<L::belief_t>(kBelief, [=](const auto& m) {
    view->OnBelief([m](const core::Household& known) { return DecodeBelief(m, known); }, m.seq);
  });
  bus->Subscribe<L::plan_request_t>(kPlanRequest,
                                    [=](const auto& r) { view->OnTarget(r.target_object); });
  bus->Subscribe<L::plan_t>(kPlan, [=](const auto& m) { view->OnPlan(DecodePlan(m)); });
  bus->Subscribe<L::observation_t>(
      kObservation, [=](const auto& o) { view->OnObservation(DecodeObservation(o)); });
  bus->Subscribe<L::memory_t>(kMemory, [=](const auto& m) { view->OnMemory(DecodeMemory(m)); });
  bus->Subscribe<L::robot_state_t>(kRobotState,
                                   [=](const auto& m) { view->OnRobotState(DecodeRobotState(m)); });
  loop->AddTimer(c.period_s, [=] { out->Publish(view->Tick(ros::Time::now())); });
  loop->AddTimer(c.world_period_s, [=] {
    RvizOutputs o;
    o.world = view->WorldTick(ros::Time::now());
    out->Publish(o);
  });
}

}  // namespace
}  // namespace coco::ros1_bridge

int main(int argc, char** argv) {
  // ros::init consumes name:=value remappings; transport::Loop handles SIGINT/SIGTERM.
  ros::init(argc, argv, "coco_rviz", ros::init_options::NoSigintHandler);
  CLI::App app{"coco_rviz: belief, particles, detections and plan as RViz topics"};
  std::string hsr_path = "config/hsr.yaml", url, log_level = "info";
  app.add_option("--hsr-config", hsr_path, "frames and the rviz section (config/hsr.yaml)");
  coco::core::ConfigOptions copts;  // module config (the camera section: frustums)
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_rviz", log_level);
    coco::ros1_bridge::HsrConfig hsr = coco::ros1_bridge::LoadHsrConfig(hsr_path);
    coco::core::CameraConfig cam;  // the camera section: frustums
    auto root = coco::core::ConfigReader::FromFiles(copts.files);
    root.FinishSections(coco::core::KnownConfigSections());
    coco::core::ReadSection(root, "camera", &cam);
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    if (!coco::ros1_bridge::WaitForRosMaster()) return 0;  // a signal before the master
    coco::transport::Bus bus(url);
    coco::transport::Loop loop(&bus);
    coco::transport::Heartbeat heartbeat(&bus, &loop, "coco_rviz");
    ros::NodeHandle nh;
    coco::ros1_bridge::RvizView view(hsr, cam);
    coco::ros1_bridge::Wire(hsr, &view, &nh, &bus, &loop);
    spdlog::info("LCM on {}; ROS master {}; publishing {} and the other rviz topics in '{}'",
                 bus.url(), ros::master::getURI(), hsr.rviz.belief_topic, hsr.frames.map);
    const int rc = loop.Run();
    ros::shutdown();
    spdlog::info("stopped");
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "coco_rviz: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
