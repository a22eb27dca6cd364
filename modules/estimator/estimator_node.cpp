// coco_estimator: the hierarchical Bayes filter (estimator::Session) behind LCM. Subscribes
// COCO_WORLD, COCO_TASK, COCO_OBSERVATION, COCO_LLM_REPLY; publishes COCO_LLM_REQUEST (re-asked
// until answered) and COCO_BELIEF (after every change and periodically). Wiring only: the
// Session owns the belief, and its snapshot (written after every change) is restored on start.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "coco/core/cli.h"
#include "coco/core/util.h"
#include "coco/estimator/session.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco/visibility/bullet_visibility.h"
#include "coco_lcm/task_t.hpp"

using namespace coco;
namespace est = coco::estimator;

int main(int argc, char** argv) {
  CLI::App app{"coco_estimator: hierarchical Bayes filter over rooms, surfaces and poses"};
  std::string config_path = "config/coco.yaml", url, method, log_level = "info";
  std::string snapshot_path = "build/state/estimator.snapshot";
  app.add_option("--config", config_path, "config file (YAML)");
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--snapshot", snapshot_path, "belief snapshot file (written after every update)");
  app.add_option("--method", method, "override estimator.method");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    core::InitLogging("coco_estimator", log_level);
    const est::ProcessConfig pc = est::LoadProcessConfig(config_path, method);
    const est::EstimatorConfig& cfg = pc.estimator;
    est::Session session(cfg, pc.camera, est::SessionSeed(cfg, pc.base_seed),
                         visibility::Factory(pc.camera), core::NowUtime());
    if (std::string bytes; core::ReadFile(snapshot_path, &bytes))
      session.SetPendingSnapshot(bytes, snapshot_path);

    transport::Bus bus(url);
    transport::Loop loop(&bus);
    transport::Heartbeat heartbeat(&bus, &loop, "coco_estimator");
    heartbeat.set_status("ok", session.detail());
    auto publish_belief = [&] {  // the summary the in-process harness hands the planner
      if (!session.ready()) return;
      bus.Publish(transport::kBelief,
                  transport::EncodeBelief(session.estimator()->Export(cfg.summary_particles),
                                          *session.household(), core::NowUtime(), 1 << 20));
    };
    auto send_pending = [&] {
      for (const auto& o : session.Pending())
        bus.Publish(transport::kLlmRequest,
                    transport::EncodeLlmRequest(o.query, o.request_id, "coco_estimator",
                                                core::NowUtime()));
    };
    auto after = [&] {
      if (session.CommitChanges(snapshot_path)) publish_belief();
      send_pending();
      heartbeat.set_status(session.ready() ? "ok" : "waiting", session.detail());
    };
    using transport::kWorld, transport::kTask, transport::kObservation, transport::kLlmReply;
    bus.Subscribe<coco_lcm::world_layout_t>(kWorld, [&](const coco_lcm::world_layout_t& m) {
      session.SetWorld(transport::DecodeWorld(m));
      after();
    });
    bus.Subscribe<coco_lcm::task_t>(kTask, [&](const coco_lcm::task_t& m) {
      if (m.target_object.empty()) throw transport::InvalidMessage("task_t.target_object: empty");
      session.SetTask({m.target_object}, m.episode_id);
      after();
    });
    bus.Subscribe<coco_lcm::observation_t>(kObservation, [&](const coco_lcm::observation_t& m) {
      session.OnObservation(transport::DecodeObservation(m));  // throws naming the field
      after();
    });
    bus.Subscribe<coco_lcm::llm_reply_t>(kLlmReply, [&](const coco_lcm::llm_reply_t& m) {
      if (m.status == coco_lcm::llm_reply_t::ERROR) {
        spdlog::warn("LLM request {} failed ({}); it will be re-asked", m.request_id, m.reason);
        return;
      }
      if (m.kind < 1 || m.kind > 5) return;  // not a kind this node asks (embeddings)
      session.OnAnswer(m.request_id, static_cast<est::QueryKind>(m.kind), m.object, m.other_object,
                       transport::DecodeLlmAnswer(m));
      after();
    });
    loop.AddTimer(cfg.node_resend_period_s, send_pending);
    loop.AddTimer(cfg.node_publish_period_s, publish_belief);
    spdlog::info("coco_estimator: method {}, snapshot {}, lcm {}", cfg.method, snapshot_path,
                 bus.url());
    return loop.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coco_estimator: %s\n", e.what());
    return core::ExitCodeFor(e);
  }
}
