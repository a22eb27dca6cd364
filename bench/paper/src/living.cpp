// Living in a home (coco_bench --tasks-per-household K): K tasks in sequence in each
// household, the robot starting each where the last ended, people moving things between
// them, with and without the estimator's household memory (docs/evaluation.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "coco/bench/coverage_calibration.h"
#include "coco/bench/runner.h"
#include "coco/core/util.h"
#include "coco/estimator/memory.h"
#include "coco/estimator/session.h"
#include "coco/simulator/simulator.h"

namespace coco::bench {

std::vector<std::string> LivingTargets(const core::Household& truth, int tasks,
                                       const generator::ObjectSplits* splits,
                                       const generator::GeneratorConfig& gcfg, uint64_t seed) {
  std::map<std::string, int> count;
  for (const auto& o : truth.objects) ++count[o.cls];
  std::vector<std::string> pool;
  if (splits && gcfg.Mode() == generator::PlacementMode::kPaper)
    pool = splits->Get(gcfg.target_split);
  else
    pool = truth.object_classes;
  std::vector<std::string> candidates;
  for (const auto& c : pool)
    if (c != truth.task.target && count.count(c) && count[c] == 1) candidates.push_back(c);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  if (static_cast<int>(candidates.size()) < tasks - 1) return {};
  std::vector<std::string> out = {truth.task.target};
  core::Rng rng(core::DeriveSeed(seed, "living:targets"));
  for (int k = 1; k < tasks; ++k) {
    const size_t i = static_cast<size_t>(generator::Uniform01(rng) * candidates.size());
    out.push_back(candidates[i]);
    candidates.erase(candidates.begin() + static_cast<std::ptrdiff_t>(i));
  }
  return out;
}

namespace {

// Object k of `objects` put down again by a person: a surface from the generator's placement
// distribution for its class (uniform with --adversarial), a clear spot on it.
core::ObjectPlacement PutDown(const core::Household& h,
                              const std::vector<core::ObjectPlacement>& objects, size_t k,
                              const generator::PlacementModel& model,
                              const generator::GeneratorConfig& gcfg, bool adversarial,
                              core::Rng& rng) {
  const core::ObjectPlacement& obj = objects[k];
  std::vector<double> w = generator::ObjectSurfaceDistribution(model, h, obj.cls, adversarial);
  if (std::none_of(w.begin(), w.end(), [](double x) { return x > 0.0; }))
    w.assign(h.surfaces.size(), 1.0);  // implausible everywhere: anywhere
  const int si = generator::SampleIndex(w, rng);
  core::Household scratch = h;
  scratch.objects = objects;
  scratch.objects.erase(scratch.objects.begin() + static_cast<std::ptrdiff_t>(k));
  generator::PlaceOnSurface(obj.name, obj.cls, si, gcfg, rng, &scratch);
  return scratch.objects.back();
}

}  // namespace

double TrueMoveRatePerHour(const LivingOptions& o) {
  if (!(o.move_prob > 0.0)) return 0.0;
  if (o.move_prob >= 1.0 || !(o.between_tasks_s > 0.0))
    return std::numeric_limits<double>::infinity();
  return -std::log1p(-o.move_prob) / (o.between_tasks_s / 3600.0);
}

std::set<std::string> MovePeople(sim::Simulator* sim, const generator::PlacementModel& model,
                                 const generator::GeneratorConfig& gcfg, const LivingOptions& o,
                                 uint64_t seed, int task_index) {
  std::set<std::string> moved;
  if (!(o.move_prob > 0.0)) return moved;
  const core::Household& h = sim->truth();
  const std::string held = sim->state().held_object;
  std::vector<core::ObjectPlacement> objects = h.objects;
  for (size_t k = 0; k < objects.size(); ++k) {
    if (objects[k].name == held) continue;
    core::Rng rng(core::DeriveSeed(
        seed, "living:move:" + std::to_string(task_index) + ":" + objects[k].name));
    if (generator::Uniform01(rng) >= o.move_prob) continue;
    objects[k] = PutDown(h, objects, k, model, gcfg, o.adversarial, rng);
    moved.insert(objects[k].cls);
  }
  sim->SetObjects(std::move(objects));
  return moved;
}

int KeepFindable(sim::Simulator* sim, const std::string& target,
                 const generator::PlacementModel& model, const generator::GeneratorConfig& gcfg,
                 const LivingOptions& o, uint64_t seed, int task_index) {
  const int k = sim->truth().ObjectIndex(target);
  if (k < 0) throw std::logic_error("living: '" + target + "' is not in the household");
  core::Rng rng(core::DeriveSeed(seed, "living:findable:" + std::to_string(task_index)));
  for (int attempt = 0;; ++attempt) {
    if (sim->Findable(target)) {
      if (attempt > 0)
        spdlog::info("living: task {}: '{}' was hidden from every view; put down again {} time(s)",
                     task_index, target, attempt);
      return attempt;
    }
    if (attempt == kFindableAttempts) break;
    std::vector<core::ObjectPlacement> objects = sim->truth().objects;
    objects[static_cast<size_t>(k)] =
        PutDown(sim->truth(), objects, static_cast<size_t>(k), model, gcfg, o.adversarial, rng);
    sim->SetObjects(std::move(objects));
  }
  spdlog::warn(
      "living: task {}: '{}' is hidden from every view after {} placements; the task "
      "runs as it is",
      task_index, target, kFindableAttempts);
  return -1;
}

std::vector<EpisodeRow> RunHousehold(const core::Household& truth, const stack::StackConfig& base,
                                     const Job& job, const LivingOptions& living,
                                     const std::vector<std::string>& targets, int replan_limit,
                                     llm::Gateway* gateway, const generator::PlacementModel& model,
                                     const generator::ObjectSplits* splits,
                                     const generator::GeneratorConfig& gcfg,
                                     const BenchSettings* bench) {
  if (static_cast<int>(targets.size()) != living.tasks)
    throw std::invalid_argument("RunHousehold: " + std::to_string(targets.size()) +
                                " targets for " + std::to_string(living.tasks) + " tasks");
  const stack::StackConfig cfg = JobConfig(base, job, bench);
  stack::HouseholdRun run(truth, cfg, RunsAs(job.method));
  sim::Simulator& sim = run.simulator();
  std::map<std::string, bool> known;  // seen (or put down) and not moved since
  std::vector<EpisodeRow> rows;
  for (int t = 1; t <= living.tasks; ++t) {
    if (t > 1) {
      sim.AdvanceClock(living.between_tasks_s);
      for (const auto& c : MovePeople(&sim, model, gcfg, living, job.seed, t)) known[c] = false;
      // A task no look can solve measures only the replan limit: if people (or the robot's
      // last place) left the target hidden from every view, a person puts it down again.
      if (KeepFindable(&sim, targets[static_cast<size_t>(t - 1)], model, gcfg, living, job.seed,
                       t) != 0)
        known[targets[static_cast<size_t>(t - 1)]] = false;
    }
    const core::Household now = sim.truth();
    const std::string& target = targets[static_cast<size_t>(t - 1)];
    const int at = now.ObjectIndex(target);
    if (at < 0) throw std::logic_error("living: '" + target + "' is not in the household");
    std::string goal = truth.task.goal_surface;
    if (t > 1) {  // another surface than where it is now
      std::vector<double> w(now.surfaces.size(), 1.0);
      w[now.SurfaceIndex(now.objects[at].surface)] = 0.0;
      core::Rng rng(core::DeriveSeed(job.seed, "living:goal:" + std::to_string(t)));
      goal = now.surfaces[generator::SampleIndex(w, rng)].name;
    }
    stack::InProcessOptions opt;
    opt.method = RunsAs(job.method);
    opt.episode_id = job.layout + ":" + std::to_string(job.index) + ":" + job.method + ":mem" +
                     (job.memory ? "1" : "0") + ":task" + std::to_string(t);
    opt.target = target;
    opt.goal_surface = goal;
    opt.replan_limit = replan_limit;
    if (CoverageCalibration* c = living.calibration)
      opt.on_look = [c](const core::Observation& look, const estimator::Session& session,
                        const core::Household& now_truth) { c->Add(look, session, now_truth); };
    auto fallbacks = std::make_shared<int>(0);
    auto asked = std::make_shared<bool>(false);
    const stack::AnswerFn answers =
        CountedAnswers(AnswersFor(job.method, now, gateway, &model, splits, gcfg,
                                  cfg.prior.room_from_surfaces, asked),
                       fallbacks);
    // What the memory has learned of how often people move things, before this task's looks.
    std::optional<estimator::MoveRateEstimate> rate;
    if (const estimator::HouseholdMemory* memory = run.session().memory();
        job.memory && memory && !memory->empty())
      rate = memory->MoveRate();
    const stack::InProcessResult res = run.RunTask(opt, answers);
    EpisodeRow r = RowOf(job, cfg, res, *fallbacks, *asked);
    r.task_index = t;
    if (rate) {
      r.move_rate_per_h = rate->mean_per_h;
      r.move_rate_lo_per_h = rate->lo_per_h;
      r.move_rate_hi_per_h = rate->hi_per_h;
      r.true_move_rate_per_h = TrueMoveRatePerHour(living);
    }
    r.target_known = known[target];
    rows.push_back(r);
    for (const auto& c : res.seen_classes) known[c] = true;
    known[target] = res.report.success;  // the robot put it down itself
    if (!sim.state().held_object.empty()) {
      // A failed task with the object in the gripper: a person puts it back where it was.
      std::vector<core::ObjectPlacement> objects = sim.truth().objects;
      const core::ObjectPlacement& before = now.objects[static_cast<size_t>(at)];
      for (auto& o : objects)
        if (o.name == sim.state().held_object) o = before;
      core::RobotState s = sim.state();
      s.held_object.clear();
      sim.set_state(s);
      sim.SetObjects(std::move(objects));
      known[target] = false;
    }
  }
  return rows;
}

}  // namespace coco::bench
