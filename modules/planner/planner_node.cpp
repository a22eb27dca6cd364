// coco_planner: answers COCO_PLAN_REQUEST with COCO_PLAN, planning against the latest
// COCO_WORLD (known layout) and COCO_BELIEF. Wiring only: planner::PlanService holds the world,
// the belief and the request that waits up to planner.belief_wait_s for a fresh belief.
//
//   coco_planner --config config/coco.yaml [--lcm-url memq://]
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <iostream>

#include "coco/core/cli.h"
#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/planner/service.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco/visibility/bullet_visibility.h"

namespace {

using namespace coco;

int Run(const core::ConfigOptions& copts, const std::string& url) {
  auto root = core::ConfigReader::FromFiles(copts.files);
  planner::PlannerConfig cfg;
  core::CameraConfig camera;
  core::RobotConfig robot;
  core::ReadSection(root, "planner", &cfg);
  core::ReadSection(root, "detect_cost", &cfg.detect_cost);
  core::ReadSection(root, "camera", &camera);
  core::ReadSection(root, "robot", &robot);
  root.FinishSections(core::KnownConfigSections());
  if (core::PrintConfigIfAsked(copts)) return 0;
  planner::PlanService service(cfg, camera, robot, visibility::Factory(camera));

  transport::Bus bus(url);
  transport::Loop loop(&bus);
  transport::Heartbeat heartbeat(&bus, &loop, "coco_planner");
  heartbeat.set_status("waiting", "no COCO_WORLD yet");
  auto poll = [&] {
    if (auto plan = service.Poll(core::MonotonicSeconds())) {
      bus.Publish(transport::kPlan, transport::EncodePlan(*plan, core::NowUtime()));
      heartbeat.set_status("ok", service.status());
    }
  };
  bus.Subscribe<coco_lcm::world_layout_t>(transport::kWorld,
                                          [&](const coco_lcm::world_layout_t& m) {
                                            if (service.SetWorld(transport::DecodeWorld(m)))
                                              heartbeat.set_status("ok", service.status());
                                            poll();
                                          });
  bus.Subscribe<coco_lcm::belief_t>(transport::kBelief, [&](const coco_lcm::belief_t& m) {
    service.SetBelief(
        [m](const core::Household& known) { return transport::DecodeBelief(m, known); });
    poll();
  });
  bus.Subscribe<coco_lcm::plan_request_t>(
      transport::kPlanRequest, [&](const coco_lcm::plan_request_t& m) {
        const core::PlanRequest req = transport::DecodePlanRequest(m);
        if (req.request_id <= 0) throw transport::InvalidMessage("field request_id must be > 0");
        service.Submit(req, core::MonotonicSeconds());
        poll();
      });
  loop.AddTimer(0.02, poll);
  spdlog::info("coco_planner on {}", url.empty() ? "default LCM URL" : url);
  return loop.Run();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_planner: belief-space TAMP planner (PDDL + streams, OMPL, FCL)"};
  std::string url;
  coco::core::ConfigOptions copts;  // sections planner, detect_cost, camera, robot
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_planner");
    return Run(copts, url);
  } catch (const std::exception& e) {
    std::cerr << "coco_planner: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
