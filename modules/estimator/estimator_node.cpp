// coco_estimator: the hierarchical Bayes filter (coco_estimator library, estimator::Session)
// behind LCM. Subscribes COCO_WORLD, COCO_TASK, COCO_OBSERVATION, COCO_LLM_REPLY; publishes
// COCO_LLM_REQUEST (priors, similarities, toggles, LGBU; re-asked until answered) and
// COCO_BELIEF (after every change and periodically). The belief is snapshotted after every
// change and restored on start.
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/estimator/session.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/llm_request_t.hpp"
#include "coco_lcm/task_t.hpp"
#ifdef COCO_HAVE_BULLET_VISIBILITY
#include "coco/visibility/bullet_visibility.h"
#endif

namespace est = coco::estimator;
namespace core = coco::core;
namespace transport = coco::transport;

namespace {

// Built without sim/visibility: core::FrustumVisibility (no occlusion), logged loudly.
est::Session::VisibilityFactory MakeVisibility(const core::CameraConfig& cam) {
  return [cam](const core::Household& known) -> std::unique_ptr<core::VisibilityModel> {
#ifdef COCO_HAVE_BULLET_VISIBILITY
    return std::make_unique<coco::visibility::BulletVisibility>(known, cam);
#else
    spdlog::warn("coco_estimator built without sim/visibility: no occlusion in visibility");
    return std::make_unique<core::FrustumVisibility>(cam);
#endif
  };
}

coco_lcm::llm_request_t EncodeRequest(const est::Session::Outgoing& o) {
  coco_lcm::llm_request_t m;
  m.utime = core::NowUtime();
  m.request_id = o.request_id;
  m.requester = "coco_estimator";
  m.kind = static_cast<int8_t>(o.query.kind);
  m.object = o.query.object;
  m.other_object = o.query.other_object;
  m.options = o.query.options;
  m.num_options = static_cast<int32_t>(m.options.size());
  m.context = o.query.context;
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_estimator: hierarchical Bayes filter over rooms, surfaces and poses"};
  std::string config_path = "config/coco.yaml";
  std::string url;
  std::string snapshot_path = "build/state/estimator.snapshot";
  std::string method;
  std::string log_level = "info";
  app.add_option("--config", config_path, "config file (YAML)");
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--snapshot", snapshot_path, "belief snapshot file (written after every update)");
  app.add_option("--method", method, "override estimator.method");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  COCO_CLI_PARSE(app, argc, argv);

  try {
    core::InitLogging("coco_estimator", log_level);
    auto root = core::ConfigReader::FromFile(config_path);
    est::EstimatorConfig cfg;
    core::ReadSection(root, "estimator", &cfg);
    core::CameraConfig cam;
    core::ReadSection(root, "camera", &cam);
    uint64_t base_seed = 1;
    root.Get("seed", &base_seed);
    root.FinishSections(core::KnownConfigSections());
    if (!method.empty()) {
      est::ParseMethod(method);  // throws listing the valid names
      cfg.method = method;
    }
    const uint64_t seed = cfg.seed > 0 ? static_cast<uint64_t>(cfg.seed)
                                       : core::DeriveSeed(base_seed,
                                                          "estimator");

    est::Session session(cfg, cam, seed, MakeVisibility(cam), core::NowUtime());
    std::string bytes;
    if (core::ReadFile(snapshot_path, &bytes)) session.SetPendingSnapshot(bytes, snapshot_path);

    transport::Bus bus(url);
    transport::Loop loop(&bus);
    transport::Heartbeat heartbeat(&bus, &loop, "coco_estimator");
    heartbeat.set_status("ok", session.detail());

    auto publish_belief = [&] {
      if (!session.ready()) return;
      // The same summary the in-process runner hands the planner (heaviest first, weights
      // renormalised within it), so both paths plan on identical beliefs.
      const auto belief = session.estimator()->Export(cfg.summary_particles);
      bus.Publish(transport::kBelief,
                  transport::EncodeBelief(belief, *session.household(), core::NowUtime(), 1 << 20));
    };
    auto send_pending = [&] {
      for (const auto& o : session.Pending()) bus.Publish(transport::kLlmRequest, EncodeRequest(o));
    };
    auto after = [&](bool send) {
      if (session.TakeChanges() > 0 && session.ready()) {
        const std::filesystem::path p(snapshot_path);
        if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
        core::WriteFileAtomic(snapshot_path, session.estimator()->Snapshot());
        publish_belief();
      }
      if (send) send_pending();
      heartbeat.set_status(session.ready() ? "ok" : "waiting", session.detail());
    };

    bus.Subscribe<coco_lcm::world_layout_t>(transport::kWorld,
                                            [&](const coco_lcm::world_layout_t& m) {
                                              session.SetWorld(transport::DecodeWorld(m));
                                              after(true);
                                            });
    bus.Subscribe<coco_lcm::task_t>(transport::kTask, [&](const coco_lcm::task_t& m) {
      if (m.target_object.empty()) throw transport::InvalidMessage("task_t.target_object: empty");
      session.SetTask({m.target_object}, m.episode_id);
      after(true);
    });
    bus.Subscribe<coco_lcm::observation_t>(
        transport::kObservation, [&](const coco_lcm::observation_t& m) {
          const core::Observation obs = transport::DecodeObservation(m);
          try {
            const auto rep = session.OnObservation(obs);
            if (rep && rep->status == est::UpdateStatus::kDuplicate)
              spdlog::info("observation of command {} already applied; ignored", obs.command_id);
          } catch (const std::invalid_argument& e) {
            std::string what = e.what();
            const std::string prefix = "observation: ";
            if (what.rfind(prefix, 0) == 0) what = what.substr(prefix.size());
            throw transport::InvalidMessage("observation_t." + what);
          }
          after(true);
        });
    bus.Subscribe<coco_lcm::llm_reply_t>(transport::kLlmReply, [&](const coco_lcm::llm_reply_t& m) {
      if (m.status == coco_lcm::llm_reply_t::ERROR) {
        spdlog::warn("LLM request {} failed ({}); it will be re-asked", m.request_id, m.reason);
        return;
      }
      if (m.kind < 1 || m.kind > 5) return;  // not a kind this node asks
      est::LlmAnswer a;
      a.distribution = m.distribution;
      a.options = m.options;
      a.value = m.value;
      try {
        session.OnAnswer(m.request_id, static_cast<est::QueryKind>(m.kind), m.object,
                         m.other_object, a);
      } catch (const std::invalid_argument& e) {
        throw transport::InvalidMessage(std::string("llm_reply_t: ") + e.what());
      }
      after(true);
    });
    loop.AddTimer(cfg.node_resend_period_s, send_pending);
    loop.AddTimer(cfg.node_publish_period_s, publish_belief);
    spdlog::info("coco_estimator: method {}, snapshot {}, lcm {}", cfg.method, snapshot_path,
                 bus.url());
    return loop.Run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "coco_estimator: %s\n", e.what());
    return coco::core::ExitCodeFor(e);
  }
}
