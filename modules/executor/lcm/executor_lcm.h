// The LCM side of coco_executor (the node's wiring, a library so it can be reused and tested
// over memq://): plan requests, commands and reports go out through LcmPort; the task, plan,
// status, observation, belief, robot-state and LLM-reply channels feed an EpisodeManager.
#pragma once

#include "coco/executor/episode_manager.h"
#include "coco/transport/bus.h"

namespace coco::executor {

/// EpisodePort over LCM: COCO_PLAN_REQUEST, COCO_ACTION_CMD, COCO_EPISODE_REPORT.
class LcmPort : public EpisodePort {
 public:
  explicit LcmPort(transport::Bus* bus) : bus_(bus) {}
  void RequestPlan(const core::PlanRequest& r) override;
  void SendAction(int64_t id, const core::Action& a) override;
  void Report(const core::EpisodeReport& r) override;

 private:
  transport::Bus* bus_;
};

/// Subscribes `m` to COCO_TASK, COCO_PLAN, COCO_ACTION_STATUS, COCO_OBSERVATION, COCO_BELIEF,
/// COCO_ROBOT_STATE and COCO_LLM_REPLY on `bus` (both must outlive the subscriptions).
void Wire(transport::Bus* bus, EpisodeManager* m);

}  // namespace coco::executor
