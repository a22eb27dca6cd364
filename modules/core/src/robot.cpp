#include "coco/core/robot.h"

namespace coco::core {

const char* ToString(ActionKind k) {
  switch (k) {
    case ActionKind::kMoveBase: return "move_base";
    case ActionKind::kMoveHead: return "move_head";
    case ActionKind::kDetect: return "detect";
    case ActionKind::kPick: return "pick";
    case ActionKind::kPlace: return "place";
  }
  return "unknown";
}

const char* ToString(ActionOutcome o) {
  switch (o) {
    case ActionOutcome::kRunning: return "running";
    case ActionOutcome::kSucceeded: return "succeeded";
    case ActionOutcome::kFailed: return "failed";
    case ActionOutcome::kPreempted: return "preempted";
    case ActionOutcome::kRejected: return "rejected";
  }
  return "unknown";
}

}  // namespace coco::core
