// Pure conversions between the plain-data core types and the coco_lcm messages.
// Decoders validate what they read and throw transport::InvalidMessage naming the field,
// so a handler that calls them gets the channel + field in the logged error.
#pragma once

#include <string>

#include "coco/core/belief.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/core/llm_query.h"
#include "coco/core/robot.h"
#include "coco/transport/bus.h"
#include "coco_lcm/action_command_t.hpp"
#include "coco_lcm/action_status_t.hpp"
#include "coco_lcm/belief_t.hpp"
#include "coco_lcm/episode_report_t.hpp"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/llm_request_t.hpp"
#include "coco_lcm/memory_command_t.hpp"
#include "coco_lcm/memory_t.hpp"
#include "coco_lcm/observation_t.hpp"
#include "coco_lcm/plan_request_t.hpp"
#include "coco_lcm/plan_t.hpp"
#include "coco_lcm/robot_state_t.hpp"
#include "coco_lcm/sim_scenario_t.hpp"
#include "coco_lcm/world_layout_t.hpp"

namespace coco::transport {

/// Known layout -> message. Ground-truth objects are never encoded.
coco_lcm::world_layout_t EncodeWorld(const core::Household& known, int64_t utime);
core::Household DecodeWorld(const coco_lcm::world_layout_t& msg);

coco_lcm::robot_state_t EncodeRobotState(const core::RobotState& s, int64_t utime);
core::RobotState DecodeRobotState(const coco_lcm::robot_state_t& msg);

coco_lcm::action_command_t EncodeAction(const core::Action& a, int64_t command_id, int64_t utime);
core::Action DecodeAction(const coco_lcm::action_command_t& msg);

coco_lcm::action_status_t EncodeActionStatus(const core::ActionResult& r, int64_t command_id,
                                             core::ActionKind kind, int64_t utime);
core::ActionResult DecodeActionStatus(const coco_lcm::action_status_t& msg);

coco_lcm::observation_t EncodeObservation(const core::Observation& o, const core::CameraConfig& cam,
                                          int64_t utime);
core::Observation DecodeObservation(const coco_lcm::observation_t& msg);

/// `known` gives the room/surface names and order; `max_particles_per_surface` truncates the
/// particle summary (heaviest first is the exporter's job).
coco_lcm::belief_t EncodeBelief(const core::BeliefState& b, const core::Household& known,
                                int64_t utime, int max_particles_per_surface = 64);
/// Decodes against `known`: rooms and surfaces are matched by name; throws InvalidMessage if
/// they do not match the layout.
core::BeliefState DecodeBelief(const coco_lcm::belief_t& msg, const core::Household& known);

coco_lcm::plan_request_t EncodePlanRequest(const core::PlanRequest& r, int64_t utime);
core::PlanRequest DecodePlanRequest(const coco_lcm::plan_request_t& msg);

coco_lcm::plan_t EncodePlan(const core::Plan& p, int64_t utime);
core::Plan DecodePlan(const coco_lcm::plan_t& msg);

/// An LLM question as llm_request_t (`requester` names the asking node).
coco_lcm::llm_request_t EncodeLlmRequest(const core::LlmQuery& q, int64_t request_id,
                                         const std::string& requester, int64_t utime);
/// The question of a (validated) request; the kind is taken as is.
core::LlmQuery DecodeLlmRequest(const coco_lcm::llm_request_t& msg);
/// The answer carried by a reply (distribution, options, value).
core::LlmAnswer DecodeLlmAnswer(const coco_lcm::llm_reply_t& msg);

/// The household memory's summary (COCO_MEMORY).
coco_lcm::memory_t EncodeMemory(const core::MemorySummary& m, int64_t utime);
core::MemorySummary DecodeMemory(const coco_lcm::memory_t& msg);
/// A memory command (COCO_MEMORY_CMD): throws InvalidMessage for an unknown command.
void CheckMemoryCommand(const coco_lcm::memory_command_t& msg);

coco_lcm::episode_report_t EncodeEpisodeReport(const core::EpisodeReport& r, int64_t utime);
core::EpisodeReport DecodeEpisodeReport(const coco_lcm::episode_report_t& msg);

/// Simulation control (COCO_SIM_SCENARIO and its answer): load the household in a layout file.
struct SimScenario {
  enum class Status { kRequest = 0, kLoaded = 1, kFailed = 2 };
  int64_t request_id = 0;   ///< > 0, echoed in the answer
  std::string layout_path;  ///< request: the layout file (as the simulator's process sees it)
  Status status = Status::kRequest;
  std::string layout_name;  ///< answer: the loaded layout's name
  std::string reason;       ///< answer: why it failed
};
coco_lcm::sim_scenario_t EncodeSimScenario(const SimScenario& s, int64_t utime);
/// Throws InvalidMessage for request_id <= 0, an unknown status, or a request without a path.
SimScenario DecodeSimScenario(const coco_lcm::sim_scenario_t& msg);

}  // namespace coco::transport
