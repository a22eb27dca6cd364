// What the Housekeep annotations of the *train* split give the prior (llm.prior_source,
// docs/priors.md): the base rate of every room type and receptacle type ("things sit on tables
// and counters, not on toilets"), and few-shot examples (a train object with its
// human-preferred receptacle or room) for the model's prompts. Only the annotations of
// `objects` are ever read, so a val or test object's own annotations cannot reach its prior.
//
// A deployment need not ship the annotations: Save writes everything PriorData holds (the
// rates and, per object, the answers its examples give) to a small YAML file (coco_prior_data,
// llm.prior_data_file; docs/llm.md "The derived prior data (deployments)"), and LoadDerived
// gives bit-identical base rates and examples.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "coco/housekeep/placement_model.h"
#include "coco/llm/config.h"

namespace coco::llm {

/// Where a derived prior data file came from (its `provenance:` section).
struct PriorDataProvenance {
  std::string csv;            ///< housekeep_rankings.csv it was derived from
  std::string splits;         ///< splits.yaml
  std::string split;          ///< the split whose objects' annotations were used (train)
  std::string normalisation;  ///< the weights' normalisation (llm.prior_data_normalisation)
  std::string command;        ///< the command that wrote the file
};

class PriorData {
 public:
  /// The version of the derived file this build writes and reads (`format_version:`).
  static constexpr int kFormatVersion = 1;

  /// Loads the CSV (with `normalisation`) and the split's objects from splits.yaml. Throws
  /// naming the file.
  static std::shared_ptr<const PriorData> Load(const std::string& csv_path,
                                               const std::string& splits_path,
                                               const std::string& split,
                                               const std::string& normalisation);
  /// From a loaded model and the objects whose annotations may be used (those the data do not
  /// know are left out; throws std::invalid_argument if none is left). Everything needed is
  /// computed here: the model need not outlive the PriorData.
  PriorData(const housekeep::PlacementModel& model, std::vector<std::string> objects);

  /// Reads a file written by Save. Throws core::ConfigError naming the file (file:line:col)
  /// and the key of a missing, malformed or inconsistent field. A non-empty
  /// `expected_split` / `expected_normalisation` must equal the file's provenance.split /
  /// provenance.normalisation (the config's llm.prior_data_split / _normalisation).
  static std::shared_ptr<const PriorData> LoadDerived(
      const std::string& path, const std::string& expected_split = "",
      const std::string& expected_normalisation = "");
  /// The same from YAML text; `source` names it in messages.
  static std::shared_ptr<const PriorData> ParseDerived(
      const std::string& yaml_text, const std::string& source,
      const std::string& expected_split = "", const std::string& expected_normalisation = "");
  /// The derived file's text (doubles as %.17g: they read back exactly). An empty
  /// provenance.normalisation is filled in; a different one than the data's is refused
  /// (std::invalid_argument).
  std::string ToYaml(const PriorDataProvenance& provenance) const;
  /// ToYaml written atomically (core::WriteFileAtomic; throws naming the file).
  void Save(const std::string& path, const PriorDataProvenance& provenance) const;

  /// Base rate over room-prior options ("living room", "kitchen": Humanised room types):
  /// proportional to the mean over `objects` of the room's mean weight over its kept
  /// receptacles. Options the data do not know get the mean of the known ones. Sums to 1.
  std::vector<double> RoomBaseRate(const std::vector<std::string>& options) const;
  /// Base rate over surface-prior options ("coffee table in living room"): proportional to
  /// the mean over `objects` of the placement weight of (room type, receptacle type). Sums to 1.
  std::vector<double> SurfaceBaseRate(const std::vector<std::string>& options) const;

  struct Example {
    std::string object;  ///< a train object (class name)
    std::string answer;  ///< its human-preferred receptacle (or room) type, Humanised
  };
  /// Up to `k` examples for the surface prior in `room` (a Humanised room type) or, with
  /// `room` empty, for the room prior; drawn deterministically from `seed` (the same examples
  /// for every object asked in one room, so the prompt prefix repeats), never `exclude`.
  std::vector<Example> Examples(const std::string& room, int k, uint64_t seed,
                                const std::string& exclude) const;

  const std::vector<std::string>& objects() const { return objects_; }
  /// Where the data came from: the arguments of Load, the file's section for LoadDerived
  /// (the constructor knows the normalisation only).
  const PriorDataProvenance& provenance() const { return provenance_; }

 private:
  struct Tables;
  PriorData() = default;
  const Tables& tables() const { return *tables_; }
  std::vector<std::string> objects_;
  PriorDataProvenance provenance_;
  std::shared_ptr<const Tables> tables_;
};

/// The prior data the config names: llm.prior_data_file if set (derived, checked against
/// llm.prior_data_split and llm.prior_data_normalisation; "llm.prior_data_file: cannot read
/// '<path>'" if absent), else the annotations (llm.prior_data_csv, _splits, _split,
/// _normalisation).
std::shared_ptr<const PriorData> LoadPriorData(const LlmConfig& cfg);

/// "living room" -> "living_room" (the inverse of Humanize for the data's type names).
std::string DataName(const std::string& humanised);

/// The product prior: p_i proportional to model_i^alpha base_i^beta (zeros count as 1e-12),
/// normalised. alpha = 1, beta = 0 gives the model's answer; a uniform base rate leaves the
/// model's answer unchanged for any beta.
std::vector<double> ProductPrior(const std::vector<double>& model, const std::vector<double>& base,
                                 double alpha, double beta);

}  // namespace coco::llm
