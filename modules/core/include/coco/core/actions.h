// The robot's actions: one row per action kind, the one definition every layer reads (the
// codec, the planner's plan extraction, the executor, the narrator, the estimator node, the
// simulator, the HSR bridge and RViz). docs/planner.md, "Adding a robot action", lists what
// else a new action needs (its PDDL action, the simulator's and the bridge's behaviour).
//
// A row: X(enumerator, wire value (= the action_command_t constant), name (logs, narration),
//          PDDL action name ("" = not planned), PDDL parameters, and the parameter positions
//          the plan extraction reads (-1 = none): surface, point (belief / place pose),
//          base trajectory, head configuration; then what the action does: flags below;
//          the narration's word between object and surface ("" = none)).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace coco::core {

/// What an action does, as the layers that react to it ask.
enum ActionFlag : uint32_t {
  kFlagNone = 0,
  kFlagMovesBase = 1u << 0,  ///< carries a base path (must not be empty on the wire)
  kFlagHead = 1u << 1,       ///< carries head pan / tilt / camera height
  kFlagObserves = 1u << 2,   ///< a look: the robot returns an observation; the executor runs
                             ///< a plan up to and including the first one, then replans
  kFlagPicks = 1u << 3,      ///< the gripper takes `object`
  kFlagPlaces = 1u << 4,     ///< `object` is put at `target` on `surface` (household memory)
  kFlagRoom = 1u << 5,       ///< narration names the surface's room
  kFlagPanTilt = 1u << 6,    ///< narration gives pan and tilt
};

// clang-format off
#define COCO_CORE_ROBOT_ACTIONS(X)                                                             \
  X(kMoveBase, 1, "move_base", "move_base", 3, -1, -1,  2, -1, kFlagMovesBase, "")             \
  X(kMoveHead, 2, "move_head", "",          0, -1, -1, -1, -1, kFlagHead | kFlagPanTilt, "")   \
  X(kDetect,   3, "detect",    "detect",    7,  1,  3, -1,  5,                                 \
    kFlagHead | kFlagObserves | kFlagRoom, "@")                                               \
  X(kPick,     4, "pick",      "pick",      5,  2,  1, -1, -1, kFlagPicks, "from")            \
  X(kPlace,    5, "place",     "place",     5,  2,  1, -1, -1, kFlagPlaces, "on")
// clang-format on

// A test build (tests/action_table/) adds a dummy row to show that the codec, the plan
// extraction and the narrator accept it together; no product build defines this.
#ifdef COCO_TEST_DUMMY_ACTION
#define COCO_ROBOT_ACTIONS(X) \
  COCO_CORE_ROBOT_ACTIONS(X)  \
  X(kWave, 6, "wave", "wave", 1, -1, -1, -1, -1, kFlagNone, "")
#else
#define COCO_ROBOT_ACTIONS(X) COCO_CORE_ROBOT_ACTIONS(X)
#endif

/// Numeric values equal the action_command_t constants (checked in the codec).
enum class ActionKind : int8_t {
#define COCO_ACTION_ENUM(e, wire, ...) e = wire,
  COCO_ROBOT_ACTIONS(COCO_ACTION_ENUM)
#undef COCO_ACTION_ENUM
};

struct ActionSpec {
  ActionKind kind;
  int8_t wire;        ///< action_command_t.kind
  const char* name;   ///< "move_base"
  const char* pddl;   ///< the PDDL action that plans it; "" = the planner never plans it
  int pddl_params;    ///< its parameter count (the planner checks the domain against it)
  int surface_param;  ///< PDDL parameter positions the plan extraction reads, -1 = none
  int point_param;
  int path_param;
  int head_param;
  uint32_t flags;           ///< ActionFlag bits
  const char* preposition;  ///< narration: "<object> <preposition> <surface>"; "" = none
  bool Has(ActionFlag f) const { return (flags & f) != 0; }
};

/// Every row, in wire order.
const std::vector<ActionSpec>& ActionTable();
/// The row of `kind`; throws std::invalid_argument naming the value if there is none.
const ActionSpec& SpecOf(ActionKind kind);
/// The row with this wire value, or null.
const ActionSpec* FindActionByWire(int wire);
/// The row whose PDDL action is `pddl` (lower case), or null.
const ActionSpec* FindActionByPddl(const std::string& pddl);
/// The row's name, "unknown(<value>)" for a value without one (logs of bad input).
const char* ToString(ActionKind k);

}  // namespace coco::core
