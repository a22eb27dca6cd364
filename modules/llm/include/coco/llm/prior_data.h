// What the Housekeep annotations of the *train* split give the prior (llm.prior_source,
// docs/priors.md): the base rate of every room type and receptacle type ("things sit on tables
// and counters, not on toilets"), and few-shot examples (a train object with its
// human-preferred receptacle or room) for the model's prompts. Only the annotations of
// `objects` are ever read, so a val or test object's own annotations cannot reach its prior.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "coco/housekeep/placement_model.h"

namespace coco::llm {

class PriorData {
 public:
  /// Loads the CSV (with `normalisation`) and the split's objects from splits.yaml. Throws
  /// naming the file.
  static std::shared_ptr<const PriorData> Load(const std::string& csv_path,
                                               const std::string& splits_path,
                                               const std::string& split,
                                               const std::string& normalisation);
  /// From a loaded model and the objects whose annotations may be used.
  PriorData(const housekeep::PlacementModel& model, std::vector<std::string> objects);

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

 private:
  struct Rates;
  const Rates& rates() const { return *rates_; }
  std::vector<std::string> objects_;
  std::shared_ptr<const housekeep::PlacementModel> owned_;
  const housekeep::PlacementModel* model_;
  std::shared_ptr<const Rates> rates_;
};

/// "living room" -> "living_room" (the inverse of Humanize for the data's type names).
std::string DataName(const std::string& humanised);

/// The product prior: p_i proportional to model_i^alpha base_i^beta (zeros count as 1e-12),
/// normalised. alpha = 1, beta = 0 gives the model's answer; a uniform base rate leaves the
/// model's answer unchanged for any beta.
std::vector<double> ProductPrior(const std::vector<double>& model, const std::vector<double>& base,
                                 double alpha, double beta);

}  // namespace coco::llm
