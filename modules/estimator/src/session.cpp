#include "coco/estimator/session.h"

#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coco/core/util.h"

namespace coco::estimator {

namespace {
bool SameLayout(const core::Household& a, const core::Household& b) {
  if (a.rooms.size() != b.rooms.size() || a.surfaces.size() != b.surfaces.size()) return false;
  for (size_t i = 0; i < a.rooms.size(); ++i)
    if (a.rooms[i].name != b.rooms[i].name) return false;
  for (size_t i = 0; i < a.surfaces.size(); ++i)
    if (a.surfaces[i].name != b.surfaces[i].name || a.surfaces[i].room != b.surfaces[i].room)
      return false;
  return a.object_classes == b.object_classes && a.obstacles.size() == b.obstacles.size();
}
}  // namespace

Session::Session(EstimatorConfig cfg, core::CameraConfig camera, uint64_t seed,
                 VisibilityFactory make_visibility, int64_t first_request_id)
    : cfg_(std::move(cfg)),
      camera_(camera),
      seed_(seed),
      make_visibility_(std::move(make_visibility)),
      next_id_(first_request_id) {
  ParseMethod(cfg_.method);  // fail early on a bad method name
}

void Session::SetPendingSnapshot(std::string bytes, std::string source) {
  snapshot_ = std::move(bytes);
  snapshot_source_ = std::move(source);
  TryInitialize();
}

void Session::Reset() {
  est_.reset();
  pending_.clear();
  inputs_ = {};
  buffered_.clear();
}

void Session::SetWorld(const core::Household& known) {
  if (known_ && SameLayout(*known_, known)) return;
  if (known_)
    spdlog::info("estimator: new layout '{}': belief reset, household memory cleared", known.name);
  Reset();  // the estimator refers to the old visibility model: drop it first
  memory_.reset();
  known_ = known;
  vis_ = make_visibility_(*known_);
  if (cfg_.memory.enabled)
    memory_.emplace(*known_, cfg_.memory, cfg_.p_fn, cfg_.p_fp, cfg_.particle_height_m);
  TryInitialize();
}

void Session::SetTask(const std::vector<std::string>& task_objects, const std::string& episode_id,
                      double time_s) {
  if (task_objects.empty()) throw std::invalid_argument("task: no target object");
  if (task_objects == task_objects_ && episode_id == episode_) return;
  if (!task_objects_.empty())
    spdlog::info("estimator: new task (episode '{}'): belief reset{}", episode_id,
                 memory_ && !memory_->empty()
                     ? ", household memory of " + std::to_string(memory_->size()) + " entries kept"
                     : "");
  task_objects_ = task_objects;
  episode_ = episode_id;
  task_time_s_ = time_s;
  Reset();
  TryInitialize();
}

void Session::OnActionResult(const core::Action& action, const core::ActionResult& result,
                             double time_s) {
  if (!memory_ || !known_ || !core::SpecOf(action.kind).Has(core::kFlagPlaces) ||
      result.outcome != core::ActionOutcome::kSucceeded)
    return;
  const int s = known_->SurfaceIndex(action.surface);
  if (s < 0 || action.object.empty() || !action.target.allFinite()) return;
  memory_->RecordPlaced(time_s, episode_, action.object, s, action.target);
  ++changes_;
}

void Session::Forget(const std::string& reason) {
  if (!memory_) return;
  spdlog::info("estimator: household memory of {} entries forgotten ({})", memory_->size(),
               reason.empty() ? "asked" : reason);
  memory_->Clear();
  ++changes_;
}

void Session::AddQuery(const LlmQuery& q) {
  const std::string key = q.Key();
  for (const auto& [id, p] : pending_)
    if (p.Key() == key) return;
  pending_[next_id_++] = q;
}

void Session::RestoreSnapshot() {
  const std::string source = snapshot_source_;
  nlohmann::json j;
  try {
    j = nlohmann::json::from_cbor(std::vector<uint8_t>(snapshot_.begin(), snapshot_.end()));
  } catch (const std::exception& e) {
    spdlog::warn("estimator: snapshot {} not restored: not CBOR: {}", source, e.what());
    return;
  }
  nlohmann::json belief = j;  // version 1: the belief alone
  if (j.is_object() && j.value("format", "") == "coco_estimator_snapshot" &&
      j.value("version", 0) == 2) {
    belief = j.value("belief", nlohmann::json());
    const nlohmann::json mem = j.value("memory", nlohmann::json());
    if (memory_ && !mem.is_null()) {
      try {
        memory_->FromJson(mem);
        spdlog::info("estimator: restored household memory of {} entries from {}", memory_->size(),
                     source);
      } catch (const std::exception& e) {
        // A corrupt memory costs the memory, never the process or the belief.
        memory_error_ = "snapshot " + source + ": household memory not restored: " + e.what();
        spdlog::warn("estimator: {}; starting without memory", memory_error_);
      }
      ++changes_;
    }
  }
  if (belief.is_null()) return;
  auto est = std::make_unique<Estimator>(*known_, cfg_, camera_, vis_.get(), seed_);
  try {
    est->RestoreJson(belief);
    if (!task_objects_.empty() && (est->task_objects() != task_objects_ || est->tag() != episode_))
      throw std::invalid_argument("it is of episode '" + est->tag() + "', the task is '" +
                                  episode_ + "'");
    est_ = std::move(est);
    task_objects_ = est_->task_objects();
    episode_ = est_->tag();
    inputs_ = est_->semantics();
    detail_ = "restored belief seq=" + std::to_string(est_->seq()) + " of episode '" + est_->tag() +
              "' from " + source;
    spdlog::info("estimator: {}", detail_);
    ++changes_;
  } catch (const std::exception& e) {
    spdlog::warn("estimator: snapshot {} not restored: {}", source, e.what());
  }
}

void Session::TryInitialize() {
  if (!known_ || ready()) return;
  if (!snapshot_.empty()) {
    RestoreSnapshot();
    snapshot_.clear();
    if (ready()) {
      ApplyBuffered();
      return;
    }
  }
  if (task_objects_.empty()) {
    detail_ = "waiting for task";
    return;
  }
  const MethodSpec m = ParseMethod(cfg_.method, cfg_.human_prior_colocation);
  if (m.prior == PriorSource::kGiven) {
    detail_ = "method " + m.name + " needs given priors, which no LCM message carries";
    spdlog::error("estimator: {}", detail_);
    return;
  }
  const auto missing = Missing(RequiredQueries(*known_, task_objects_, m), inputs_);
  if (!missing.empty()) {
    for (const auto& q : missing) AddQuery(q);
    detail_ = "waiting for " + std::to_string(missing.size()) + " LLM answers";
    return;
  }
  est_ = std::make_unique<Estimator>(*known_, cfg_, camera_, vis_.get(), seed_);
  est_->Initialize(task_objects_, inputs_);
  est_->set_tag(episode_);
  detail_ = "tracking " + std::to_string(task_objects_.size()) + " object(s), method " + m.name;
  if (memory_ && !memory_->empty()) {
    // The task's time, or (unknown, or a clock behind the memory's) the newest memory.
    const double now = std::isfinite(task_time_s_) ? std::max(task_time_s_, memory_->last_time_s())
                                                   : memory_->last_time_s();
    est_->ApplyMemory(*memory_, now);
    detail_ += ", household memory of " + std::to_string(memory_->size()) + " entries";
  }
  spdlog::info("estimator: {}", detail_);
  ++changes_;
  ApplyBuffered();
}

void Session::ApplyBuffered() {
  auto buffered = std::move(buffered_);
  buffered_.clear();
  for (const auto& o : buffered) {
    try {
      OnObservation(o);
    } catch (const std::exception& e) {
      spdlog::warn("estimator: buffered observation {} rejected: {}", o.command_id, e.what());
    }
  }
}

std::vector<Session::Outgoing> Session::Pending() const {
  std::vector<Outgoing> out;
  for (const auto& [id, q] : pending_) out.push_back({id, q});
  return out;
}

bool Session::OnAnswer(int64_t id, QueryKind kind, const std::string& object,
                       const std::string& other_object, const LlmAnswer& answer) {
  auto it = pending_.find(id);
  if (it == pending_.end()) return false;
  const LlmQuery q = it->second;
  if (q.kind != kind || q.object != object || q.other_object != other_object) return false;
  if (kind == QueryKind::kLgbu) {
    if (!ready()) return false;
    est_->ApplyLgbu(q, answer);  // throws std::invalid_argument on a malformed answer
    pending_.erase(it);
    ++changes_;
    return true;
  }
  StoreAnswer(q, answer, &inputs_);  // throws on a malformed answer; the query stays pending
  pending_.erase(it);
  if (ready()) {
    est_->UpdateSemantics(inputs_);
    ++changes_;
  } else {
    TryInitialize();
    if (detail_.rfind("waiting for", 0) == 0 && !ready())
      detail_ = "waiting for " + std::to_string(pending_.size()) + " LLM answers";
  }
  return true;
}

std::optional<UpdateReport> Session::OnObservation(const core::Observation& obs) {
  if (known_) {
    const std::string bad = ValidateObservation(*known_, obs);
    if (!bad.empty()) throw std::invalid_argument(bad);
  }
  if (!ready()) {
    buffered_.push_back(obs);
    return std::nullopt;
  }
  UpdateReport rep = est_->Update(obs);
  if (rep.status == UpdateStatus::kDuplicate)
    spdlog::info("observation of command {} already applied; ignored", obs.command_id);
  if (rep.status != UpdateStatus::kApplied) return rep;
  ++changes_;
  if (memory_) {
    std::vector<HouseholdMemory::Detection> seen;
    for (const auto& d : obs.detections) {
      const int s = est_->ResolveSurface(d);
      if (s >= 0) seen.push_back({d.object_class, s, d.position, d.size});
    }
    memory_->RecordLook(obs.time_s, episode_, est_->CellCoverage(obs.camera, *memory_), seen);
  }
  for (const auto& q : rep.lgbu_queries) AddQuery(q);
  if (!rep.unknown_classes.empty()) {
    const MethodSpec& m = est_->method();
    for (const auto& q :
         Missing(RequiredQueries(*known_, task_objects_, m, rep.unknown_classes), inputs_))
      if (q.kind == QueryKind::kSimilarity || q.kind == QueryKind::kToggle) AddQuery(q);
  }
  return rep;
}

int Session::TakeChanges() {
  const int c = changes_;
  changes_ = 0;
  return c;
}

bool Session::CommitChanges(const std::string& snapshot_path) {
  if (changes_ == 0 || !known_) return false;
  if (!snapshot_path.empty() && (ready() || memory_)) {
    const std::filesystem::path p(snapshot_path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    core::WriteFileAtomic(snapshot_path, Snapshot());  // throws: the changes stay pending
  }
  changes_ = 0;
  return ready();
}

std::string Session::Snapshot() const {
  nlohmann::json j;
  j["format"] = "coco_estimator_snapshot";
  j["version"] = 2;
  j["belief"] = ready() ? est_->SnapshotJson() : nlohmann::json();
  j["memory"] = memory_ ? memory_->ToJson() : nlohmann::json();
  const std::vector<uint8_t> bytes = nlohmann::json::to_cbor(j);
  return std::string(bytes.begin(), bytes.end());
}

uint64_t SessionSeed(const EstimatorConfig& cfg, uint64_t base_seed) {
  return cfg.seed > 0 ? static_cast<uint64_t>(cfg.seed) : core::DeriveSeed(base_seed, "estimator");
}

}  // namespace coco::estimator
