// From plan steps to robot actions, by the action table (coco/core/actions.h): each PDDL
// action of the domain is a row's, read at the row's parameter positions. Internal to
// coco_planner.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "coco/core/belief.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/planner/pddl.h"
#include "payload.h"

namespace coco::planner {

/// Every action of `domain` must be a row of the action table with that many parameters
/// (the extraction reads them by position), and every row the planner plans must be in the
/// domain. Throws PddlError naming the domain file and the action.
void CheckDomainActions(const Domain& domain);

/// The core::Action of the plan step `pddl_action`(args): the row of that PDDL action (none:
/// std::invalid_argument naming it), its surface, point, trajectory and head read through
/// `at` (object id -> Payload) at the row's positions. `object` is the request's target; a
/// look (kFlagObserves) carries bel(x_r, x_s) of its surface in `belief` (may be null).
core::Action StepAction(const std::string& pddl_action, const std::vector<int>& args, double cost,
                        const std::function<const Payload&(int)>& at, const core::Household& h,
                        const std::string& object, const core::ObjectBelief* belief);

}  // namespace coco::planner
