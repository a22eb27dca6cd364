#include "coco/stack/in_process.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <deque>
#include <stdexcept>
#include <variant>

#include "coco/estimator/session.h"
#include "coco/executor/episode_manager.h"
#include "coco/executor/narrator.h"
#include "coco/llm/gateway.h"
#include "coco/planner/service.h"
#include "coco/simulator/simulator.h"
#include "coco/visibility/bullet_visibility.h"

namespace coco::stack {

StackConfig StackConfig::Load(const std::string& path) {
  StackConfig c;
  core::ConfigReader root = core::ConfigReader::FromFile(path);
  root.Get("seed", &c.seed);
  core::ReadSection(root, "camera", &c.camera);
  core::ReadSection(root, "robot", &c.robot);
  core::ReadSection(root, "estimator", &c.estimator);
  core::ReadSection(root, "planner", &c.planner);
  core::ReadSection(root, "sim", &c.sim);
  core::ReadSection(root, "executor", &c.executor);
  core::ReadSection(root, "llm", &c.llm);
  root.FinishSections(core::KnownConfigSections());
  return c;
}

AnswerFn GatewayAnswers(llm::Gateway* gateway) {
  return [gateway](const core::LlmQuery& q, std::string* fallback) {
    const llm::Reply r = gateway->Ask(q);
    if (!r.ok() && fallback) {
      *fallback = std::string(core::ToString(q.kind)) + " " + q.object +
                  (q.other_object.empty() ? "" : "/" + q.other_object) + ": " + r.reason;
    }
    return llm::Gateway::ToAnswer(r);
  };
}

namespace {

// The wire carries particles as float (coco_lcm::particle_t); round the same way so the
// in-process planner sees exactly what the coco_planner node would decode.
void QuantizeLikeWire(core::BeliefState* b) {
  for (auto& o : b->objects)
    for (auto& ps : o.particles)
      for (auto& p : ps) {
        for (int i = 0; i < 3; ++i) p.position[i] = static_cast<float>(p.position[i]);
        p.weight = static_cast<float>(p.weight);
      }
}

std::string VisibilityText(const core::Household& h, const core::ObjectBelief& b) {
  std::string out;
  for (size_t s = 0; s < b.surface_visibility.size(); ++s) {
    if (b.surface_visibility[s] <= 0.0) continue;
    char buf[96];
    std::snprintf(buf, sizeof(buf), " v(%s)=%.2f", h.surfaces[s].name.c_str(), b.surface_visibility[s]);
    out += buf;
  }
  return out;
}

struct PlanEvent {
  core::PlanRequest request;
};
struct ActionEvent {
  int64_t id;
  core::Action action;
};
using Event = std::variant<PlanEvent, ActionEvent>;

// The executor's port: plan requests and commands queue up as the LCM messages would.
class QueuePort : public executor::EpisodePort {
 public:
  std::deque<Event> events;
  void RequestPlan(const core::PlanRequest& r) override { events.push_back(PlanEvent{r}); }
  void SendAction(int64_t id, const core::Action& a) override { events.push_back(ActionEvent{id, a}); }
  void Report(const core::EpisodeReport&) override {}
};

}  // namespace

InProcessResult RunInProcess(const core::Household& truth, const StackConfig& cfg,
                             const InProcessOptions& opt, const AnswerFn& answers) {
  InProcessResult out;
  const core::Household known = truth.KnownLayout();
  executor::Task task;
  task.episode_id = opt.episode_id;
  task.target_object = opt.target.empty() ? truth.task.target : opt.target;
  task.goal_surface = opt.goal_surface.empty() ? truth.task.goal_surface : opt.goal_surface;
  task.method = opt.method;
  task.replan_limit = opt.replan_limit;
  if (task.target_object.empty() || task.goal_surface.empty()) {
    throw std::invalid_argument("household '" + truth.name + "' has no task and none was given");
  }

  // The same services, configs and seeds the nodes build (see each node's main).
  estimator::EstimatorConfig est_cfg = cfg.estimator;
  est_cfg.method = opt.method;
  estimator::Session session(est_cfg, cfg.camera, estimator::SessionSeed(est_cfg, cfg.seed),
                             visibility::Factory(cfg.camera));
  session.SetWorld(known);
  session.SetTask({task.target_object}, task.episode_id);

  sim::Simulator simulator(truth, cfg.sim, cfg.camera, cfg.robot, core::DeriveSeed(cfg.seed, "sim"));
  planner::PlanService planner(cfg.planner, cfg.camera, cfg.robot, visibility::Factory(cfg.camera));
  planner.SetWorld(known);

  QueuePort port;
  executor::EpisodeManager manager(cfg.executor, &port, "");
  double clock = 0.0;  // simulated time drives the episode's timeouts
  manager.OnTask(task, clock);

  auto answer_pending = [&] {
    // Answer every query the estimator has, as the gateway node would, until none is left.
    for (int round = 0; round < 100; ++round) {
      const auto pending = session.Pending();
      if (pending.empty()) return;
      for (const auto& p : pending) {
        std::string fallback;
        const core::LlmAnswer a = answers(p.query, &fallback);
        ++out.llm_queries;
        if (!fallback.empty()) manager.OnLlmFallback(fallback);
        session.OnAnswer(p.request_id, p.query.kind, p.query.object, p.query.other_object, a);
      }
    }
    throw std::runtime_error("estimator keeps asking the LLM (100 rounds)");
  };
  // The estimator's belief as the executor sees it on COCO_BELIEF.
  auto publish_belief = [&] {
    session.TakeChanges();
    manager.OnBelief(session.estimator()->seq(), session.estimator()->last_command_id(),
                     {task.target_object}, clock);  // the session tracks the task's objects
  };
  answer_pending();
  if (!session.ready()) throw std::runtime_error("estimator not initialised: " + session.detail());
  manager.OnRobotState(simulator.state(), clock);
  publish_belief();  // starts the episode: task, robot state and a belief tracking the target

  auto emit = [&](const std::string& e) {
    if (opt.on_event) opt.on_event(e);
  };
  while (!manager.finished()) {
    if (port.events.empty()) throw std::logic_error("in-process episode stalled");
    Event ev = port.events.front();
    port.events.pop_front();
    if (auto* pe = std::get_if<PlanEvent>(&ev)) {
      core::BeliefState belief = session.estimator()->Export(est_cfg.summary_particles);
      QuantizeLikeWire(&belief);
      planner.SetBelief([b = std::move(belief)](const core::Household&) { return b; });
      const core::Plan plan = planner.Answer(pe->request);
      std::string steps;
      for (const auto& a : plan.actions) {
        steps += std::string(" ") + core::ToString(a.kind);
        if (a.kind == core::ActionKind::kDetect) steps += "(" + a.surface + ")";
      }
      emit("plan " + std::to_string(plan.request_id) + ": " + core::ToString(plan.status) + steps);
      manager.OnPlan(plan, clock);
    } else {
      const auto& ae = std::get<ActionEvent>(ev);
      if (opt.on_command) opt.on_command(ae.action, session.estimator()->Export(1));
      bool repeated = false;
      const sim::ExecutedAction ex = simulator.ExecuteOnce(ae.id, ae.action, &repeated);
      clock = simulator.sim_time_s();
      manager.OnRobotState(simulator.state(), clock);
      if (ex.observation) {
        session.OnObservation(*ex.observation);
        answer_pending();  // LGBU round trips and classes seen for the first time
        session.TakeChanges();
        manager.OnObservation(*ex.observation);
      }
      emit(std::string(core::ToString(ae.action.kind)) + " " + core::ToString(ex.result.outcome) +
           (ex.result.reason.empty() ? "" : ": " + ex.result.reason));
      manager.OnActionStatus(ae.id, ex.result, clock);
      if (ex.observation) {
        if (opt.on_event) {
          const core::BeliefState b = session.estimator()->Export(est_cfg.summary_particles);
          if (const core::ObjectBelief* ob = b.Find(task.target_object)) {
            emit("belief " + task.target_object + " (seq " + std::to_string(b.seq) +
                 "): " + executor::Narrator::TopOfBelief(known, *ob, 3) + VisibilityText(known, *ob));
          }
        }
        publish_belief();
      }
    }
  }
  out.report = manager.episode()->report();
  out.sim_time_s = simulator.sim_time_s();
  return out;
}

}  // namespace coco::stack
