// The visibility model the estimator benchmark uses: modules/visibility's BulletVisibility when it
// is built in this tree, else the analytic ray caster of the estimator tests. Compiled in the
// estimator's directory (coco_estimator_bench_support) so the choice follows this module's
// configuration.
#pragma once

#include <memory>
#include <string>

#include "coco/core/camera.h"
#include "coco/core/household.h"

namespace coco::estimator {

std::unique_ptr<core::VisibilityModel> MakeBenchVisibility(const core::Household& h,
                                                           const core::CameraConfig& cam,
                                                           std::string* label);

}  // namespace coco::estimator
