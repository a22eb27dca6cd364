// Message codecs of the services (coco/transport/codec.h): LLM requests and replies, the
// household memory and its commands, episode reports and simulator scenarios.
#include <algorithm>
#include <cmath>

#include "coco/transport/codec.h"
#include "codec_detail.h"

namespace coco::transport {

using detail::CheckCount;
using detail::CheckFinite;
using detail::CheckPositive;
using detail::DecodeBox;
using detail::EncodeBox;

coco_lcm::llm_request_t EncodeLlmRequest(const core::LlmQuery& q, int64_t request_id,
                                         const std::string& requester, int64_t utime) {
  coco_lcm::llm_request_t m;
  m.utime = utime;
  m.request_id = request_id;
  m.requester = requester;
  m.kind = static_cast<int8_t>(q.kind);
  m.object = q.object;
  m.other_object = q.other_object;
  m.options = q.options;
  m.num_options = static_cast<int32_t>(m.options.size());
  m.context = q.context;
  return m;
}

core::LlmQuery DecodeLlmRequest(const coco_lcm::llm_request_t& msg) {
  core::LlmQuery q;
  q.kind = static_cast<core::QueryKind>(msg.kind);
  q.object = msg.object;
  q.other_object = msg.other_object;
  q.options = msg.options;
  q.context = msg.context;
  return q;
}

core::LlmAnswer DecodeLlmAnswer(const coco_lcm::llm_reply_t& msg) {
  core::LlmAnswer a;
  a.distribution = msg.distribution;
  a.options = msg.options;
  a.value = msg.value;
  return a;
}

coco_lcm::memory_t EncodeMemory(const core::MemorySummary& s, int64_t utime) {
  coco_lcm::memory_t m;
  m.utime = utime;
  m.layout = s.layout;
  m.entries = s.entries;
  m.bytes = s.bytes;
  m.move_rate_per_h = s.move_rate_per_h;
  m.move_rate_lo_per_h = s.move_rate_lo_per_h;
  m.move_rate_hi_per_h = s.move_rate_hi_per_h;
  for (const auto& o : s.objects) {
    coco_lcm::remembered_object_t r;
    r.object_class = o.cls;
    r.surface = o.surface;
    for (int i = 0; i < 3; ++i) r.position[i] = o.position[i];
    r.last_seen_s = o.last_seen_s;
    r.p_there = o.p_there;
    m.objects.push_back(r);
  }
  m.num_objects = static_cast<int32_t>(m.objects.size());
  return m;
}

core::MemorySummary DecodeMemory(const coco_lcm::memory_t& m) {
  CheckCount(m.num_objects, m.objects.size(), "objects");
  if (m.entries < 0) throw InvalidMessage("field entries is negative");
  core::MemorySummary s;
  s.layout = m.layout;
  s.entries = m.entries;
  s.bytes = m.bytes;
  CheckFinite(m.move_rate_per_h, "move_rate_per_h");
  CheckFinite(m.move_rate_lo_per_h, "move_rate_lo_per_h");
  CheckFinite(m.move_rate_hi_per_h, "move_rate_hi_per_h");
  s.move_rate_per_h = m.move_rate_per_h;
  s.move_rate_lo_per_h = m.move_rate_lo_per_h;
  s.move_rate_hi_per_h = m.move_rate_hi_per_h;
  for (size_t i = 0; i < m.objects.size(); ++i) {
    const auto& r = m.objects[i];
    const std::string f = "objects[" + std::to_string(i) + "]";
    core::MemorySummary::Object o;
    o.cls = r.object_class;
    if (o.cls.empty()) throw InvalidMessage("field " + f + ".object_class is empty");
    o.surface = r.surface;
    for (int k = 0; k < 3; ++k) {
      CheckFinite(r.position[k], f + ".position");
      o.position[k] = r.position[k];
    }
    CheckFinite(r.last_seen_s, f + ".last_seen_s");
    o.last_seen_s = r.last_seen_s;
    if (!(r.p_there >= 0.0 && r.p_there <= 1.0))
      throw InvalidMessage("field " + f + ".p_there is outside [0,1]");
    o.p_there = r.p_there;
    s.objects.push_back(o);
  }
  return s;
}

void CheckMemoryCommand(const coco_lcm::memory_command_t& m) {
  if (m.command != coco_lcm::memory_command_t::FORGET)
    throw InvalidMessage("field command " + std::to_string(m.command) + " is not FORGET (1)");
}

coco_lcm::episode_report_t EncodeEpisodeReport(const core::EpisodeReport& r, int64_t utime) {
  coco_lcm::episode_report_t m;
  m.utime = utime;
  m.episode_id = r.episode_id;
  m.method = r.method;
  m.target_object = r.target_object;
  m.goal_surface = r.goal_surface;
  m.finished = r.finished;
  m.success = r.success;
  m.reason = r.reason;
  m.replans = r.replans;
  m.planning_s = r.planning_s;
  m.execution_s = r.execution_s;
  m.base_distance = r.base_distance;
  for (const auto& d : r.detects) {
    coco_lcm::detect_record_t dm;
    dm.object = d.object;
    dm.surface = d.surface;
    dm.room = d.room;
    dm.found = d.found;
    dm.belief = d.belief;
    dm.co_detected = d.co_detected;
    dm.num_co_detected = static_cast<int32_t>(dm.co_detected.size());
    m.detects.push_back(dm);
  }
  m.num_detects = static_cast<int32_t>(m.detects.size());
  m.fallbacks = r.fallbacks;
  m.num_fallbacks = static_cast<int32_t>(m.fallbacks.size());
  return m;
}

core::EpisodeReport DecodeEpisodeReport(const coco_lcm::episode_report_t& m) {
  CheckCount(m.num_detects, m.detects.size(), "detects");
  CheckCount(m.num_fallbacks, m.fallbacks.size(), "fallbacks");
  core::EpisodeReport r;
  r.episode_id = m.episode_id;
  r.method = m.method;
  r.target_object = m.target_object;
  r.goal_surface = m.goal_surface;
  r.finished = m.finished;
  r.success = m.success;
  r.reason = m.reason;
  r.replans = m.replans;
  r.planning_s = m.planning_s;
  r.execution_s = m.execution_s;
  r.base_distance = m.base_distance;
  for (const auto& dm : m.detects) {
    CheckCount(dm.num_co_detected, dm.co_detected.size(), "detects.co_detected");
    r.detects.push_back({dm.object, dm.surface, dm.room, dm.found != 0, dm.belief, dm.co_detected});
  }
  r.fallbacks = m.fallbacks;
  return r;
}

coco_lcm::sim_scenario_t EncodeSimScenario(const SimScenario& s, int64_t utime) {
  coco_lcm::sim_scenario_t m;
  m.utime = utime;
  m.request_id = s.request_id;
  m.layout_path = s.layout_path;
  m.status = static_cast<int8_t>(s.status);
  m.layout_name = s.layout_name;
  m.reason = s.reason;
  return m;
}

SimScenario DecodeSimScenario(const coco_lcm::sim_scenario_t& m) {
  if (m.request_id <= 0) throw InvalidMessage("field request_id must be > 0");
  if (m.status < coco_lcm::sim_scenario_t::REQUEST || m.status > coco_lcm::sim_scenario_t::FAILED)
    throw InvalidMessage("field status: unknown value " + std::to_string(m.status));
  SimScenario s;
  s.request_id = m.request_id;
  s.layout_path = m.layout_path;
  s.status = static_cast<SimScenario::Status>(m.status);
  s.layout_name = m.layout_name;
  s.reason = m.reason;
  if (s.status == SimScenario::Status::kRequest && s.layout_path.empty())
    throw InvalidMessage("field layout_path: empty in a request");
  return s;
}

}  // namespace coco::transport
