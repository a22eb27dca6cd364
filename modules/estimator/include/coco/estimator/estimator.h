// The hierarchical Bayes filter of Sec. III-B for the task objects of one episode:
// per task object k, bel(x_r) and bel(x_s | x_r) (discrete Bayes filters, eqs. 1-2 and the
// surface appendix, with the visibility-aware model eq. 6 and the factored multi-object model
// eqs. 5, 7-9) and one pose particle filter per surface (Algorithm 1, eqs. 13-15).
//
// No LCM: a benchmark calls it in-process, coco_estimator (the node) drives it from messages.
// docs/estimator.md gives the equations as implemented, with worked numbers.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "coco/core/belief.h"
#include "coco/core/camera.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/core/util.h"
#include "coco/estimator/colocation_map.h"
#include "coco/estimator/config.h"
#include "coco/estimator/memory.h"
#include "coco/estimator/particle_filter.h"
#include "coco/estimator/semantic_inputs.h"

namespace coco::estimator {

enum class UpdateStatus { kApplied, kDuplicate };
const char* ToString(UpdateStatus s);

enum class LgbuLevel { kRoom, kSurface };

struct UpdateReport {
  UpdateStatus status = UpdateStatus::kApplied;
  int64_t seq = 0;  ///< belief seq after the update
  std::vector<std::string> detected_task_objects;
  /// LGBU methods: one room and one surface query per task object; answer them with
  /// ApplyLgbu. Empty for the Bayes methods.
  std::vector<LlmQuery> lgbu_queries;
  /// "object/surface" filters whose weights all vanished and were re-initialised uniformly.
  std::vector<std::string> reinitialised;
  /// Detected classes with no similarity for some task object (co-location methods): ask
  /// RequiredQueries(..., extra_classes) for them; until then they have no effect.
  std::vector<std::string> unknown_classes;
};

/// Returns "" if `obs` is acceptable for `known`, else a message naming the field, e.g.
/// "detections[1].position: not finite".
std::string ValidateObservation(const core::Household& known, const core::Observation& obs);

class Estimator {
 public:
  /// `known`: the known layout (no object placements are read). `vis` must outlive the
  /// estimator; it gets the detected objects as dynamic occluders. `camera` is used only to
  /// skip surfaces beyond the depth range before ray casting. `seed` seeds every random
  /// choice (initial particles, resampling, jitter).
  Estimator(core::Household known, EstimatorConfig cfg, core::CameraConfig camera,
            core::VisibilityModel* vis, uint64_t seed);

  const MethodSpec& method() const { return method_; }
  const EstimatorConfig& config() const { return cfg_; }
  const core::Household& household() const { return known_; }

  /// Queries Initialize needs for these task objects under this method.
  std::vector<LlmQuery> RequiredQueries(const std::vector<std::string>& task_objects) const;

  /// Sets the task objects and the initial beliefs: uniform, or the priors in `inputs`
  /// (llm: floored at prior_floor; given: as is), normalised; particles uniform on every
  /// surface. Throws std::invalid_argument naming what is missing or malformed.
  void Initialize(const std::vector<std::string>& task_objects, const SemanticInputs& inputs);
  bool initialized() const { return !objects_.empty(); }
  const std::vector<std::string>& task_objects() const { return task_names_; }

  /// The household memory as evidence for the new task (call right after Initialize): per
  /// task object, its prior over surfaces and the memory give the belief over the memory's
  /// cells at `now_s` (HouseholdMemory::CellBelief); bel(x_r), bel(x_s | x_r) become its
  /// marginals, and the particles of every surface where the memory says more than
  /// "somewhere on it" are drawn from its cells. An empty memory changes nothing.
  void ApplyMemory(const HouseholdMemory& memory, double now_s);
  /// The visible fraction of each memory cell of every surface in range from `camera`
  /// (the memory's sample points, ray cast with the current occluders), for RecordLook.
  std::map<int, std::vector<double>> CellCoverage(const core::CameraPose& camera,
                                                  const HouseholdMemory& memory) const;
  /// The surface a detection rests on (its surface, else the surface under its position;
  /// -1 if none).
  int ResolveSurface(const core::Detection& d) const;

  /// Adds similarities / toggles (e.g. for classes first seen during the episode).
  void UpdateSemantics(const SemanticInputs& more);
  const SemanticInputs& semantics() const { return inputs_; }

  /// Applies one observation (a detect action's result). An observation whose command_id
  /// (> 0) was applied before is not applied again (kDuplicate). Throws std::invalid_argument
  /// (message as ValidateObservation) for bad content; std::logic_error before Initialize.
  UpdateReport Update(const core::Observation& obs);

  /// The LGBU queries (Appendix C) for `obs` against the current belief and the visibility of
  /// the last look: per task object one room-level and one surface-level query, options =
  /// room / "surface in room" names, context = JSON {object, level, belief_text,
  /// observation_location, visibility, result, co_detected}. Update returns exactly these for
  /// the LGBU methods (built before the belief changes).
  std::vector<LlmQuery> BuildLgbuQueries(const core::Observation& obs) const;

