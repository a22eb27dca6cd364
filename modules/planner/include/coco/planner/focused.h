// A focused stream solver in the spirit of PDDLStream's "focused"/"adaptive" algorithms
// (Garrett et al., ICAPS 2020): stream instances first contribute optimistic output objects,
// the task planner searches over real + optimistic facts, and only the stream instances the
// chosen plan skeleton uses are evaluated for real (in dependency order, binding optimistic
// outputs to the real samples). Failed instances are remembered: each has a failure count and
// becomes exhausted after `max_failures`; an evaluated instance stops contributing optimistic
// outputs until the search fails without it (then all non-exhausted ones are re-enabled and
// asked for their next sample).
#pragma once

#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "coco/planner/pddl.h"
#include "coco/planner/strips.h"

namespace coco::planner {

/// The C++ side of the streams and cost functions.
class StreamEvaluator {
 public:
  virtual ~StreamEvaluator() = default;
  /// An optimistic instance was created: `outputs` are its new optimistic objects (for cost
  /// lower bounds).
  virtual void OnOptimistic(const StreamDecl& stream, const std::vector<int>& inputs,
                            const std::vector<int>& outputs) = 0;
  /// Evaluates the `call`-th call (0-based) of stream(inputs) with real inputs. On success adds
  /// real objects to `objects`, writes their ids (one per declared output) and returns true.
  virtual bool Evaluate(const StreamDecl& stream, const std::vector<int>& inputs, int call,
                        ObjectTable* objects, std::vector<int>* outputs) = 0;
  /// Whether an optimistic instance of stream(inputs) is worth creating (domain knowledge
  /// that prunes instances no plan can use, e.g. base motions between two view poses).
  virtual bool Relevant(const StreamDecl& stream, const std::vector<int>& inputs) { return true; }
  /// Value of cost function `function` (lower bound if an argument is optimistic).
  virtual double Cost(const std::string& function, const std::vector<int>& args) = 0;
};

struct FocusedOptions {
  SearchOptions search;
  int max_level = 3;     ///< max optimistic depth of a stream instance
  int max_failures = 2;  ///< empty calls before an instance is exhausted
  /// Retire (exhaust) an instance after this many of its samples were inputs of a stream call
  /// that failed (0: never). Bounds the re-binding of one cheap skeleton to fresh samples.
  int max_fruitless = 0;
  int max_iterations = 50;
  double cost_slack = 0.0;       ///< accept a real plan within (1 + slack) x the optimistic bound
  double deadline_s = kInfCost;  ///< core::MonotonicSeconds() deadline
};

struct PlanStep {
  int schema = -1;
  std::vector<int> args;  ///< real object ids
  double cost = 0.0;
};

struct FocusedResult {
  SearchStatus status = SearchStatus::kNoPlan;
  std::string reason;
  std::vector<PlanStep> plan;
  double cost = 0.0;
  int iterations = 0;
  int stream_calls = 0;
  int stream_failures = 0;
  double search_s = 0.0;  ///< wall time in Search() over all iterations [s]
  double ground_s = 0.0;  ///< wall time in Ground() over all iterations [s]
};

class FocusedSolver {
 public:
  FocusedSolver(const Domain& domain, const StreamSet& streams, ObjectTable* objects,
                StreamEvaluator* evaluator);
  FocusedResult Solve(const std::vector<Fact>& init, const std::vector<Fact>& goal,
                      const FocusedOptions& options);
  /// The real facts after Solve: the initial facts and those the evaluated stream calls
  /// certified (the task over real objects that the streams made; task_export.h).
  const std::vector<Fact>& real_facts() const { return real_facts_; }
  /// The task of the search whose skeleton became the answer (real and optimistic facts;
  /// optimistic objects keep their cost estimates) and that search's plan over it. Empty
  /// when no plan was found.
  const std::vector<Fact>& searched_facts() const { return searched_facts_; }
  const std::vector<PlanStep>& searched_plan() const { return searched_plan_; }

 private:
  struct Instance {
    int stream = -1;
    std::vector<int> inputs;
    int level = 0;
    std::vector<int> opt_outputs;
    bool opt_enabled = false;
    int calls = 0, failures = 0, fruitless = 0;
    bool exhausted = false;
  };

  void Instantiate(const FocusedOptions& options);
  int GetInstance(int stream, const std::vector<int>& inputs, bool optimistic);
  void MakeOptimistic(int idx);
  std::vector<Fact> CurrentFacts() const;
  void AddRealFact(const Fact& f);
  double StepCost(int schema, const std::vector<int>& args) const;
  std::vector<Fact> Certified(const Instance& in, const std::vector<int>& outputs) const;
  bool IsOptimistic(int obj) const { return objects_->optimistic(obj); }

  const Domain& domain_;
  const StreamSet& streams_;
  ObjectTable* objects_;
  StreamEvaluator* eval_;
  std::vector<Fact> real_facts_;
  std::vector<Fact> searched_facts_;
  std::vector<PlanStep> searched_plan_;
  std::vector<Instance> instances_;
  std::vector<int> producer_;  // object id -> optimistic instance (or -1)
  std::vector<int> level_;     // object id -> level
  struct KeyHash {
    size_t operator()(const std::vector<int>& v) const;
  };
  std::unordered_map<std::vector<int>, int, KeyHash> index_;
  std::unordered_set<std::string> real_fact_set_;
};

}  // namespace coco::planner
