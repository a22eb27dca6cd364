// coco_planner: answers COCO_PLAN_REQUEST with COCO_PLAN, planning against the latest
// COCO_WORLD (known layout) and COCO_BELIEF. A request whose belief_seq is newer than the
// belief held waits up to planner.belief_wait_s for it, then plans with the latest one.
//
//   coco_planner --config config/coco.yaml [--lcm-url memq://]
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"
#include <spdlog/spdlog.h>

#include <iostream>
#include <memory>
#include <optional>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/planner/planner.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco/core/episode.h"
#if COCO_HAVE_VISIBILITY
#include "coco/visibility/bullet_visibility.h"
#endif

namespace {

using namespace coco;

int Run(const std::string& config_path, const std::string& url) {
  auto root = core::ConfigReader::FromFile(config_path);
  planner::PlannerConfig cfg;
  core::CameraConfig camera;
  core::RobotConfig robot;
  core::ReadSection(root, "planner", &cfg);
  core::ReadSection(root, "camera", &camera);
  core::ReadSection(root, "robot", &robot);
  root.FinishSections(core::KnownConfigSections());
  {  // Fail at start-up, not at the first COCO_WORLD, on a missing or bad PDDL file.
    const planner::Domain d = planner::LoadDomain(cfg.domain_file);
    planner::LoadStreams(cfg.stream_file, &d);
  }

  transport::Bus bus(url);
  transport::Loop loop(&bus);
  transport::Heartbeat heartbeat(&bus, &loop, "coco_planner");
  heartbeat.set_status("waiting", "no COCO_WORLD yet");

  std::optional<core::Household> known;
  std::string known_yaml;
#if COCO_HAVE_VISIBILITY
  std::unique_ptr<visibility::BulletVisibility> vis;
#endif
  std::unique_ptr<planner::Planner> plan;
  std::optional<core::BeliefState> belief;
  std::optional<coco_lcm::belief_t> raw_belief;  // kept until a world arrives to decode it
  std::optional<core::PlanRequest> pending;
  double pending_since = 0.0;

  auto answer = [&](const core::PlanRequest& req) {
    core::Plan out;
    out.request_id = req.request_id;
    out.belief_seq = belief ? belief->seq : 0;
    planner::PlanResult r;
    if (!plan) {
      r.status = planner::PlanStatus::kInvalidInput;
      r.reason = "no COCO_WORLD received yet";
    } else {
      planner::PlanRequest pr;
      pr.robot = req.robot;
      pr.target_object = req.target_object;
      pr.goal_surface = req.goal_surface;
      if (belief) pr.belief = *belief;
      pr.seed = req.seed;
      pr.time_budget_s = req.time_budget_s;
      r = plan->Solve(pr);
    }
    // planner::PlanStatus codes equal core::PlanStatus (= plan_t constants).
    out.status = static_cast<core::PlanStatus>(r.status.code);
    out.reason = r.reason;
    out.cost = r.total_cost;
    out.planning_time_s = r.planning_time_s;
    out.actions = r.actions;
    bus.Publish(transport::kPlan, transport::EncodePlan(out, core::NowUtime()));
    spdlog::info("request {}: {} ({} actions, cost {:.2f}, {:.3f} s, belief {}){}{}",
                 req.request_id, r.status.asString(), r.actions.size(), r.total_cost,
                 r.planning_time_s, out.belief_seq, r.reason.empty() ? "" : ": ", r.reason);
    heartbeat.set_status("ok", "last request " + std::to_string(req.request_id) + ": " +
                                   r.status.asString());
  };
  auto try_pending = [&](bool force) {
    if (!pending) return;
    const bool fresh = plan && belief && belief->seq >= pending->belief_seq;
    if (!fresh && !force) return;
    if (!fresh)
      spdlog::warn("request {}: belief {} not received within {:.2f} s; planning with {}",
                   pending->request_id, pending->belief_seq, cfg.belief_wait_s,
                   belief ? std::to_string(belief->seq) : std::string("none"));
    const core::PlanRequest req = *pending;
    pending.reset();
    answer(req);
  };

  bus.Subscribe<coco_lcm::world_layout_t>(transport::kWorld, [&](const coco_lcm::world_layout_t& m) {
    core::Household h = transport::DecodeWorld(m);
    std::string yaml = core::LayoutToYaml(h);
    if (plan && yaml == known_yaml) return;
    known = std::move(h);
    known_yaml = std::move(yaml);
    plan.reset();  // it points at the old visibility model
    core::VisibilityModel* vm = nullptr;
#if COCO_HAVE_VISIBILITY
    vis = std::make_unique<visibility::BulletVisibility>(*known, camera);
    vm = vis.get();
#endif
    plan = std::make_unique<planner::Planner>(*known, cfg, camera, robot, vm);
    belief.reset();
    if (raw_belief) {
      try {
        belief = transport::DecodeBelief(*raw_belief, *known);
      } catch (const std::exception& e) {
        spdlog::warn("held belief does not match the new world ({}); waiting for a new one",
                     e.what());
      }
    }
    spdlog::info("world '{}': {} rooms, {} surfaces", known->name, known->rooms.size(),
                 known->surfaces.size());
    heartbeat.set_status("ok", "world " + known->name);
    try_pending(false);
  });
  bus.Subscribe<coco_lcm::belief_t>(transport::kBelief, [&](const coco_lcm::belief_t& m) {
    raw_belief = m;
    if (known) belief = transport::DecodeBelief(m, *known);
    try_pending(false);
  });
  bus.Subscribe<coco_lcm::plan_request_t>(transport::kPlanRequest,
                                          [&](const coco_lcm::plan_request_t& m) {
    core::PlanRequest req = transport::DecodePlanRequest(m);
    if (req.request_id <= 0) throw transport::InvalidMessage("field request_id must be > 0");
    if (pending)
      spdlog::warn("request {} replaces unanswered request {}", req.request_id, pending->request_id);
    pending = std::move(req);
    pending_since = core::MonotonicSeconds();
    try_pending(false);
  });
  loop.AddTimer(0.02, [&] {
    if (pending && core::MonotonicSeconds() - pending_since >= cfg.belief_wait_s) try_pending(true);
  });
  spdlog::info("coco_planner on {}", url.empty() ? "default LCM URL" : url);
  return loop.Run();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_planner: belief-space TAMP planner (PDDL + streams, OMPL, FCL)"};
  std::string config_path = "config/coco.yaml", url;
  app.add_option("--config", config_path, "config file (planner, camera, robot)");
  app.add_option("--lcm-url", url, "LCM provider URL (default: $LCM_DEFAULT_URL)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_planner");
    return Run(config_path, url);
  } catch (const std::exception& e) {
    std::cerr << "coco_planner: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
