// Helpers shared by the estimator's source files (estimator.cpp, estimator_update.cpp,
// estimator_lgbu.cpp). Internal: not installed.
#pragma once

#include <vector>

namespace coco::estimator::detail {

/// Divides by the sum; throws std::invalid_argument naming `what` when there is no positive,
/// finite mass.
void NormalizeInPlace(std::vector<double>* v, const char* what);

}  // namespace coco::estimator::detail
