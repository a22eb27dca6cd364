// A small reader for the Housekeep placement annotations (housekeep_rankings.csv) and the
// human placement distribution of the paper's appendix "Simulation Environment Generation",
// used to measure the quality of LLM priors (coco_prior_eval).
//
// NOTE: sim/generator has its own reader of the same file; the two should be unified (this
// one lives here so coco_llm does not depend on sim).
//
// Scoring, per object and room (a "data point" of N receptacles), per annotator: a receptacle
// ranked k-th in the "correct" list scores N-(k-1); ranked k-th in the "incorrect" list (k = 1
// the least likely) scores -(N-(k-1)); "implausible" scores 0. Scores are summed over the
// annotators; a receptacle called implausible by more than half of them is dropped.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace coco::llm {

/// How summed scores S in [-A N, A N] (A annotators) become weights in [0,1].
enum class HumanNorm {
  kRange,     ///< w = (S + A N) / (2 A N): the attainable range mapped to [0,1] (default)
  kPositive,  ///< w = max(S, 0) / (A N): only net-"correct" placements get mass
};
const char* ToString(HumanNorm n);

struct HousekeepCell {
  int score = 0;        ///< summed over annotators
  int implausible = 0;  ///< annotators who said implausible (label 0)
};

class HousekeepData {
 public:
  /// Reads the CSV (header object,room,receptacle,a0..aK). Throws std::runtime_error naming
  /// the file and line on malformed input.
  static HousekeepData Load(const std::string& path);

  const std::vector<std::string>& objects() const { return objects_; }
  const std::vector<std::string>& rooms() const { return rooms_; }
  /// The receptacles of a room, in file order.
  const std::vector<std::string>& receptacles(const std::string& room) const;
  int annotators() const { return annotators_; }

  const HousekeepCell& cell(const std::string& object, const std::string& room,
                            const std::string& receptacle) const;
  /// More than half of the annotators called it implausible.
  bool Dropped(const std::string& object, const std::string& room,
               const std::string& receptacle) const;
  /// Weight in [0,1]; 0 for a dropped receptacle.
  double Weight(const std::string& object, const std::string& room,
                const std::string& receptacle, HumanNorm norm) const;

  /// P(room | object) over `rooms`: proportional to the mean weight of the room's kept
  /// receptacles (the generator's layouts have the same number of surfaces per room).
  /// Uniform if every room has zero weight.
  std::vector<double> RoomDistribution(const std::string& object,
                                       const std::vector<std::string>& rooms,
                                       HumanNorm norm) const;
  /// P(receptacle | object, room) over all receptacles of the room (dropped ones get 0).
  std::vector<double> SurfaceDistribution(const std::string& object, const std::string& room,
                                          HumanNorm norm) const;

 private:
  int annotators_ = 0;
  std::vector<std::string> objects_, rooms_;
  std::map<std::string, std::vector<std::string>> receptacles_;
  // object -> room -> receptacle -> cell
  std::map<std::string, std::map<std::string, std::map<std::string, HousekeepCell>>> cells_;
};

/// Metrics of a prior p against a reference distribution h (same option order).
/// 1 if p's argmax is among h's argmaxes (ties in h all count), else 0.
double Top1Agreement(const std::vector<double>& h, const std::vector<double>& p);
/// sum_i h_i log p_i  [nats] (the expected log-likelihood of a human placement under p).
double ExpectedLogLikelihood(const std::vector<double>& h, const std::vector<double>& p);
/// KL(h || p) = sum_{h_i > 0} h_i log(h_i / p_i)  [nats].
double KlDivergence(const std::vector<double>& h, const std::vector<double>& p);

}  // namespace coco::llm
