#include "coco/core/actions.h"

#include <stdexcept>

namespace coco::core {

const std::vector<ActionSpec>& ActionTable() {
  static const std::vector<ActionSpec> kTable = {
#define COCO_ACTION_ROW(e, wire, name, pddl, params, surface, point, path, head, flags, prep) \
  {ActionKind::e, wire, name, pddl, params, surface, point, path, head, flags, prep},
      COCO_ROBOT_ACTIONS(COCO_ACTION_ROW)
#undef COCO_ACTION_ROW
  };
  return kTable;
}

const ActionSpec* FindActionByWire(int wire) {
  for (const auto& s : ActionTable())
    if (s.wire == wire) return &s;
  return nullptr;
}

const ActionSpec& SpecOf(ActionKind kind) {
  const ActionSpec* s = FindActionByWire(static_cast<int>(kind));
  if (!s)
    throw std::invalid_argument("action kind " + std::to_string(static_cast<int>(kind)) +
                                " is not in the action table (coco/core/actions.h)");
  return *s;
}

const ActionSpec* FindActionByPddl(const std::string& pddl) {
  if (pddl.empty()) return nullptr;
  for (const auto& s : ActionTable())
    if (pddl == s.pddl) return &s;
  return nullptr;
}

const char* ToString(ActionKind k) {
  const ActionSpec* s = FindActionByWire(static_cast<int>(k));
  return s ? s->name : "unknown";
}

}  // namespace coco::core
