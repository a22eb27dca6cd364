// coco_estimator: the hierarchical Bayes filter (estimator::Session) and its household memory
// behind LCM (lcm/estimator_server.h has the channels). Wiring only: the Session owns the
// belief and the memory, and their snapshot (written after every change) is restored on start.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>

#include "coco/core/cli.h"
#include "coco/core/util.h"
#include "coco/estimator/session.h"
#include "coco/transport/bus.h"
#include "coco/visibility/bullet_visibility.h"
#include "lcm/estimator_server.h"

using namespace coco;
namespace est = coco::estimator;

int main(int argc, char** argv) {
  CLI::App app{"coco_estimator: hierarchical Bayes filter over rooms, surfaces and poses"};
  std::string url, method, log_level = "info";
  std::string snapshot_path = "build/state/estimator.snapshot";
  core::ConfigOptions copts;
  core::AddConfigOptions(app, &copts);
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--snapshot", snapshot_path,
                 "belief and memory snapshot (written after every change)");
  app.add_option("--method", method, "override estimator.method");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    core::InitLogging("coco_estimator", log_level);
    const est::ProcessConfig pc = est::LoadProcessConfig(copts.files, method);
    if (core::PrintConfigIfAsked(copts)) return 0;
    const est::EstimatorConfig& cfg = pc.estimator;
    est::Session session(cfg, pc.camera, est::SessionSeed(cfg, pc.base_seed),
                         visibility::Factory(pc.camera), core::NowUtime());
    if (std::string bytes; core::ReadFile(snapshot_path, &bytes))
      session.SetPendingSnapshot(bytes, snapshot_path);
    transport::Bus bus(url);
    transport::Loop loop(&bus);
    transport::Heartbeat heartbeat(&bus, &loop, "coco_estimator");
    est::EstimatorServer server(&session, cfg, snapshot_path, &bus, &loop, &heartbeat);
    spdlog::info("coco_estimator: method {}, memory {}, snapshot {}, lcm {}", cfg.method,
                 cfg.memory.enabled ? "on" : "off", snapshot_path, bus.url());
    return loop.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coco_estimator: %s\n", e.what());
    return core::ExitCodeFor(e);
  }
}
