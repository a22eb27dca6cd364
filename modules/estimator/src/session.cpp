#include "coco/estimator/session.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <stdexcept>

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
  if (known_) spdlog::info("estimator: new layout '{}': belief reset", known.name);
  Reset();  // the estimator refers to the old visibility model: drop it first
  known_ = known;
  vis_ = make_visibility_(*known_);
  TryInitialize();
}

void Session::SetTask(const std::vector<std::string>& task_objects,
                      const std::string& episode_id) {
  if (task_objects.empty()) throw std::invalid_argument("task: no target object");
  if (task_objects == task_objects_ && episode_id == episode_) return;
  if (!task_objects_.empty())
    spdlog::info("estimator: new task (episode '{}'): belief reset", episode_id);
  task_objects_ = task_objects;
  episode_ = episode_id;
  Reset();
  TryInitialize();
}

void Session::AddQuery(const LlmQuery& q) {
  const std::string key = q.Key();
  for (const auto& [id, p] : pending_)
    if (p.Key() == key) return;
  pending_[next_id_++] = q;
}

void Session::TryInitialize() {
  if (!known_ || ready()) return;
  if (!snapshot_.empty()) {
    auto est = std::make_unique<Estimator>(*known_, cfg_, camera_, vis_.get(), seed_);
    try {
      est->Restore(snapshot_);
      if (!task_objects_.empty() &&
          (est->task_objects() != task_objects_ || est->tag() != episode_))
        throw std::invalid_argument("it is of episode '" + est->tag() + "', the task is '" +
                                    episode_ + "'");
      est_ = std::move(est);
      task_objects_ = est_->task_objects();
      episode_ = est_->tag();
      inputs_ = est_->semantics();
      detail_ = "restored belief seq=" + std::to_string(est_->seq()) + " from " +
                snapshot_source_;
      spdlog::info("estimator: {}", detail_);
      ++changes_;
    } catch (const std::exception& e) {
      spdlog::warn("estimator: snapshot {} not restored: {}", snapshot_source_, e.what());
    }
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
  if (TakeChanges() == 0 || !ready()) return false;
  if (!snapshot_path.empty()) {
    const std::filesystem::path p(snapshot_path);
    if (p.has_parent_path()) std::filesystem::create_directories(p.parent_path());
    core::WriteFileAtomic(snapshot_path, est_->Snapshot());
  }
  return true;
}

uint64_t SessionSeed(const EstimatorConfig& cfg, uint64_t base_seed) {
  return cfg.seed > 0 ? static_cast<uint64_t>(cfg.seed) : core::DeriveSeed(base_seed, "estimator");
}

}  // namespace coco::estimator
