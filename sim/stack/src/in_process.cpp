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

void StackConfig::Read(core::ConfigReader& root) {
  root.Get("seed", &seed);
  core::ReadSection(root, "camera", &camera);
  core::ReadSection(root, "robot", &robot);
  core::ReadSection(root, "estimator", &estimator);
  core::ReadSection(root, "planner", &planner);
  core::ReadSection(root, "sim", &sim);
  core::ReadSection(root, "executor", &executor);
  core::ReadSection(root, "llm", &llm);
  core::ReadSection(root, "detect_cost", &detect_cost);
  core::ReadSection(root, "prior", &prior);
  Share();
}

void StackConfig::Share() {
  estimator.detect_cost = planner.detect_cost = detect_cost;
  estimator.prior = llm.prior = prior;
}

StackConfig StackConfig::Load(const std::vector<std::string>& files) {
  StackConfig c;
  core::ConfigReader root = core::ConfigReader::FromFiles(files);
  c.Read(root);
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
    std::snprintf(buf, sizeof(buf), " v(%s)=%.2f", h.surfaces[s].name.c_str(),
                  b.surface_visibility[s]);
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
  void SendAction(int64_t id, const core::Action& a) override {
    events.push_back(ActionEvent{id, a});
  }
  void Report(const core::EpisodeReport&) override {}
};

}  // namespace

struct HouseholdRun::Impl {
  Impl(const core::Household& t, const StackConfig& c, const std::string& m)
      : cfg(c),
        known(t.KnownLayout()),
        est_cfg([&] {
          estimator::EstimatorConfig e = c.estimator;
          e.method = m;
          return e;
        }()),
        session(est_cfg, c.camera, estimator::SessionSeed(est_cfg, c.seed),
                visibility::Factory(c.camera)),
        simulator(t, c.sim, c.camera, c.robot, core::DeriveSeed(c.seed, "sim")),
        planner(c.planner, c.camera, c.robot, visibility::Factory(c.camera)),
        manager(c.executor, &port, "") {
    // The same services, configs and seeds the nodes build (see each node's main).
    session.SetWorld(known);
    planner.SetWorld(known);
  }
  StackConfig cfg;
  core::Household known;
  estimator::EstimatorConfig est_cfg;
  estimator::Session session;
  sim::Simulator simulator;
  planner::PlanService planner;
  // One executor for the household's life, as the node keeps one: its command ids run on
  // across tasks (the simulator, like the robot, never runs an id twice).
  QueuePort port;
  executor::EpisodeManager manager;
};

HouseholdRun::HouseholdRun(const core::Household& truth, const StackConfig& cfg,
                           const std::string& method)
    : impl_(std::make_unique<Impl>(truth, cfg, method)) {}
HouseholdRun::~HouseholdRun() = default;
sim::Simulator& HouseholdRun::simulator() { return impl_->simulator; }
const estimator::Session& HouseholdRun::session() const { return impl_->session; }

InProcessResult HouseholdRun::RunTask(const InProcessOptions& opt, const AnswerFn& answers) {
  InProcessResult out;
  estimator::Session& session = impl_->session;
  sim::Simulator& simulator = impl_->simulator;
  planner::PlanService& planner = impl_->planner;
  const core::Household& known = impl_->known;
  const core::Household& truth = simulator.truth();
  if (opt.method != impl_->est_cfg.method)
    throw std::invalid_argument("HouseholdRun: task method '" + opt.method + "', the run's is '" +
                                impl_->est_cfg.method + "'");
  executor::Task task;
  task.episode_id = opt.episode_id;
  task.target_object = opt.target.empty() ? truth.task.target : opt.target;
  task.goal_surface = opt.goal_surface.empty() ? truth.task.goal_surface : opt.goal_surface;
  task.method = opt.method;
  task.replan_limit = opt.replan_limit;
  if (task.target_object.empty() || task.goal_surface.empty()) {
    throw std::invalid_argument("household '" + truth.name + "' has no task and none was given");
  }
  double clock = simulator.sim_time_s();  // simulated time drives the episode's timeouts
  session.SetTask({task.target_object}, task.episode_id, clock);

  QueuePort& port = impl_->port;
  executor::EpisodeManager& manager = impl_->manager;
  port.events.clear();
  manager.OnTask(task, clock);
  auto finished = [&] {  // this task's episode, not the previous one
    return manager.episode() && manager.episode()->report().episode_id == task.episode_id &&
           manager.finished();
  };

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
  bool target_seen = false;
  while (!finished()) {
    if (port.events.empty()) throw std::logic_error("in-process episode stalled");
    Event ev = port.events.front();
    port.events.pop_front();
    if (auto* pe = std::get_if<PlanEvent>(&ev)) {
      core::BeliefState belief = session.estimator()->Export(impl_->est_cfg.summary_particles);
      QuantizeLikeWire(&belief);
      planner.SetBelief([b = std::move(belief)](const core::Household&) { return b; });
      const core::Plan plan = planner.Answer(pe->request);
      std::string steps;
      for (const auto& a : plan.actions) {
        steps += std::string(" ") + core::ToString(a.kind);
        if (core::SpecOf(a.kind).Has(core::kFlagObserves)) steps += "(" + a.surface + ")";
      }
      emit("plan " + std::to_string(plan.request_id) + ": " + core::ToString(plan.status) + steps);
      manager.OnPlan(plan, clock);
    } else {
      const auto& ae = std::get<ActionEvent>(ev);
      if (opt.on_command) opt.on_command(ae.action, session.estimator()->Export(1));
      bool repeated = false;
      const sim::ExecutedAction ex = simulator.ExecuteOnce(ae.id, ae.action, &repeated);
      clock = simulator.sim_time_s();
      if (!repeated && core::SpecOf(ae.action.kind).Has(core::kFlagMovesBase) && !target_seen)
        ++out.moves_before_found;
      manager.OnRobotState(simulator.state(), clock);
      if (ex.observation) {
        for (const auto& d : ex.observation->detections) {
          out.seen_classes.insert(d.object_class);
          target_seen = target_seen || d.object_class == task.target_object;
        }
        if (opt.on_look) opt.on_look(*ex.observation, session, simulator.truth());
        session.OnObservation(*ex.observation);
        answer_pending();  // LGBU round trips and classes seen for the first time
        session.TakeChanges();
        manager.OnObservation(*ex.observation);
      }
      session.OnActionResult(ae.action, ex.result, clock);
      emit(std::string(core::ToString(ae.action.kind)) + " " + core::ToString(ex.result.outcome) +
           (ex.result.reason.empty() ? "" : ": " + ex.result.reason));
      manager.OnActionStatus(ae.id, ex.result, clock);
      if (ex.observation) {
        if (opt.on_event) {
          const core::BeliefState b = session.estimator()->Export(impl_->est_cfg.summary_particles);
          if (const core::ObjectBelief* ob = b.Find(task.target_object)) {
            emit("belief " + task.target_object + " (seq " + std::to_string(b.seq) + "): " +
                 executor::Narrator::TopOfBelief(known, *ob, 3) + VisibilityText(known, *ob));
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

InProcessResult RunInProcess(const core::Household& truth, const StackConfig& cfg,
                             const InProcessOptions& opt, const AnswerFn& answers) {
  HouseholdRun run(truth, cfg, opt.method);
  return run.RunTask(opt, answers);
}

}  // namespace coco::stack
