#include "bench_visibility.h"

#include "../test/test_support.h"
#include "coco/visibility/bullet_visibility.h"

namespace coco::estimator {

std::unique_ptr<core::VisibilityModel> MakeBenchVisibility(const core::Household& h,
                                                           const core::CameraConfig& cam,
                                                           std::string* label) {
  *label = "bullet visibility";
  return std::make_unique<visibility::BulletVisibility>(h, cam);
}

}  // namespace coco::estimator
