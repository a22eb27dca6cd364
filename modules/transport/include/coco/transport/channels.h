// Every LCM channel name, in one place.
#pragma once

namespace coco::transport {

inline constexpr const char* kWorld = "COCO_WORLD";
inline constexpr const char* kRobotState = "COCO_ROBOT_STATE";
inline constexpr const char* kActionCommand = "COCO_ACTION_CMD";
inline constexpr const char* kActionStatus = "COCO_ACTION_STATUS";
inline constexpr const char* kObservation = "COCO_OBSERVATION";
inline constexpr const char* kBelief = "COCO_BELIEF";
inline constexpr const char* kPlanRequest = "COCO_PLAN_REQUEST";
inline constexpr const char* kPlan = "COCO_PLAN";
inline constexpr const char* kLlmRequest = "COCO_LLM_REQUEST";
inline constexpr const char* kLlmReply = "COCO_LLM_REPLY";
inline constexpr const char* kTask = "COCO_TASK";
inline constexpr const char* kEpisodeReport = "COCO_EPISODE_REPORT";
inline constexpr const char* kHeartbeat = "COCO_HEARTBEAT";
// The estimator's household memory (what earlier tasks saw) and commands to it (forget).
inline constexpr const char* kMemory = "COCO_MEMORY";
inline constexpr const char* kMemoryCommand = "COCO_MEMORY_CMD";
// Simulation control (coco_sim only): load a household; the answer.
inline constexpr const char* kSimScenario = "COCO_SIM_SCENARIO";
inline constexpr const char* kSimScenarioStatus = "COCO_SIM_SCENARIO_STATUS";

}  // namespace coco::transport
