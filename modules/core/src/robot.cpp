#include "coco/core/robot.h"

#include "coco/core/episode.h"

#include <algorithm>

namespace coco::core {

double DetectCost(double bel, double c_a, double max_cost) {
  return bel > 0.0 ? std::min(max_cost, c_a / bel) : max_cost;
}

const char* ToString(ActionOutcome o) {
  switch (o) {
    case ActionOutcome::kRunning:
      return "running";
    case ActionOutcome::kSucceeded:
      return "succeeded";
    case ActionOutcome::kFailed:
      return "failed";
    case ActionOutcome::kPreempted:
      return "preempted";
    case ActionOutcome::kRejected:
      return "rejected";
  }
  return "unknown";
}

CameraPose CameraOf(const CameraConfig& cam, const RobotState& s) {
  return CameraFromRobot(cam, s.base, s.head_pan, s.head_tilt, s.head_height_m);
}

const char* ToString(PlanStatus s) {
  switch (s) {
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kNoPlan:
      return "no plan";
    case PlanStatus::kTimeout:
      return "timeout";
    case PlanStatus::kInvalidInput:
      return "invalid input";
  }
  return "unknown";
}

}  // namespace coco::core
