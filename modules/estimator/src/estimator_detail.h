// Helpers shared by the estimator's source files (estimator.cpp, estimator_update.cpp,
// estimator_lgbu.cpp). Internal: not installed.
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

#include "coco/core/geometry.h"

namespace coco::estimator::detail {

/// The occluder box of an object seen at `center` with the detector's extent `size` (a 2-D
/// box and depth); a zero component of `size` (unknown) is a cube side of 2 * default_half_m.
core::Box ObjectOccluder(const std::string& name, const Eigen::Vector3d& center,
                         const Eigen::Vector3d& size, double default_half_m);

/// Divides by the sum; throws std::invalid_argument naming `what` when there is no positive,
/// finite mass.
void NormalizeInPlace(std::vector<double>* v, const char* what);

}  // namespace coco::estimator::detail
