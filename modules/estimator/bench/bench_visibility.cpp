#include "bench_visibility.h"

#include "../test/test_support.h"
#ifdef COCO_HAVE_BULLET_VISIBILITY
#include "coco/visibility/bullet_visibility.h"
#endif

namespace coco::estimator {

std::unique_ptr<core::VisibilityModel> MakeBenchVisibility(const core::Household& h,
                                                           const core::CameraConfig& cam,
                                                           std::string* label) {
#ifdef COCO_HAVE_BULLET_VISIBILITY
  *label = "bullet visibility";
  return std::make_unique<visibility::BulletVisibility>(h, cam);
#else
  *label = "analytic ray caster (no broadphase)";
  return std::make_unique<test::AnalyticVisibility>(h, cam);
#endif
}

}  // namespace coco::estimator
