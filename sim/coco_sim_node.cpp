// coco_sim: the headless simulator as a process. Publishes what a real robot would publish
// (never ground truth): COCO_WORLD (the known layout, periodically for late joiners),
// COCO_ROBOT_STATE, COCO_ACTION_STATUS and COCO_OBSERVATION; executes COCO_ACTION_CMD.
// Simulation control: COCO_SIM_SCENARIO loads another household without a restart.
//
//   coco_sim --config config/coco.yaml --layout config/scenarios/hsr_apartment.yaml
//            [--lcm-url URL] [--state FILE]   (FILE: the household a restart comes back to)
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <iostream>
#include <memory>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/sim_node/sim_node.h"
#include "coco/simulator/simulator.h"
#include "coco/transport/bus.h"

namespace {

using namespace coco;

int Run(const core::ConfigOptions& copts, std::string layout_path, const std::string& url,
        const std::string& state_path) {
  auto root = core::ConfigReader::FromFiles(copts.files);
  uint64_t seed = 1;
  root.Get("seed", &seed);
  sim::SimConfig cfg;
  core::CameraConfig camera;
  core::RobotConfig robot;
  core::ReadSection(root, "sim", &cfg);
  core::ReadSection(root, "camera", &camera);
  core::ReadSection(root, "robot", &robot);
  root.FinishSections(core::KnownConfigSections());
  if (core::PrintConfigIfAsked(copts)) return 0;

  if (const auto restored = sim_node::SimNode::ReadScenarioState(state_path)) {
    spdlog::info("restored scenario {} ('{}') from {}", restored->request_id, restored->layout_name,
                 state_path);
    layout_path = restored->layout_path;  // the household it was in before the restart
  }
  const core::Household truth = core::LoadLayout(layout_path);
  sim::Simulator simulator(truth, cfg, camera, robot, core::DeriveSeed(seed, "sim"));
  transport::Bus bus(url);
  transport::Loop loop(&bus);
  transport::Heartbeat heartbeat(&bus, &loop, "coco_sim");
  sim_node::SimNode node(&simulator, &bus, camera);
  node.set_realtime_factor(cfg.realtime_factor);
  // New households on COCO_SIM_SCENARIO (soak tests): same config; the seed is derived from
  // the household's name so a household behaves the same whenever it is loaded.
  node.EnableScenarios(
      [&](const core::Household& h) {
        return std::make_unique<sim::Simulator>(h, cfg, camera, robot,
                                                core::DeriveSeed(seed, "sim:" + h.name));
      },
      state_path);
  loop.AddTimer(cfg.world_period_s, [&] { node.PublishWorld(); });
  loop.AddTimer(cfg.robot_state_period_s, [&] { node.PublishRobotState(); });
  node.PublishWorld();
  node.PublishRobotState();
  spdlog::info("{}: {} rooms, {} surfaces, {} objects; LCM {}", truth.name, truth.rooms.size(),
               truth.surfaces.size(), truth.objects.size(), url.empty() ? "(default)" : url);
  return loop.Run();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_sim: headless Bullet simulator of a household and an HSR-like robot"};
  std::string layout, url;
  coco::core::ConfigOptions copts;  // seed, sim, camera, robot sections
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--layout", layout, "layout YAML with ground-truth objects")->required();
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  std::string state;
  app.add_option("--state", state,
                 "scenario state: a restart comes back to the household last loaded");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_sim");
    return Run(copts, layout, url, state);
  } catch (const std::exception& e) {
    std::cerr << "coco_sim: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
