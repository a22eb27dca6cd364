// A small STRIPS + action-costs core: objects, grounding by relaxed reachability, and a
// weighted A* / GBFS search with h_max, h_add or h_FF. No geometry here: the belief-space
// planner (planner.h) and the unit tests drive it with parsed PDDL.
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <unordered_map>
#include <vector>

#include "coco/planner/pddl.h"

namespace coco::planner {

constexpr double kInfCost = std::numeric_limits<double>::infinity();

/// Every object the planner knows: problem objects, constants, and stream outputs.
class ObjectTable {
 public:
  /// Adds an object; returns its id. Throws std::invalid_argument on a duplicate name.
  int Add(const std::string& name, const std::string& type = "object", bool optimistic = false);
  int Find(const std::string& name) const;  ///< -1 if absent
  int size() const { return static_cast<int>(names_.size()); }
  const std::string& name(int id) const { return names_.at(id); }
  const std::string& type(int id) const { return types_.at(id); }
  bool optimistic(int id) const { return optimistic_.at(id) != 0; }

 private:
  std::vector<std::string> names_, types_;
  std::vector<uint8_t> optimistic_;
  std::unordered_map<std::string, int> index_;
};

/// A ground atom: predicate name + object ids.
struct Fact {
  std::string pred;
  std::vector<int> args;
};

/// Cost of a function term with its arguments bound to objects.
using CostFunction =
    std::function<double(const std::string& function, const std::vector<int>& args)>;

struct GroundAction {
  int schema = -1;            ///< index into Domain::actions
  std::vector<int> args;      ///< object ids, one per schema parameter
  std::vector<int> pre, neg;  ///< fluent fact ids (static ones are checked while grounding)
  std::vector<int> add, del;  ///< fluent fact ids
  double cost = 0.0;
};

/// The ground task: fluent facts are numbered 0..num_facts-1.
struct GroundTask {
  std::vector<std::vector<int>> facts;  ///< fact id -> [predicate index, arg ids...]
  std::vector<std::string> predicates;  ///< predicate index -> name
  std::vector<GroundAction> actions;
  std::vector<int> init;          ///< true fluent facts
  std::vector<int> goal;          ///< fluent facts that must hold
  bool goal_unreachable = false;  ///< a static goal fact is false (or a goal is never added)
  int num_facts() const { return static_cast<int>(facts.size()); }
  std::string FactName(int f, const ObjectTable& objects) const;
  std::string ActionName(int a, const Domain& d, const ObjectTable& objects) const;
};

/// Grounds `domain` over `objects` from the initial facts. Actions whose cost is infinite are
/// dropped. Parameters that appear in no positive precondition range over all objects of
/// their type. Throws std::invalid_argument for a fact with an undeclared predicate.
GroundTask Ground(const Domain& domain, const ObjectTable& objects, const std::vector<Fact>& init,
                  const std::vector<Fact>& goal, const CostFunction& cost);

enum class Heuristic { kBlind, kHMax, kHAdd, kHff };
const char* ToString(Heuristic h);

struct SearchOptions {
  Heuristic heuristic = Heuristic::kHff;
  double weight = 1.0;           ///< f = g + weight * h; weight < 0 means greedy best-first (f = h)
  double deadline_s = kInfCost;  ///< core::MonotonicSeconds() deadline
  int64_t max_expansions = 1000000;
  /// Deferred heuristic evaluation: a successor is queued with its parent's h minus the edge
  /// cost and evaluated when it first reaches the front (re-queued if its priority rises).
  /// Same expansion order as eager search for consistent h; far fewer evaluations.
  bool lazy = true;
};

enum class SearchStatus { kSolved, kNoPlan, kTimeout };
const char* ToString(SearchStatus s);

struct SearchResult {
  SearchStatus status = SearchStatus::kNoPlan;
  std::vector<int> plan;  ///< action ids into GroundTask::actions
  double cost = 0.0;
  int64_t expanded = 0;
  int64_t generated = 0;  ///< heuristic evaluations
};

SearchResult Search(const GroundTask& task, const SearchOptions& options);

/// Heuristic value of the initial state (for tests).
double EvaluateHeuristic(const GroundTask& task, Heuristic h, const std::vector<int>& state);

/// Classical planning on a parsed problem (function values from its :init).
struct ClassicalResult {
  ObjectTable objects;
  GroundTask task;
  SearchResult search;
  std::vector<std::string> plan;  ///< "(action a b)"
};
ClassicalResult SolveClassical(const Domain& domain, const Problem& problem,
                               const SearchOptions& options);
/// The grounding half of SolveClassical (search not run).
ClassicalResult GroundClassical(const Domain& domain, const Problem& problem);

}  // namespace coco::planner
