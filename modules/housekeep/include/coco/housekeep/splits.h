// The Housekeep object splits (splits.yaml of the Housekeep repository: objects.{train, val,
// test} and scenes.*). Priors fitted on data use train objects only, are chosen on val and
// reported on test; the generator draws its task objects from one split (generator.target_split)
// so a prior fitted on train objects is always judged on objects it has never seen.
#pragma once

#include <string>
#include <vector>

namespace coco::housekeep {

struct ObjectSplits {
  std::vector<std::string> train, val, test;  ///< object categories, in file order
  /// "train" | "val" | "test" | "all" (the three together, in that order). Throws
  /// std::invalid_argument naming the valid names otherwise.
  std::vector<std::string> Get(const std::string& split) const;
  /// The split an object belongs to ("" if none).
  std::string SplitOf(const std::string& object) const;
};

/// Reads objects.train / objects.val / objects.test of a splits.yaml. Throws
/// core::ConfigError naming file:line:col and the key on a missing or malformed list, and if
/// an object is in two splits.
ObjectSplits LoadSplits(const std::string& path);
ObjectSplits ParseSplits(const std::string& yaml_text, const std::string& source);

/// The split names Get() accepts.
const std::vector<std::string>& SplitNames();

}  // namespace coco::housekeep
