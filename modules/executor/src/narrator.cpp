#include "coco/executor/narrator.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <vector>

namespace coco::executor {
namespace {

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

}  // namespace

// Read from the action table (coco/core/actions.h): a row's flags say what the line shows; a
// kind without a row throws (as the codec and the planner reject it).
std::string DescribeAction(const core::Action& a) {
  const core::ActionSpec& spec = core::SpecOf(a.kind);
  std::ostringstream os;
  os << spec.name;
  if (spec.Has(core::kFlagMovesBase) && !a.path.empty()) {
    os << " to (" << Fixed(a.path.back().x, 2) << ", " << Fixed(a.path.back().y, 2) << ") "
       << Fixed(core::PathLength(a.path), 1) << " m";
  }
  if (spec.Has(core::kFlagPanTilt))
    os << " pan " << Fixed(a.head_pan, 2) << " tilt " << Fixed(a.head_tilt, 2);
  if (spec.preposition[0] != '\0') {
    os << " " << a.object << " " << spec.preposition << " " << a.surface;
    if (spec.Has(core::kFlagRoom)) os << " (" << a.room << ")";
  }
  if (spec.Has(core::kFlagObserves)) {
    // The belief DetectCost was charged for (the planner's c_a / bel, clipped): the belief
    // itself, not 1 / cost, which is bel / c_a and wrong again under the clip.
    if (a.belief > 0) os << " bel=" << Fixed(a.belief, 3);
    if (a.cost > 0) os << " cost=" << Fixed(a.cost, 1);
  }
  if (spec.Has(core::kFlagHead) && a.head_height_m > 0.0)
    os << " head " << Fixed(a.head_height_m, 2) << " m";
  return os.str();
}

Narrator::Narrator(std::string target, std::string artifacts_dir, std::ostream* out)
    : target_(std::move(target)), artifacts_(std::move(artifacts_dir)), out_(out) {
  if (!artifacts_.empty()) std::filesystem::create_directories(artifacts_);
}

void Narrator::OnWorld(const core::Household& known) {
  if (!world_) {
    *out_ << "world: " << known.name << ", " << known.rooms.size() << " rooms, "
          << known.surfaces.size() << " surfaces" << std::endl;
  }
  world_ = known;
}

void Narrator::OnPlan(const core::Plan& plan) {
  if (plan.request_id == last_plan_) return;
  last_plan_ = plan.request_id;
  ++step_;
  *out_ << "[step " << step_ << "] plan " << plan.request_id << ": " << core::ToString(plan.status)
        << ", cost " << Fixed(plan.cost, 2) << ", planned in " << Fixed(plan.planning_time_s, 3)
        << " s";
  if (!plan.reason.empty()) *out_ << " (" << plan.reason << ")";
  *out_ << std::endl;
  for (const auto& a : plan.actions) *out_ << "           - " << DescribeAction(a) << std::endl;
}

void Narrator::OnCommand(int64_t id, const core::Action& a) {
  if (commands_.count(id)) return;  // a re-send
  commands_[id] = a;
  *out_ << "[step " << step_ << "] -> " << DescribeAction(a) << std::endl;
}

void Narrator::OnStatus(int64_t id, const core::ActionResult& r) {
  if (r.outcome == core::ActionOutcome::kRunning) return;
  auto it = commands_.find(id);
  const std::string what =
      it == commands_.end() ? "command " + std::to_string(id) : core::ToString(it->second.kind);
  *out_ << "[step " << step_ << "]    " << what << " " << core::ToString(r.outcome) << " in "
        << Fixed(r.duration_s, 1) << " s";
  if (!r.reason.empty()) *out_ << ": " << r.reason;
  *out_ << std::endl;
}

void Narrator::OnObservation(const core::Observation& o) {
  bool found = false;
  std::vector<std::string> seen;
  for (const auto& d : o.detections) {
    if (d.object_class == target_) found = true;
    seen.push_back(d.object_class + (d.surface.empty() ? "" : "@" + d.surface));
  }
  *out_ << "[step " << step_ << "]    detect on "
        << (o.looked_at_surface.empty() ? "?" : o.looked_at_surface) << ": "
        << (found ? "FOUND " + target_ : target_ + " not seen") << "; saw ";
  if (seen.empty()) *out_ << "nothing";
  for (size_t i = 0; i < seen.size(); ++i) *out_ << (i ? ", " : "") << seen[i];
  *out_ << std::endl;
}

void Narrator::OnBelief(const core::BeliefState& b) {
  if (b.seq == last_belief_seq_ || !world_) return;
  last_belief_seq_ = b.seq;
  const core::ObjectBelief* ob = b.Find(target_);
  if (!ob) return;
  *out_ << "[step " << step_ << "]    belief " << target_ << " (seq " << b.seq
        << "): " << TopOfBelief(*world_, *ob, 3);
  if (render_ && !artifacts_.empty()) {
    char name[64];
    std::snprintf(name, sizeof(name), "belief_%03lld.png", static_cast<long long>(b.seq));
    const std::string path = (std::filesystem::path(artifacts_) / name).string();
    try {
      render_(*world_, robot_, b, target_, path);
      *out_ << "  [" << path << "]";
    } catch (const std::exception& e) {
      *out_ << "  [render failed: " << e.what() << "]";
    }
  }
  *out_ << std::endl;
}

void Narrator::OnFinished(const core::EpisodeReport& r) {
  *out_ << "detect sequence:" << std::endl;
  for (size_t i = 0; i < r.detects.size(); ++i) {
    const auto& d = r.detects[i];
    *out_ << "  detect ?" << d.object << " ?" << d.surface << " ?" << d.room << " (" << (i + 1)
          << ") " << (d.found ? "found" : "not found");
    if (!d.co_detected.empty()) {
      *out_ << ", saw";
      for (const auto& c : d.co_detected) *out_ << " " << c;
    }
    *out_ << std::endl;
  }
  for (const auto& f : r.fallbacks) *out_ << "fallback used: " << f << std::endl;
  if (!r.success) *out_ << "episode failed: " << r.reason << std::endl;
  *out_ << EpisodeLine(r) << std::endl;
}

void Narrator::OnMemory(const core::MemorySummary& m) {
  if (memory_told_) return;
  memory_told_ = true;
  *out_ << MemoryLine(m, 3) << std::endl;
}

std::string Narrator::MemoryLine(const core::MemorySummary& m, int n) {
  std::vector<const core::MemorySummary::Object*> objs;
  for (const auto& o : m.objects) objs.push_back(&o);
  std::stable_sort(objs.begin(), objs.end(),
                   [](auto* a, auto* b) { return a->p_there > b->p_there; });
  std::ostringstream os;
  os << "memory: " << m.entries << " entries, " << m.objects.size() << " objects remembered";
  if (!objs.empty()) {
    os << " (";
    for (int i = 0; i < n && i < static_cast<int>(objs.size()); ++i)
      os << (i ? ", " : "") << objs[i]->cls << " on " << objs[i]->surface << " "
         << Fixed(objs[i]->p_there, 2);
    os << (static_cast<int>(objs.size()) > n ? ", ...)" : ")");
  }
  os << ", people move an object about " << Fixed(m.move_rate_per_h, 3) << " times an hour ["
     << Fixed(m.move_rate_lo_per_h, 3) << ", " << Fixed(m.move_rate_hi_per_h, 3) << "]";
  return os.str();
}

std::string Narrator::TopOfBelief(const core::Household& h, const core::ObjectBelief& b, int n) {
  std::vector<std::pair<double, int>> joint;
  for (size_t s = 0; s < h.surfaces.size() && s < b.surface_given_room.size(); ++s) {
    joint.push_back({b.SurfaceJoint(h, static_cast<int>(s)), static_cast<int>(s)});
  }
  std::stable_sort(joint.begin(), joint.end(), [](auto& a, auto& c) { return a.first > c.first; });
  std::ostringstream os;
  for (int i = 0; i < n && i < static_cast<int>(joint.size()); ++i) {
    const auto& s = h.surfaces[joint[i].second];
    os << (i ? " | " : "") << s.name << "/" << s.room << " " << Fixed(joint[i].first, 3);
  }
  return os.str();
}

std::string Narrator::EpisodeLine(const core::EpisodeReport& r) {
  return "episode: success=" + std::to_string(r.success ? 1 : 0) +
         " replans=" + std::to_string(r.replans) + " detects=" + std::to_string(r.detects.size()) +
         " planning_s=" + Fixed(r.planning_s, 2) + " execution_s=" + Fixed(r.execution_s, 1);
}

}  // namespace coco::executor
