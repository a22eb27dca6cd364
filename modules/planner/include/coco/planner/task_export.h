// The task a plan request searched, written as PDDL for an outside planner, and plans read
// back against it (docs/planner.md, "The task as PDDL"). What is written is the task after
// the streams: every real object (the problem's and every stream output drawn while
// solving), the real facts (the initial ones and those the evaluated stream calls
// certified), and the cost of every reachable action as an integer `(= (f args) n)`. The
// optimistic objects of the focused solver are left out: an outside planner's optimum on
// this task is the cheapest plan over the samples this request drew.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coco/planner/focused.h"
#include "coco/planner/pddl.h"
#include "coco/planner/strips.h"

namespace coco::planner {

/// Exported costs are integers: round(kExportCostScale x cost). MoveCost is 1 + metres
/// driven, so one unit is a millimetre of driving; DetectCost's clip (detect_cost.max, 1000)
/// is 10^6 units. Rounding moves a plan's cost by at most 0.0005 per action, under 0.05 % of
/// any plan here (every plan moves at least once, MoveCost >= 1).
constexpr double kExportCostScale = 1000.0;
/// round(kExportCostScale x cost); throws std::invalid_argument if cost is negative or not
/// finite (such an action is not in the task).
int64_t ExportCost(double cost);

struct TaskExport {
  std::string domain;             ///< PDDL domain (:action-costs, function-valued costs)
  std::string problem;            ///< PDDL problem (integer cost values, :metric)
  std::vector<std::string> plan;  ///< the given plan, one "(action arg ...)" per step
  int64_t plan_cost = 0;          ///< sum of ExportCost of its steps' costs
  int num_objects = 0;            ///< real objects written
  int num_facts = 0;              ///< initial facts written (without cost values)
  int num_cost_values = 0;        ///< (= (f args) n) written
  int num_actions = 0;            ///< reachable ground actions (relaxed), what they price
};

/// Writes a task over the objects that `facts`, `goal` and `plan` name. `objects`: the
/// solver's table; `facts`: real facts (FocusedSolver::real_facts()) or, `with_optimistic`,
/// the facts of a search (searched_facts(); optimistic objects are written "opt-<name>");
/// `cost`: the cost functions the search used, called with the table's ids; `plan`: its steps,
/// whose costs are rounded as charged, not recomputed.
TaskExport ExportTask(const Domain& domain, const ObjectTable& objects,
                      const std::vector<Fact>& facts, const std::vector<Fact>& goal,
                      const CostFunction& cost, const std::vector<PlanStep>& plan,
                      const std::string& problem_name, bool with_optimistic = false);

/// The domain as PDDL (lower case, one action per block); numeric cost constants are
/// written as ExportCost integers.
std::string WriteDomain(const Domain& d);

/// A plan in Fast Downward's plan-file format: one step per line, then "; cost = N".
std::string WritePlan(const std::vector<std::string>& steps, int64_t cost);

struct PlanCheck {
  bool valid = false;
  std::string reason;  ///< why not, naming the step ("step 3 (pick ...): ...")
  double cost = 0.0;   ///< sum of the steps' costs (exported tasks: integer units)
  int steps = 0;
};

/// Reads `plan_text` (Fast Downward's plan-file format: one "(action arg ...)" per line, ';'
/// starts a comment) against a parsed problem and simulates it: every step must name an
/// action and objects of the problem, its preconditions must hold and its cost be defined;
/// the goal must hold after the last step. An invalid plan is a value (valid = false); a line
/// that is not a step throws PddlError "source:line: expected ..., got ...".
PlanCheck CheckPlan(const Domain& domain, const Problem& problem, const std::string& plan_text,
                    const std::string& source);

}  // namespace coco::planner
