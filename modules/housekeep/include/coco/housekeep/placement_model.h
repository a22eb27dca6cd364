// The Housekeep placement distribution of the paper's appendix "Simulation Environment
// Generation", built from housekeep_rankings.csv (columns object,room,receptacle,a0..a9; see
// docs/simulator.md for every choice). The one reader of that file: the household generator
// (sim/generator, coco::generator::PlacementModel is this class) samples from it and
// coco_prior_eval (modules/llm/tools) measures LLM priors against it.
//
// Per (object, room type) the N receptacle types of that room are scored by each of the A
// annotators (A = the CSV's annotator columns, 10 in the public data):
//   correct rank k   (CSV value  k > 0): score  N - (k - 1)   (rank 1 = most likely = N)
//   incorrect rank k (CSV value -k < 0): score -N + (k - 1)   (rank 1 = least likely = -N)
//   implausible      (CSV value 0)     : score 0
// The incorrect list is ranked "from least to most likely" (paper), so its rank 1 is the
// least likely placement. A label with |rank| > N is clamped to +-N (clamped_labels()). A
// receptacle that more than half of the annotators (> 5 of 10) call implausible is dropped.
// Scores are summed over annotators (S in [-A N, A N]) and normalised to a weight in [0, 1]:
//   absolute (default):  w = (S + A N) / (2 A N)     (prior_eval calls this "range")
//   room_minmax:         w = (S - min_room S) / (max_room S - min_room S) over the room's
//                        remaining receptacles for that object (1 if they are all equal)
//   positive:            w = max(S, 0) / (A N)       (only net-"correct" placements; the
//                        generator's default, docs/simulator.md)
//   share:               w = (annotators who list it correct) / A
// Dropped receptacles get w = 0. Data are organised room type -> receptacle type -> object.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "coco/core/household.h"

namespace coco::housekeep {

enum class Normalisation { kAbsolute, kRoomMinMax, kPositive, kShare };
/// "absolute" | "room_minmax" | "positive" | "share"; throws std::invalid_argument otherwise.
Normalisation ParseNormalisation(const std::string& s);
const char* ToString(Normalisation n);  ///< the ParseNormalisation spelling

/// How the CSV's incorrect rank maps to likelihood (the paper: rank 1 = least likely).
enum class IncorrectOrder { kRank1LeastLikely, kRank1MostLikely };
IncorrectOrder ParseIncorrectOrder(const std::string& s);  ///< "least_likely" | "most_likely"

struct PlacementEntry {
  double score = 0.0;    ///< summed over annotators, in [-A N, A N]
  int n = 0;             ///< receptacles in that room type for this object (N)
  int implausible = 0;   ///< annotators who gave 0
  int correct = 0;       ///< annotators who put it in the correct list
  bool dropped = false;  ///< implausible > half the annotators
  double weight = 0.0;   ///< normalised to [0,1]; 0 if dropped
};

class PlacementModel {
 public:
  /// Reads housekeep_rankings.csv. Throws std::runtime_error naming the file and line.
  static PlacementModel Load(const std::string& csv_path,
                             Normalisation norm = Normalisation::kAbsolute,
                             IncorrectOrder order = IncorrectOrder::kRank1LeastLikely);
  /// Same, from CSV text (tests). `source` names the text in error messages.
  static PlacementModel Parse(const std::string& csv_text, const std::string& source,
                              Normalisation norm = Normalisation::kAbsolute,
                              IncorrectOrder order = IncorrectOrder::kRank1LeastLikely);

  /// nullptr if (room, receptacle, object) is not in the data.
  const PlacementEntry* Find(const std::string& room_type, const std::string& receptacle,
                             const std::string& object) const;
  bool Known(const std::string& object) const;
  /// Normalised weight; kUnknownWeight if the triple is not in the data, 0 if dropped.
  double Weight(const std::string& room_type, const std::string& receptacle,
                const std::string& object) const;
  /// P(surface_type | room_type, object): weight normalised over the room type's receptacles
  /// (0 for an unknown room or dropped receptacle; uniform over the kept ones if every
  /// weight is 0).
  double PSurfaceGivenRoom(const std::string& room_type, const std::string& receptacle,
                           const std::string& object) const;

