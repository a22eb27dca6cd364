// coco_ros1_bridge: a ROS 1 Toyota HSR on the same LCM channels as coco_sim.
//
//   coco_ros1_bridge --hsr-config config/hsr.yaml --config config/coco.yaml
//       [--layout FILE] [--lcm-url URL]
//
// ROS_MASTER_URI / ROS_IP come from the environment (docs/hsr.md); ROS remappings
// (name:=other) on the command line are passed to ros::init.
#include <CLI/CLI.hpp>

#include <ros/ros.h>
#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <iostream>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/transport/bus.h"
#include "src/bridge.h"

int main(int argc, char** argv) {
  // ros::init consumes name:=value remappings and __name/__ns; CLI11 sees the rest. Our own
  // transport::Loop handles SIGINT/SIGTERM, so roscpp must not install its handler.
  ros::init(argc, argv, "coco_ros1_bridge", ros::init_options::NoSigintHandler);
  CLI::App app{"coco_ros1_bridge: Toyota HSR (ROS 1) <-> CoCo-TAMP LCM channels"};
  std::string hsr_path = "config/hsr.yaml", layout, url;
  std::string log_level = "info";
  app.add_option("--hsr-config", hsr_path, "ROS names, frames and timings (config/hsr.yaml)");
  coco::core::ConfigOptions copts;  // module config (camera and robot sections)
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--layout", layout, "known layout YAML (overrides bridge.layout_file)");
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_ros1_bridge", log_level);
    coco::ros1_bridge::BridgeOptions opts;
    opts.hsr = coco::ros1_bridge::LoadHsrConfig(hsr_path);
    coco::core::ConfigReader root = coco::core::ConfigReader::FromFiles(copts.files);
    root.FinishSections(coco::core::KnownConfigSections());
    coco::core::ReadSection(root, "camera", &opts.camera);
    coco::core::ReadSection(root, "robot", &opts.robot);
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    if (layout.empty()) layout = opts.hsr.bridge.layout_file;
    opts.known = coco::core::LoadLayout(layout).KnownLayout();
    spdlog::info("layout '{}' from {}: {} rooms, {} surfaces", opts.known.name, layout,
                 opts.known.rooms.size(), opts.known.surfaces.size());

    coco::transport::Bus bus(url);
    coco::transport::Loop loop(&bus);
    coco::transport::Heartbeat heartbeat(&bus, &loop, "coco_ros1_bridge");
    coco::ros1_bridge::Bridge bridge(std::move(opts), &bus, &loop, &heartbeat);
    spdlog::info("LCM on {}; ROS master {}", bus.url(), ros::master::getURI());
    const int rc = loop.Run();
    bridge.Shutdown();
    return rc;
  } catch (const std::exception& e) {
    std::cerr << "coco_ros1_bridge: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
