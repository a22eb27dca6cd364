#include "coco/planner/focused.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include <spdlog/spdlog.h>

#include "coco/core/util.h"

namespace coco::planner {
namespace {

std::string FactKey(const Fact& f) {
  std::string k = f.pred;
  for (int a : f.args) k += " " + std::to_string(a);
  return k;
}

int ParamIndex(const std::vector<TypedName>& params, const std::string& name) {
  for (size_t i = 0; i < params.size(); ++i)
    if (params[i].name == name) return static_cast<int>(i);
  return -1;
}

// All bindings of `vars` satisfying the conjunction `atoms` over `facts` (by predicate).
void Query(const std::vector<Atom>& atoms, const std::vector<TypedName>& vars,
           const std::map<std::string, std::vector<const Fact*>>& by_pred, size_t k,
           std::vector<int>* bind, const std::function<void(const std::vector<int>&)>& emit) {
  if (k == atoms.size()) {
    emit(*bind);
    return;
  }
  const Atom& a = atoms[k];
  auto it = by_pred.find(a.pred);
  if (it == by_pred.end()) return;
  std::vector<int> newly;
  for (const Fact* f : it->second) {
    newly.clear();
    bool ok = true;
    for (size_t i = 0; i < a.args.size() && ok; ++i) {
      const int v = ParamIndex(vars, a.args[i]);
      if (v < 0) {
        ok = false;  // constants are not used in stream domains
      } else if ((*bind)[v] >= 0) {
        ok = (*bind)[v] == f->args[i];
      } else {
        (*bind)[v] = f->args[i];
        newly.push_back(v);
      }
    }
    if (ok) Query(atoms, vars, by_pred, k + 1, bind, emit);
    for (int v : newly) (*bind)[v] = -1;
  }
}

}  // namespace

size_t FocusedSolver::KeyHash::operator()(const std::vector<int>& v) const {
  uint64_t h = 1469598103934665603ull;
  for (int x : v) {
    h ^= static_cast<uint64_t>(static_cast<uint32_t>(x));
    h *= 1099511628211ull;
  }
  return static_cast<size_t>(h);
}

FocusedSolver::FocusedSolver(const Domain& domain, const StreamSet& streams, ObjectTable* objects,
                             StreamEvaluator* evaluator)
    : domain_(domain), streams_(streams), objects_(objects), eval_(evaluator) {
  for (const auto& s : streams_.streams)
    for (const auto& in : s.inputs) {
      bool used = false;
      for (const auto& a : s.domain)
        for (const auto& arg : a.args) used |= (arg == in.name);
      if (!used)
        throw std::invalid_argument("stream '" + s.name + "': input '" + in.name +
                                    "' appears in no :domain atom");
    }
}

void FocusedSolver::AddRealFact(const Fact& f) {
  if (real_fact_set_.insert(FactKey(f)).second) real_facts_.push_back(f);
}

std::vector<Fact> FocusedSolver::Certified(const Instance& in,
                                           const std::vector<int>& outputs) const {
  const StreamDecl& s = streams_.streams[in.stream];
  std::vector<Fact> out;
  for (const auto& a : s.certified) {
    Fact f{a.pred, {}};
    for (const auto& arg : a.args) {
      const int i = ParamIndex(s.inputs, arg);
      f.args.push_back(i >= 0 ? in.inputs[i] : outputs[ParamIndex(s.outputs, arg)]);
    }
    out.push_back(std::move(f));
  }
  return out;
}

void FocusedSolver::MakeOptimistic(int idx) {
  Instance& in = instances_[idx];
  in.opt_enabled = true;
  if (!in.opt_outputs.empty() || streams_.streams[in.stream].outputs.empty()) return;
  const StreamDecl& s = streams_.streams[in.stream];
  for (size_t k = 0; k < s.outputs.size(); ++k) {
    const int o = objects_->Add("#" + s.name + "-" + std::to_string(idx) + "-" + std::to_string(k),
                                s.outputs[k].type, true);
    in.opt_outputs.push_back(o);
    producer_.resize(objects_->size(), -1);
    level_.resize(objects_->size(), 0);
    producer_[o] = idx;
    level_[o] = in.level;
  }
  eval_->OnOptimistic(s, in.inputs, in.opt_outputs);
}

int FocusedSolver::GetInstance(int stream, const std::vector<int>& inputs, bool optimistic) {
  std::vector<int> key{stream};
  key.insert(key.end(), inputs.begin(), inputs.end());
  auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  Instance in;
  in.stream = stream;
  in.inputs = inputs;
  level_.resize(objects_->size(), 0);
  for (int i : inputs) in.level = std::max(in.level, level_[i]);
  in.level += 1;
  const int idx = static_cast<int>(instances_.size());
  instances_.push_back(in);
  index_[key] = idx;
  if (optimistic) MakeOptimistic(idx);
  return idx;
}

std::vector<Fact> FocusedSolver::CurrentFacts() const {
  std::vector<Fact> facts = real_facts_;
  // Instances are created after their inputs' producers, so one pass decides activity.
  std::vector<uint8_t> active(instances_.size(), 0);
  for (size_t i = 0; i < instances_.size(); ++i) {
    const Instance& in = instances_[i];
    bool ok = in.opt_enabled && !in.exhausted && !in.opt_outputs.empty();
    for (int o : in.inputs)
      if (ok && objects_->optimistic(o)) ok = active[producer_[o]] != 0;
    active[i] = ok;
    if (ok)
      for (auto& f : Certified(in, in.opt_outputs)) facts.push_back(std::move(f));
  }
  return facts;
}

void FocusedSolver::Instantiate(const FocusedOptions& options) {
  for (;;) {
    const std::vector<Fact> facts = CurrentFacts();
    std::map<std::string, std::vector<const Fact*>> by_pred;
    for (const auto& f : facts) by_pred[f.pred].push_back(&f);
    std::vector<std::pair<int, std::vector<int>>> fresh;
    for (size_t s = 0; s < streams_.streams.size(); ++s) {
      const StreamDecl& sd = streams_.streams[s];
      std::vector<int> bind(sd.inputs.size(), -1);
      Query(sd.domain, sd.inputs, by_pred, 0, &bind, [&](const std::vector<int>& b) {
        int level = 0;
        for (int o : b)
          level = std::max(level, o < static_cast<int>(level_.size()) ? level_[o] : 0);
        if (level + 1 > options.max_level) return;
        if (!eval_->Relevant(sd, b)) return;
        std::vector<int> key{static_cast<int>(s)};
        key.insert(key.end(), b.begin(), b.end());
        if (!index_.count(key)) fresh.push_back({static_cast<int>(s), b});
      });
    }
    if (fresh.empty()) return;
    for (const auto& [s, b] : fresh) GetInstance(s, b, true);
  }
}

double FocusedSolver::StepCost(int schema, const std::vector<int>& args) const {
  const ActionSchema& a = domain_.actions[schema];
  double c = 0.0;
  for (const auto& t : a.cost) {
    if (t.is_number) {
      c += t.value;
      continue;
    }
    std::vector<int> fa;
    for (const auto& n : t.args) fa.push_back(args[ParamIndex(a.params, n)]);
    c += eval_->Cost(t.function, fa);
  }
  return c;
}

FocusedResult FocusedSolver::Solve(const std::vector<Fact>& init, const std::vector<Fact>& goal,
                                   const FocusedOptions& options) {
  FocusedResult res;
  for (const auto& f : init) AddRealFact(f);
  producer_.assign(objects_->size(), -1);
  level_.assign(objects_->size(), 0);
  CostFunction cost = [this](const std::string& fn, const std::vector<int>& args) {
    return eval_->Cost(fn, args);
  };
  std::vector<PlanStep> best;
  double best_cost = kInfCost;
  auto finish_best = [&](const std::string& why) {
    res.status = SearchStatus::kSolved;
    res.plan = best;
    res.cost = best_cost;
    res.reason = why;
    return res;
  };
  for (res.iterations = 1; res.iterations <= options.max_iterations; ++res.iterations) {
    if (core::MonotonicSeconds() > options.deadline_s) break;
    const double t_start = core::MonotonicSeconds();
    Instantiate(options);
    const double t_inst = core::MonotonicSeconds();
    std::vector<Fact> iter_facts = CurrentFacts();
    const GroundTask task = Ground(domain_, *objects_, iter_facts, goal, cost);
    const double t_ground = core::MonotonicSeconds();
    SearchOptions so = options.search;
    so.deadline_s = std::min(so.deadline_s, options.deadline_s);
    const SearchResult sr = Search(task, so);
    res.ground_s += t_ground - t_inst;
    res.search_s += core::MonotonicSeconds() - t_ground;
    spdlog::debug(
        "focused it {}: instantiate {:.1f} ms ({} instances), ground {:.1f} ms, search "
        "{:.1f} ms ({} expanded)",
        res.iterations, 1e3 * (t_inst - t_start), instances_.size(), 1e3 * (t_ground - t_inst),
        1e3 * (core::MonotonicSeconds() - t_ground), sr.expanded);
    if (sr.status == SearchStatus::kTimeout) break;
    if (sr.status == SearchStatus::kNoPlan) {
      bool reenabled = false;
      for (size_t i = 0; i < instances_.size(); ++i) {
        Instance& in = instances_[i];
        if (!in.opt_enabled && !in.exhausted) {
          MakeOptimistic(static_cast<int>(i));
          reenabled = true;
        }
      }
      if (reenabled) continue;
      if (!best.empty()) return finish_best("");
      res.status = SearchStatus::kNoPlan;
      res.reason = "no plan: every stream instance the plans need is exhausted (" +
                   std::to_string(res.stream_failures) + " failed stream calls)";
      return res;
    }
    // A plan over real and optimistic objects; its cost is a lower bound.
    if (spdlog::should_log(spdlog::level::debug)) {
      std::string names;
      for (int a : sr.plan) names += " " + task.ActionName(a, domain_, *objects_);
      spdlog::debug("focused it {}: {} actions, {} facts, plan cost {:.3f} (best {:.3f}),{}",
                    res.iterations, task.actions.size(), task.num_facts(), sr.cost, best_cost,
                    names);
    }
    if (sr.cost * (1.0 + options.cost_slack) >= best_cost - 1e-9) return finish_best("");
    bool all_real = true;
    std::set<int> needed;
    std::vector<int> stack;
    for (int a : sr.plan)
      for (int o : task.actions[a].args)
        if (IsOptimistic(o)) {
          all_real = false;
          stack.push_back(producer_[o]);
        }
    // The searched task of this iteration (real + active optimistic facts) and its plan, kept
    // if this skeleton becomes the answer (searched_facts(), task_export.h).
    auto keep_searched = [&] {
      searched_facts_ = iter_facts;
      searched_plan_.clear();
      for (int a : sr.plan)
        searched_plan_.push_back(
            {task.actions[a].schema, task.actions[a].args, task.actions[a].cost});
    };
    if (all_real) {
      keep_searched();
      best.clear();
      for (int a : sr.plan)
        best.push_back({task.actions[a].schema, task.actions[a].args, task.actions[a].cost});
      best_cost = sr.cost;
      return finish_best("");
    }
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      if (!needed.insert(i).second) continue;
      for (int o : instances_[i].inputs)
        if (IsOptimistic(o)) stack.push_back(producer_[o]);
    }
    // Evaluate the skeleton's stream plan in creation (= dependency) order.
    std::map<int, int> binding;
    std::map<int, std::vector<int>> done;  // real instance -> outputs this iteration
    bool ok = true;
    std::vector<int> failed_inputs;  // the real inputs of the call that failed
    for (int i : needed) {
      std::vector<int> inputs = instances_[i].inputs;
      for (int& o : inputs)
        if (IsOptimistic(o)) o = binding.at(o);
      const int j = GetInstance(instances_[i].stream, inputs, false);
      std::vector<int> outs;
      if (done.count(j)) {
        outs = done[j];
      } else {
        Instance& in = instances_[j];
        if (in.exhausted) {
          ok = false;
          break;
        }
        in.opt_enabled = false;
        ++res.stream_calls;
        const int call = in.calls++;
        const bool got =
            eval_->Evaluate(streams_.streams[in.stream], inputs, call, objects_, &outs);
        producer_.resize(objects_->size(), -1);
        level_.resize(objects_->size(), 0);
        Instance& in2 = instances_[j];
        if (!got) {
          spdlog::debug("  stream {} call {} failed", streams_.streams[in2.stream].name, call);
          ++res.stream_failures;
          if (++in2.failures >= options.max_failures) in2.exhausted = true;
          failed_inputs = inputs;
          ok = false;
          break;
        }
        for (const auto& f : Certified(in2, outs)) AddRealFact(f);
        done[j] = outs;
      }
      for (size_t k = 0; k < outs.size(); ++k) binding[instances_[i].opt_outputs.at(k)] = outs[k];
    }
    if (!ok) {
      // Upstream samples may be what made the failing instance infeasible (e.g. a belief pose
      // out of reach): let the instances that succeeded offer their next sample.
      // An instance whose sample was an input of the failed call is charged with a fruitless
      // sample; after max_fruitless of them it is retired, so one cheap skeleton cannot be
      // re-bound to fresh samples until the iteration budget is gone.
      for (const auto& [j, outs] : done) {
        Instance& d = instances_[j];
        const bool fed_failure = std::any_of(outs.begin(), outs.end(), [&](int o) {
          return std::find(failed_inputs.begin(), failed_inputs.end(), o) != failed_inputs.end();
        });
        if (fed_failure && options.max_fruitless > 0 && ++d.fruitless >= options.max_fruitless)
          d.exhausted = true;
        if (!d.exhausted) MakeOptimistic(j);
      }
      continue;
    }
    // The skeleton with real objects: a candidate plan with its true cost.
    std::vector<PlanStep> cand;
    double c = 0.0;
    for (int a : sr.plan) {
      PlanStep st{task.actions[a].schema, task.actions[a].args, 0.0};
      for (int& o : st.args)
        if (IsOptimistic(o)) o = binding.at(o);
      st.cost = StepCost(st.schema, st.args);
      c += st.cost;
      cand.push_back(std::move(st));
    }
    if (c < best_cost) {
      best = std::move(cand);
      keep_searched();
      best_cost = c;
    }
  }
  if (!best.empty()) return finish_best("time or iteration budget reached; best plan so far");
  res.status = core::MonotonicSeconds() > options.deadline_s ? SearchStatus::kTimeout
                                                             : SearchStatus::kNoPlan;
  res.reason = res.status == SearchStatus::kTimeout
                   ? "time budget exhausted before a plan was found"
                   : "iteration limit reached before a plan was found";
  return res;
}

}  // namespace coco::planner
