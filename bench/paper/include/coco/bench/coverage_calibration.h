// coco_bench --coverage-calibration: how often the simulated detector sees an object against
// the household memory's coverage of the object's cell (the share of the cell's sample points
// the estimator's visibility model gives the look). The memory's miss model turns a coverage
// into the chance the object was in view (estimator.memory.coverage_full,
// docs/estimator.md); this table is what that choice is read from.
#pragma once

#include <mutex>
#include <string>
#include <vector>

#include "coco/core/household.h"
#include "coco/core/robot.h"

namespace coco::estimator {
class Session;
}

namespace coco::bench {

class CoverageCalibration {
 public:
  static constexpr int kBins = 10;  ///< coverage bins [0, 0.1), ..., [0.9, 1]; 0 is its own
  /// One look, before the estimator applies it: every object of `truth` on a surface the
  /// look covers (not the held one, not one the estimator already treats as an occluder,
  /// whose own box hides its cell) is one sample (coverage of its cell, detected or not).
  /// Thread-safe. Without a household memory in `session` it does nothing.
  void Add(const core::Observation& look, const estimator::Session& session,
           const core::Household& truth);
  /// coverage_lo,coverage_hi,objects,detected,rate (a row for coverage exactly 0, then the
  /// bins). Throws std::runtime_error naming the file if it cannot be written.
  void WriteCsv(const std::string& path) const;
  /// The same as a Markdown table (for the log).
  std::string Table() const;
  int64_t samples() const;

 private:
  mutable std::mutex mu_;
  std::vector<int64_t> n_ = std::vector<int64_t>(kBins + 1, 0);
  std::vector<int64_t> seen_ = std::vector<int64_t>(kBins + 1, 0);
};

}  // namespace coco::bench
