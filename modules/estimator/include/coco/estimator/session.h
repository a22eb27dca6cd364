// The estimator's life in a long-running process, without any transport: known layout and
// task arrive, the LLM queries it lacks go out (and are re-asked until answered), answers
// come back, observations are applied (buffered until the belief is initialised), LGBU
// round trips, and a snapshot restores everything after a restart. coco_estimator (the node)
// only translates LCM messages to and from these calls.
#pragma once

#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coco/estimator/estimator.h"

namespace coco::estimator {

/// The session's seed: estimator.seed if > 0, else DeriveSeed(base_seed, "estimator"), the
/// same in the node and the in-process harness.
uint64_t SessionSeed(const EstimatorConfig& cfg, uint64_t base_seed);

class Session {
 public:
  using VisibilityFactory =
      std::function<std::unique_ptr<core::VisibilityModel>(const core::Household& known)>;

  /// `first_request_id`: ids of LLM requests count up from here (e.g. the start time in us,
  /// so replies to a previous run's requests do not match).
  Session(EstimatorConfig cfg, core::CameraConfig camera, uint64_t seed,
          VisibilityFactory make_visibility, int64_t first_request_id = 1);

  /// A snapshot to restore once the world (and so the household) is known.
  void SetPendingSnapshot(std::string bytes, std::string source);

  /// The known layout. A different layout (by rooms/surfaces) resets the belief and clears
  /// the household memory (a new home).
  void SetWorld(const core::Household& known);
  /// The task objects of an episode, given at `time_s` (the robot's clock; NaN = unknown:
  /// the newest thing remembered). A different episode or object list resets the belief; the
  /// household memory stays and is evidence for the new task (estimator.memory).
  void SetTask(const std::vector<std::string>& task_objects, const std::string& episode_id,
               double time_s = std::numeric_limits<double>::quiet_NaN());
  /// An action's final result: a successful place tells the memory where the robot put the
  /// object (it knows that without looking).
  void OnActionResult(const core::Action& action, const core::ActionResult& result, double time_s);
  /// Forgets the household memory on purpose (coco_run_task --forget); the belief of the
  /// running task stays.
  void Forget(const std::string& reason);
  /// The household memory (null when estimator.memory.enabled is false or no world yet).
  const HouseholdMemory* memory() const { return memory_ ? &*memory_ : nullptr; }
  /// Why the snapshot's memory was not restored ("" if it was, or there was none): names the
  /// file and the field.
  const std::string& memory_error() const { return memory_error_; }

  struct Outgoing {
    int64_t request_id = 0;
    LlmQuery query;
  };
  /// Every unanswered query (send them; call again on a timer to re-ask).
  std::vector<Outgoing> Pending() const;
  /// An answer to request `id`; the query must match (kind, object, other_object) or the
  /// answer is ignored (returns false). Returns true if the belief or inputs changed.
  bool OnAnswer(int64_t id, QueryKind kind, const std::string& object,
                const std::string& other_object, const LlmAnswer& answer);

  /// Applies (or buffers, before initialisation) an observation. Throws std::invalid_argument
  /// naming the field for bad content. Returns the report if it was applied now.
  std::optional<UpdateReport> OnObservation(const core::Observation& obs);

  bool ready() const { return est_ && est_->initialized(); }
  const Estimator* estimator() const { return est_.get(); }
  const core::Household* household() const { return known_ ? &*known_ : nullptr; }
  /// Human-readable state for heartbeats ("restored belief seq=N from PATH", "waiting for
  /// 12 LLM answers", ...).
  const std::string& detail() const { return detail_; }
  /// Belief or memory changes since the last call (the node publishes + snapshots when > 0).
  int TakeChanges();
  /// If something changed, writes the snapshot (belief and memory) to `snapshot_path`
  /// atomically (creating the folder; "" = none), then forgets the changes. True: the belief
  /// is ready and changed (publish it). Throws if the snapshot cannot be written; the changes
  /// then stay pending, so the next call writes them.
  bool CommitChanges(const std::string& snapshot_path);
  /// The node's snapshot: CBOR of {format, version 2, belief (Estimator::SnapshotJson or
  /// null), memory (HouseholdMemory::ToJson or null)} (docs/estimator.md).
  std::string Snapshot() const;

 private:
  void TryInitialize();
  void Reset();
  void AddQuery(const LlmQuery& q);
  void ApplyBuffered();
  void RestoreSnapshot();

  EstimatorConfig cfg_;
  core::CameraConfig camera_;
  uint64_t seed_;
  VisibilityFactory make_visibility_;
  int64_t next_id_;
  std::optional<core::Household> known_;
  std::unique_ptr<core::VisibilityModel> vis_;
  std::unique_ptr<Estimator> est_;
  std::vector<std::string> task_objects_;
  std::string episode_;
  SemanticInputs inputs_;
  std::map<int64_t, LlmQuery> pending_;  // request id -> query
  std::vector<core::Observation> buffered_;
  std::optional<HouseholdMemory> memory_;
  double task_time_s_ = std::numeric_limits<double>::quiet_NaN();
  std::string snapshot_, snapshot_source_, memory_error_;
  std::string detail_ = "waiting for world and task";
  int changes_ = 0;
};

}  // namespace coco::estimator