  // --- Over a household (the generator, the Human-prior baseline) ---

  /// P(room, surface | object) over the surfaces of `h` (one entry per h.surfaces, sums to
  /// 1): weight of (room type, surface type) normalised over the household. Surfaces whose
  /// (room type, type) pair the data do not contain get kUnknownWeight. All zero (object
  /// implausible everywhere) gives all zeros.
  std::vector<double> PlacementDistribution(const core::Household& h,
                                            const std::string& object) const;
  /// P(surface | its room, object) over h.surfaces: PlacementDistribution renormalised within
  /// each room (the layout of ObjectBelief::surface_given_room). A room whose surfaces all
  /// have weight 0 gets 0 on each of them.
  std::vector<double> SurfaceGivenRoomDistribution(const core::Household& h,
                                                   const std::string& object) const;
  /// P(room | object) over h.rooms: sums of PlacementDistribution per room.
  std::vector<double> RoomDistribution(const core::Household& h, const std::string& object) const;

  // --- Over the data's room and receptacle types (the reference of coco_prior_eval) ---

  /// P(room type | object) over `room_types`: proportional to the mean weight of the room
  /// type's kept (not dropped) receptacles, 0 for a room type with none. Uniform if every
  /// room type has weight 0. Throws std::out_of_range for an unknown object or room type.
  std::vector<double> RoomTypeDistribution(const std::string& object,
                                           const std::vector<std::string>& room_types) const;
  /// P(receptacle | object, room type) over ReceptaclesInFileOrder(room_type): proportional
  /// to the weight (dropped or absent receptacles 0). Uniform over *all* of the room's
  /// receptacles if every weight is 0 (unlike PSurfaceGivenRoom, which is uniform over the
  /// kept ones). Throws std::out_of_range for an unknown object or room type.
  std::vector<double> ReceptacleDistribution(const std::string& object,
                                             const std::string& room_type) const;

  /// Annotation-only similarity of two object classes: the Pearson correlation, over every
  /// (room type, receptacle type) pair of the data, of their shares of that receptacle's
  /// placements, P(object | room, receptacle) = w / sum over objects of w (in [-1, 1]; 0 if
  /// either is constant; 1 for a == b). Two classes correlate when the generator tends to draw
  /// them onto the same receptacles (the raw weights would mostly measure how good a
  /// receptacle is for anything). The co-location signal the annotations carry, independent of
  /// any language model (coco_bench's human_comodel reference).
  double AnnotationSimilarity(const std::string& a, const std::string& b) const;

  /// Room types, sorted.
  std::vector<std::string> RoomTypes() const;
  /// The receptacle types of a room type, sorted (empty for an unknown room type).
  std::vector<std::string> Receptacles(const std::string& room_type) const;
  /// The same receptacle types in the order of their first row in the CSV (the option order
  /// coco_prior_eval asks the LLM in); empty for an unknown room type.
  const std::vector<std::string>& ReceptaclesInFileOrder(const std::string& room_type) const;
  /// Object categories, sorted.
  std::vector<std::string> Objects() const;
  Normalisation normalisation() const { return norm_; }
  /// Annotator columns of the CSV (A; 10 in the public data).
  int annotators() const { return annotators_; }
  /// Labels whose |rank| exceeded the room's receptacle count and were clamped to N.
  int clamped_labels() const { return clamped_; }

  /// Weight of a (room, surface) pair absent from the data: the weight of a summed score of
  /// 0 (neutral) under the absolute normalisation.
  static constexpr double kUnknownWeight = 0.5;

 private:
  // room type -> receptacle type -> object -> entry
  std::map<std::string, std::map<std::string, std::map<std::string, PlacementEntry>>> data_;
  // room type -> receptacle types in CSV order
  std::map<std::string, std::vector<std::string>> file_order_;
  std::map<std::string, int> objects_;
  std::map<std::pair<std::string, std::string>, double> receptacle_total_;  // sum_o w
  Normalisation norm_ = Normalisation::kAbsolute;
  int annotators_ = 0;
  int clamped_ = 0;
};

/// One annotator's score for a CSV label in a room of n receptacles (see the header comment).
double AnnotatorScore(int label, int n, IncorrectOrder order, int incorrect_list_length);

}  // namespace coco::housekeep
