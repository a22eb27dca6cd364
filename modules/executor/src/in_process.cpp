#include "coco/executor/in_process.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <deque>
#include <stdexcept>
#include <variant>

#include "coco/estimator/session.h"
#include "coco/executor/narrator.h"
#include "coco/llm/gateway.h"
#include "coco/simulator/simulator.h"
#include "coco/visibility/bullet_visibility.h"

namespace coco::executor {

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
  return [gateway](const estimator::LlmQuery& q, std::string* fallback) {
    using estimator::QueryKind;
    llm::Reply r;
    switch (q.kind) {
      case QueryKind::kPriorRoom:
        r = gateway->Prior(llm::PriorKind::kRoom, q.object, q.options);
        break;
      case QueryKind::kPriorSurface:
        r = gateway->Prior(llm::PriorKind::kSurface, q.object, q.options);
        break;
      case QueryKind::kSimilarity:
        r = gateway->Similarity(q.object, q.other_object);
        break;
      case QueryKind::kToggle:
        r = gateway->Toggle(q.object);
        break;
      case QueryKind::kLgbu:
        r = gateway->Lgbu(q.object, q.options, q.context);
        break;
    }
    if (!r.ok() && fallback) {
      *fallback = std::string(estimator::ToString(q.kind)) + " " + q.object +
                  (q.other_object.empty() ? "" : "/" + q.other_object) + ": " + r.reason;
    }
    estimator::LlmAnswer a;
    a.distribution = r.distribution;
    a.options = r.options;
    a.value = r.value;
    return a;
  };
}

namespace {

// The wire carries particles as float (coco_lcm::particle_t); round the same way so an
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

class QueuePort : public EpisodePort {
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
  Task task;
  task.episode_id = opt.episode_id;
  task.target_object = opt.target.empty() ? truth.task.target : opt.target;
  task.goal_surface = opt.goal_surface.empty() ? truth.task.goal_surface : opt.goal_surface;
  task.method = opt.method;
  task.replan_limit = opt.replan_limit;
  if (task.target_object.empty() || task.goal_surface.empty()) {
    throw std::invalid_argument("household '" + truth.name + "' has no task and none was given");
  }

  // The same objects and seeds the nodes build (see each node's main).
  estimator::EstimatorConfig est_cfg = cfg.estimator;
  est_cfg.method = opt.method;
  const uint64_t est_seed = est_cfg.seed ? static_cast<uint64_t>(est_cfg.seed)
                                         : core::DeriveSeed(cfg.seed, "estimator");
  estimator::Session session(
      est_cfg, cfg.camera, est_seed,
      [&cfg](const core::Household& h) -> std::unique_ptr<core::VisibilityModel> {
        return std::make_unique<visibility::BulletVisibility>(h, cfg.camera);
      });
  session.SetWorld(known);
  session.SetTask({task.target_object}, task.episode_id);

  sim::Simulator simulator(truth, cfg.sim, cfg.camera, cfg.robot, core::DeriveSeed(cfg.seed, "sim"));
  visibility::BulletVisibility planner_vis(known, cfg.camera);
  planner::Planner planner(known, cfg.planner, cfg.camera, cfg.robot, &planner_vis);

  QueuePort port;
  Episode episode(cfg.executor, &port);

  auto answer_pending = [&] {
    // Answer every query the estimator has, as the gateway node would, until none is left.
    for (int round = 0; round < 100; ++round) {
      const auto pending = session.Pending();
      if (pending.empty()) return;
      for (const auto& p : pending) {
        std::string fallback;
        const estimator::LlmAnswer a = answers(p.query, &fallback);
        ++out.llm_queries;
        if (!fallback.empty()) episode.NoteFallback(fallback);
        session.OnAnswer(p.request_id, p.query.kind, p.query.object, p.query.other_object, a);
      }
    }
    throw std::runtime_error("estimator keeps asking the LLM (100 rounds)");
  };
  answer_pending();
  if (!session.ready()) throw std::runtime_error("estimator not initialised: " + session.detail());
  session.TakeChanges();

  double clock = 0.0;  // simulated time drives the episode's timeouts
  episode.Start(task, simulator.state(), session.estimator()->seq(), clock);
  auto emit = [&](const std::string& e) {
    if (opt.on_event) opt.on_event(e);
  };
  while (!episode.finished()) {
    if (port.events.empty()) throw std::logic_error("in-process episode stalled");
    Event ev = port.events.front();
    port.events.pop_front();
    if (auto* pe = std::get_if<PlanEvent>(&ev)) {
      planner::PlanRequest pr;
      pr.robot = pe->request.robot;
      pr.target_object = pe->request.target_object;
      pr.goal_surface = pe->request.goal_surface;
      pr.belief = session.estimator()->Export(est_cfg.summary_particles);
      QuantizeLikeWire(&pr.belief);
      pr.seed = pe->request.seed;
      pr.time_budget_s = pe->request.time_budget_s;
      const planner::PlanResult res = planner.Solve(pr);
      core::Plan plan;
      plan.request_id = pe->request.request_id;
      plan.status = static_cast<core::PlanStatus>(static_cast<int>(res.status.code));
      plan.reason = res.reason;
      plan.actions = res.actions;
      plan.cost = res.total_cost;
      plan.planning_time_s = res.planning_time_s;
      plan.belief_seq = pr.belief.seq;
      std::string steps;
      for (const auto& a : plan.actions) {
        steps += std::string(" ") + core::ToString(a.kind);
        if (a.kind == core::ActionKind::kDetect) steps += "(" + a.surface + ")";
      }
      emit("plan " + std::to_string(plan.request_id) + ": " + core::ToString(plan.status) + steps);
      episode.OnPlan(plan, clock);
    } else {
      const auto& ae = std::get<ActionEvent>(ev);
      bool repeated = false;
      const sim::ExecutedAction ex = simulator.ExecuteOnce(ae.id, ae.action, &repeated);
      clock = simulator.sim_time_s();
      episode.OnRobotState(simulator.state());
      if (ex.observation) {
        session.OnObservation(*ex.observation);
        answer_pending();  // LGBU round trips and classes seen for the first time
        session.TakeChanges();
        episode.OnObservation(*ex.observation);
      }
      emit(std::string(core::ToString(ae.action.kind)) + " " + core::ToString(ex.result.outcome) +
           (ex.result.reason.empty() ? "" : ": " + ex.result.reason));
      episode.OnActionStatus(ae.id, ex.result, clock);
      if (ex.observation) {
        if (opt.on_event) {
          const core::BeliefState b = session.estimator()->Export(est_cfg.summary_particles);
          if (const core::ObjectBelief* ob = b.Find(task.target_object)) {
            emit("belief " + task.target_object + " (seq " + std::to_string(b.seq) +
                 "): " + Narrator::TopOfBelief(known, *ob, 3) + VisibilityText(known, *ob));
          }
        }
        episode.OnBelief(session.estimator()->seq(), session.estimator()->last_command_id(), clock);
      }
    }
  }
  out.report = episode.report();
  out.sim_time_s = simulator.sim_time_s();
  return out;
}

}  // namespace coco::executor