  /// LGBU (Appendix C): replaces bel(x_r) (kRoom: one value per room) or bel(x_s | x_r)
  /// (kSurface: one value per surface, normalised within each room) of `object` with the
  /// answer floored at lgbu_floor and normalised. Increments seq.
  void ApplyLgbu(const std::string& object, LgbuLevel level, const std::vector<double>& dist);
  /// Same, taking the LGBU query Update returned and the gateway's answer.
  void ApplyLgbu(const LlmQuery& query, const LlmAnswer& answer);

  /// The belief for the planner; particles per surface heaviest first, at most
  /// summary_particles (<= 0: all), their weights renormalised within the summary.
  core::BeliefState Export(int max_particles_per_surface = -1) const;

  /// c_a / (bel(x_r) bel(x_s | x_r) bel(x_p)) for a detect of `object` on `surface` aimed at
  /// `pose`, where bel(x_p) = weight mass of that filter's particles within
  /// detect_cost.radius_m (xy) of `pose`; clipped to detect_cost.max (section detect_cost:,
  /// the planner's too).
  double DetectCost(const std::string& object, int surface, const Eigen::Vector3d& pose) const;

  /// Free text stored with the snapshot (the node keeps the episode id here).
  void set_tag(std::string tag) { tag_ = std::move(tag); }
  const std::string& tag() const { return tag_; }

  int64_t seq() const { return seq_; }
  int64_t last_command_id() const { return last_command_id_; }
  const SurfaceParticleFilter& filter(const std::string& object, int surface) const;

  /// The whole state (config fingerprint, inputs, discrete beliefs, every particle, RNG
  /// state, seq, applied command ids, detected objects) as CBOR (binary JSON).
  std::string Snapshot() const;
  /// Replaces the state with a snapshot. Throws std::invalid_argument if it is malformed or
  /// was taken for another household, method or particle count.
  void Restore(const std::string& snapshot);
  /// The same as a JSON value (the node's snapshot file nests it beside the memory).
  nlohmann::json SnapshotJson() const;
  void RestoreJson(const nlohmann::json& j);

 private:
  struct ObjectState {
    std::string name;
    std::vector<double> room_prob;           // bel(x_r)
    std::vector<double> surface_given_room;  // bel(x_s | x_r)
    std::vector<double> visibility;          // v_s of the last look
    std::vector<SurfaceParticleFilter> filters;
    bool found = false;
    Eigen::Vector3d found_position = Eigen::Vector3d::Zero();
    int found_surface = -1;
  };
  struct CoDetection {
    std::string cls;
    int surface = -1;
    int room = -1;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    double sim = 0.0;       // transformed similarity to the task object, surface level
    double sim_room = 0.0;  // ... at the room level (differs only for a calibrated map)
  };
  struct ResolvedDetection {
    const core::Detection* d = nullptr;
    int surface = -1;
  };
  /// Every detection of `obs` with its surface; throws std::invalid_argument naming the first
  /// that lies on no known surface.
  std::vector<ResolvedDetection> ResolveDetections(const core::Observation& obs) const;
  struct DetectedObject {
    core::Box box;
    std::string cls;  ///< its class (task objects are not exported as occluders)
    /// From the household memory (seen in an earlier task), not detected in this one: it is
    /// dropped when this task detects its class or looks at where it was without seeing it.
    bool remembered = false;
  };

  ObjectState& Obj(const std::string& name);
  const ObjectState& Obj(const std::string& name) const;
  bool SurfaceInRange(const core::CameraPose& cam, int s) const;
  void UpdateDiscrete(ObjectState& o, int det_surface, const std::vector<CoDetection>& co);
  void UpdatePose(ObjectState& o, int det_surface, const Eigen::Vector3d& det_pos,
                  const std::vector<std::vector<uint8_t>>& masks,
                  const std::vector<CoDetection>& co, UpdateReport* report);
  std::vector<LlmQuery> LgbuQueries(const ObjectState& o, const core::Observation& obs,
                                    int det_surface,
                                    const std::vector<ResolvedDetection>& dets) const;
  void RefreshOccluders();

  core::Household known_;
  EstimatorConfig cfg_;
  MethodSpec method_;
  core::CameraConfig camera_;
  core::VisibilityModel* vis_;
  core::Rng rng_;
  std::vector<std::vector<int>> room_surfaces_;
  SemanticInputs inputs_;
  std::vector<std::string> task_names_;
  std::vector<ObjectState> objects_;
  std::optional<ColocationMap> colocation_map_;     // similarity_transform: calibrated
  std::map<std::string, DetectedObject> detected_;  // object_id -> last seen box
  std::set<int64_t> applied_commands_;
  int64_t seq_ = 0;
  int64_t last_command_id_ = 0;
  std::string tag_;
};

}  // namespace coco::estimator
