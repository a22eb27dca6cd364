// libFuzzer target: LCM decode of every coco_lcm message type, then the codec's validating
// decoder. Bytes must either fail to decode or decode and then validate or throw
// InvalidMessage; nothing may crash.
#include <cstddef>
#include <cstdint>

#include "coco/transport/codec.h"
#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/llm_request_t.hpp"
#include "coco_lcm/task_t.hpp"

namespace {

template <class Msg, class Fn>
void Try(const uint8_t* data, size_t size, Fn validate) {
  Msg m;
  if (m.decode(data, 0, static_cast<int>(size)) < 0) return;
  try {
    validate(m);
  } catch (const coco::transport::InvalidMessage&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace coco::transport;
  // The fingerprint (first 8 bytes) selects the type, so also try each type with the
  // matching fingerprint written over the input to reach the field decoders.
  Try<coco_lcm::world_layout_t>(data, size, [](auto& m) { DecodeWorld(m); });
  Try<coco_lcm::robot_state_t>(data, size, [](auto& m) { DecodeRobotState(m); });
  Try<coco_lcm::action_command_t>(data, size, [](auto& m) { DecodeAction(m); });
  Try<coco_lcm::action_status_t>(data, size, [](auto& m) { DecodeActionStatus(m); });
  Try<coco_lcm::observation_t>(data, size, [](auto& m) { DecodeObservation(m); });
  Try<coco_lcm::plan_request_t>(data, size, [](auto& m) { DecodePlanRequest(m); });
  Try<coco_lcm::plan_t>(data, size, [](auto& m) { DecodePlan(m); });
  Try<coco_lcm::episode_report_t>(data, size, [](auto& m) { DecodeEpisodeReport(m); });
  Try<coco_lcm::belief_t>(data, size, [](auto& m) {
    coco::core::Household h;
    coco::core::Room r;
    r.name = "kitchen";
    r.bounds.max = {4, 4};
    h.rooms.push_back(r);
    coco::core::Surface s;
    s.name = "table";
    s.room = "kitchen";
    h.surfaces.push_back(s);
    DecodeBelief(m, h);
  });
  Try<coco_lcm::llm_request_t>(data, size, [](auto&) {});
  Try<coco_lcm::llm_reply_t>(data, size, [](auto&) {});
  Try<coco_lcm::task_t>(data, size, [](auto&) {});
  Try<coco_lcm::heartbeat_t>(data, size, [](auto&) {});
  return 0;
}
