// coco_boxes_to_detections: darknet_ros boxes + the HSR's registered depth image ->
// coco_ros_msgs/DetectionArray in the map frame, for coco_ros1_bridge (docs/hsr.md).
//
//   coco_boxes_to_detections [--hsr-config config/hsr.yaml] [--log-level info] [name:=new]
//   coco_boxes_to_detections --list-topics [--with-images]   # for rosbag record; no ROS
//
// Logs go to stderr; stdout carries only --list-topics output.
#include <CLI/CLI.hpp>

#include <ros/ros.h>
#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <atomic>
#include <csignal>
#include <iostream>
#include <thread>

#include "coco/core/util.h"
#include "coco/ros1_bridge/boxes.h"
#include "coco/ros1_bridge/ros_master.h"
#include "src/boxes_node.h"

namespace {
void OnSignal(int) { ros::requestShutdown(); }
}  // namespace

int main(int argc, char** argv) {
  // ros::init consumes name:=value remappings; SIGINT and SIGTERM both stop the node.
  ros::init(argc, argv, "coco_boxes_to_detections", ros::init_options::NoSigintHandler);
  CLI::App app{"coco_boxes_to_detections: darknet_ros boxes + depth -> coco_ros_msgs detections"};
  std::string hsr_path = "config/hsr.yaml", log_level = "info";
  bool list_topics = false, with_images = false;
  app.add_option("--hsr-config", hsr_path, "topics, frames, the boxes section (config/hsr.yaml)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  app.add_flag("--list-topics", list_topics,
               "print the bridge's and this node's ROS topics (for rosbag record) and exit");
  app.add_flag("--with-images", with_images, "--list-topics: add the depth image and camera_info");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_boxes_to_detections", log_level);
    coco::ros1_bridge::HsrConfig cfg = coco::ros1_bridge::LoadHsrConfig(hsr_path);
    if (list_topics) {
      for (const auto& t : coco::ros1_bridge::RecordTopics(cfg, with_images)) {
        std::cout << t << "\n";
      }
      return 0;
    }
    if (!coco::ros1_bridge::WaitForRosMaster()) return 0;  // a signal before the master
    std::signal(SIGINT, OnSignal);                         // from now on a signal stops ros::spin
    std::signal(SIGTERM, OnSignal);
    coco::ros1_bridge::BoxesNode node(std::move(cfg));
    spdlog::info("ready (ROS master {})", ros::master::getURI());
    ros::spin();
    spdlog::info("stopped; {}", node.Summary());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_boxes_to_detections: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
