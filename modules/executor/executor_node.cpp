// coco_executor: runs fetch episodes over LCM. Listens to COCO_TASK, COCO_PLAN,
// COCO_ACTION_STATUS, COCO_OBSERVATION, COCO_BELIEF, COCO_ROBOT_STATE, COCO_LLM_REPLY;
// publishes COCO_PLAN_REQUEST, COCO_ACTION_CMD, COCO_EPISODE_REPORT (lcm/executor_lcm.h). The
// executor::EpisodeManager starts, resumes and persists (--state) the episodes.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <string>

#include "coco/core/cli.h"
#include "coco/core/util.h"
#include "coco/executor/episode_manager.h"
#include "coco/transport/bus.h"
#include "lcm/executor_lcm.h"

int main(int argc, char** argv) {
  CLI::App app{"coco_executor: plan-execute-observe-replan episodes over LCM"};
  std::string url, state = "build/state/executor.json";
  coco::core::ConfigOptions copts;
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--state", state, "episode state file (\"\" = none)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_executor");
    auto root = coco::core::ConfigReader::FromFiles(copts.files);
    coco::executor::ExecutorConfig cfg;
    coco::core::ReadSection(root, "executor", &cfg);
    root.FinishSections(coco::core::KnownConfigSections());
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    coco::transport::Bus bus(url);
    coco::transport::Loop loop(&bus);
    coco::transport::Heartbeat heartbeat(&bus, &loop, "coco_executor");
    coco::executor::LcmPort port(&bus);
    coco::executor::EpisodeManager manager(cfg, &port, state);
    coco::executor::Wire(&bus, &manager);
    loop.AddTimer(0.2, [&] {  // timeouts and re-sends; a state file that cannot be written
      manager.Tick(coco::core::MonotonicSeconds());
      heartbeat.set_status(manager.durable() ? "ok" : "degraded", manager.durability());
    });
    spdlog::info("ready on {}", bus.url());
    return loop.Run();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return coco::core::ExitCodeFor(e);
  }
}
