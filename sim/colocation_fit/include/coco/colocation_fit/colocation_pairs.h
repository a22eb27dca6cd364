// Pairs of placed objects from generated households, for fitting and measuring the
// co-location model (coco_fit_colocation, docs/estimator.md "Calibrated co-location").
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "coco/estimator/colocation_map.h"
#include "coco/generator/generator.h"

namespace coco::colocation_fit {

/// Raw similarity of two classes (a similarity source: gateway embeddings, annotations).
using SimilarityFn = std::function<double(const std::string&, const std::string&)>;

struct PairOptions {
  std::vector<std::string> layouts = {"4r8s", "4r16s", "6r12s", "6r24s", "8r16s", "8r32s"};
  int households = 50;  ///< per layout
  uint64_t seed = 1;    ///< household i of layout L: DeriveSeed(seed, "colocation/L:i")
  /// Only pairs whose classes are both in `allowed` (empty: every class) and at least one is
  /// in `require_one` (empty: no condition). Classes outside `allowed` are never looked up.
  std::set<std::string> allowed, require_one;
  std::set<std::string> exclude;  ///< classes whose pairs are dropped (e.g. "spread" classes)
};

/// Every pair of placed objects of different classes in the generated households, with its
/// raw similarity and whether the two share a surface and a room. `similarity` is called once
/// per class pair (memoised). Throws what Generate() throws.
std::vector<estimator::PairSample> CollectPairs(const generator::GeneratorData& data,
                                                const generator::GeneratorConfig& cfg,
                                                const PairOptions& options,
                                                const SimilarityFn& similarity,
                                                std::set<std::string>* classes_seen = nullptr);

/// The numbers of the co-location figure as CSV (kind,raw,surface,room,pairs): one "bin" row
/// per equal-count bin of `pairs` with its raw estimate of sim' at both levels (before the
/// fit's pooling and clamping), then one "fit" row per knot of the fitted map.
/// scripts/plots/coco_plots.py colocation draws it.
std::string ColocationCsv(const estimator::ColocationMap& fitted,
                          const std::vector<estimator::PairSample>& pairs, int bins);

}  // namespace coco::colocation_fit
