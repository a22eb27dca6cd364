// The calibrated co-location model (estimator.similarity_transform: calibrated).
//
// The paper's co-location model (eq. 9) has a parameter with a meaning: for two objects j, k
// at a level with n locations (surfaces, or rooms),
//
//   P(x^j = x^k) = sim' + (1 - sim') / n.
//
// So sim' can be measured: over pairs of objects placed in households, the per-pair quantity
// (1[same] - 1/n) / (1 - 1/n) has expectation sim' whatever n is. coco_fit_colocation collects
// such pairs with their raw similarity (from a similarity source: name embeddings, description
// embeddings, the annotations) on generated households of train-split objects, and FitColocation
// turns them into a monotone map raw similarity -> sim', one at the surface level and one at
// the room level. Where the similarity carries no signal, sim' is 0 (the co-location model
// then does nothing); where it does, sim' is what the data say, capped at `cap`; negative
// values only where the data show them (the pool's 95% interval lies below 0).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace coco::estimator {

/// raw similarity -> sim' (piecewise linear between knots, constant beyond the ends).
struct ColocationMap {
  std::string source;           ///< the similarity source it was fitted for (name, annotation, ...)
  std::vector<double> raw;      ///< knots: increasing raw similarities
  std::vector<double> surface;  ///< sim' at the surface level at each knot (non-decreasing)
  std::vector<double> room;     ///< sim' at the room level at each knot (non-decreasing)
  std::vector<int64_t> pairs;   ///< pairs behind each knot (documentation)

  double Surface(double raw_sim) const;
  double Room(double raw_sim) const;
  /// Throws std::invalid_argument naming the problem (sizes differ, knots not increasing,
  /// values outside [-1, 1] or decreasing).
  void Validate(const std::string& where) const;

  /// YAML: {source, raw: [...], surface: [...], room: [...], pairs: [...]}, with a comment
  /// header. Load throws core::ConfigError naming file:line:col and the key.
  std::string ToYaml(const std::string& header_comment = "") const;
  static ColocationMap Load(const std::string& path);
  static ColocationMap Parse(const std::string& yaml, const std::string& source_name);
};

/// One pair of objects placed in one household.
struct PairSample {
  double raw = 0.0;  ///< raw similarity of the two classes
  bool same_surface = false;
  bool same_room = false;
  int surfaces = 1;  ///< n at the surface level (the household's surfaces)
  int rooms = 1;     ///< n at the room level
};

struct FitOptions {
  int bins = 50;     ///< equal-count bins of raw similarity before pooling
  double cap = 0.9;  ///< sim' is clamped to [-cap, cap] (the paper's c)
  double z = 1.96;   ///< a negative pool is kept only if its mean + z se < 0
};

/// The monotone fit: equal-count bins, per-bin mean of (1[same] - 1/n) / (1 - 1/n), pooled
/// adjacent violators (weighted by pairs) to a non-decreasing curve, clamped to [0, cap]
/// except for pools the data show below 0. Throws std::invalid_argument for fewer pairs
/// than bins.
ColocationMap FitColocation(std::vector<PairSample> pairs, const FitOptions& options = {});

/// How well a raw similarity separates same-surface pairs from the others: the AUC (0.5 = no
/// signal), ties counted half. NaN without both kinds of pair.
double SameSurfaceAuc(const std::vector<PairSample>& pairs);

/// P(same surface) among the pairs whose raw similarity is in the top `fraction` (0.1: the
/// top decile), and the same over all pairs; the lift says how much similar objects cluster.
struct TopShare {
  double top = 0.0, all = 0.0;
  int64_t top_pairs = 0;
};
TopShare SameSurfaceAtTop(const std::vector<PairSample>& pairs, double fraction = 0.1);

}  // namespace coco::estimator
