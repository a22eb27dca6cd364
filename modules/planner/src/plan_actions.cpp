#include "plan_actions.h"

#include <stdexcept>

#include "coco/core/actions.h"

namespace coco::planner {

void CheckDomainActions(const Domain& d) {
  for (const auto& a : d.actions) {
    const core::ActionSpec* spec = core::FindActionByPddl(a.name);
    if (!spec)
      throw PddlError(d.source + ": action '" + a.name +
                      "' is no row of the action table (coco/core/actions.h): the planner "
                      "cannot turn it into a robot action");
    if (static_cast<int>(a.params.size()) != spec->pddl_params)
      throw PddlError(d.source + ": action '" + a.name + "' must have " +
                      std::to_string(spec->pddl_params) +
                      " parameters (the planner reads them by position)");
  }
  for (const auto& spec : core::ActionTable()) {
    if (spec.pddl[0] == '\0') continue;
    bool found = false;
    for (const auto& a : d.actions) found = found || a.name == spec.pddl;
    if (!found) throw PddlError(d.source + ": the planner needs action '" + spec.pddl + "'");
  }
}

core::Action StepAction(const std::string& pddl_action, const std::vector<int>& args, double cost,
                        const std::function<const Payload&(int)>& at, const core::Household& h,
                        const std::string& object, const core::ObjectBelief* belief) {
  const core::ActionSpec* spec = core::FindActionByPddl(pddl_action);
  if (!spec)
    throw std::invalid_argument("plan step '" + pddl_action +
                                "' is no row of the action table (coco/core/actions.h)");
  if (static_cast<int>(args.size()) != spec->pddl_params)
    throw std::invalid_argument("plan step '" + pddl_action + "' has " +
                                std::to_string(args.size()) + " arguments, the table says " +
                                std::to_string(spec->pddl_params));
  core::Action act;
  act.kind = spec->kind;
  act.cost = cost;
  if (spec->surface_param >= 0) {
    act.object = object;
    const int si = at(args[spec->surface_param]).index;
    act.surface = h.surfaces.at(si).name;
    act.room = h.surfaces.at(si).room;
    // The bel(x_r, x_s) a look was charged for (core::DetectCost), reported by the executor.
    if (spec->Has(core::kFlagObserves)) act.belief = belief ? belief->SurfaceJoint(h, si) : 0.0;
  }
  if (spec->point_param >= 0) act.target = at(args[spec->point_param]).point;
  if (spec->path_param >= 0) act.path = at(args[spec->path_param]).path;
  if (spec->head_param >= 0) {
    const Payload& hq = at(args[spec->head_param]);
    act.head_pan = hq.pan;
    act.head_tilt = hq.tilt;
    act.head_height_m = hq.height;
  }
  return act;
}

}  // namespace coco::planner
