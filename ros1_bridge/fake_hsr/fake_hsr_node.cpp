// coco_fake_hsr: the HSR's stock ROS 1 interfaces backed by the simulator's ground truth
// (fake_hsr.h). For tests and for trying the bridge without a robot.
//
//   coco_fake_hsr --scenario config/scenarios/hsr_apartment.yaml
//       [--hsr-config config/hsr.yaml] [--config config/coco.yaml] [--miss-grasps N]
#include <CLI/CLI.hpp>

#include <ros/ros.h>
#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <csignal>
#include <iostream>

#include "coco/core/util.h"
#include "fake_hsr.h"

namespace {
// roscpp handles SIGINT itself; SIGTERM (how scripts stop us) should end the loop the same way.
void OnTerm(int) { ros::requestShutdown(); }
}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "coco_fake_hsr");
  CLI::App app{"coco_fake_hsr: a stand-in Toyota HSR (move_base, head, arm, detections)"};
  std::string scenario, hsr_path = "config/hsr.yaml";
  app.add_option("--scenario", scenario, "household with true objects (layout YAML)")->required();
  app.add_option("--hsr-config", hsr_path,
                 "ROS names (config/hsr.yaml, incl. its fake_hsr section)");
  coco::core::ConfigOptions copts;  // module config (camera, robot, sim sections)
  coco::core::AddConfigOptions(app, &copts);
  int64_t miss_grasps = -1;
  app.add_option("--miss-grasps", miss_grasps,
                 "the next N gripper closes hold nothing (overrides fake_hsr.miss_grasps)")
      ->check(CLI::NonNegativeNumber);
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_fake_hsr");
    coco::ros1_bridge::FakeHsrOptions o;
    o.hsr = coco::ros1_bridge::LoadHsrConfig(hsr_path);
    {
      coco::core::ConfigReader hsr_root = coco::core::ConfigReader::FromFile(hsr_path);
      coco::core::ReadSection(hsr_root, "fake_hsr", &o.fake);
    }
    if (miss_grasps >= 0) o.fake.miss_grasps = miss_grasps;
    coco::core::ConfigReader root = coco::core::ConfigReader::FromFiles(copts.files);
    root.FinishSections(coco::core::KnownConfigSections());
    coco::core::ReadSection(root, "camera", &o.camera);
    coco::core::ReadSection(root, "robot", &o.robot);
    coco::core::ReadSection(root, "sim", &o.sim);
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    o.truth = coco::core::LoadLayout(scenario);
    if (!ros::master::check()) {
      throw std::runtime_error("ROS master at " + ros::master::getURI() +
                               " unreachable (start roscore first)");
    }
    std::signal(SIGTERM, OnTerm);
    coco::ros1_bridge::FakeHsr fake(std::move(o));
    fake.Run();
    spdlog::info("stopped");
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_fake_hsr: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
