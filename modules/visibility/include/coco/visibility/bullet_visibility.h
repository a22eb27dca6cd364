// Ray-cast visibility against a household's box geometry with Bullet's collision world
// (btCollisionWorld + btDbvtBroadphase, box shapes, no rendering).
//
// A point is visible from a camera pose iff it is inside the camera frustum and depth range
// (core::InFrustum) and the segment from the optical centre to the point hits nothing. The
// segment stops `epsilon_m` short of the point, so the surface a point rests on (or the
// object whose face the point samples) does not hide the point itself.
//
// Used by the estimator (particles against the known layout + detected objects) and by the
// simulator (ground-truth detection against the layout + all other true objects).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "coco/core/camera.h"
#include "coco/core/geometry.h"
#include "coco/core/household.h"

namespace coco::visibility {

struct VisibilityOptions {
  /// Add the household's ground-truth objects as static occluders (simulator only).
  bool include_objects = false;
  /// The ray stops this far before the point [m]; hits beyond that do not occlude.
  double epsilon_m = 0.01;
};

/// Counters for the last Visible() call (benchmarks and tests).
struct VisibilityStats {
  int64_t tested = 0;      ///< points tested
  int64_t in_frustum = 0;  ///< points that passed the frustum + range test (= rays cast)
  int64_t visible = 0;
};

class BulletVisibility : public core::VisibilityModel {
 public:
  BulletVisibility(const core::Household& household, const core::CameraConfig& camera,
                   VisibilityOptions options = {});
  ~BulletVisibility() override;
  BulletVisibility(const BulletVisibility&) = delete;
  BulletVisibility& operator=(const BulletVisibility&) = delete;

  /// mask[i] = 1 iff points[i] is in the frustum/range and not occluded.
  void Visible(const core::CameraPose& pose, const std::vector<Eigen::Vector3d>& points,
               std::vector<uint8_t>* mask) const override;
  /// Replaces the dynamic occluders (e.g. detected objects). Static geometry is kept.
  void SetDynamicOccluders(const std::vector<core::Box>& boxes) override;

  /// Visible(), ignoring hits on the occluder (static or dynamic) named `ignore` (e.g. the
  /// object whose visibility is asked, when it is itself in the world). "" ignores none.
  void VisibleIgnoring(const core::CameraPose& pose, const std::vector<Eigen::Vector3d>& points,
                       const std::string& ignore, std::vector<uint8_t>* mask) const;

  /// Fraction of BoxSamplePoints(box) that are visible, in [0,1]. `ignore` as above.
  double VisibleFraction(const core::CameraPose& pose, const core::Box& box,
                         const std::string& ignore = "") const;

  /// True iff the segment a -> b (stopping epsilon short of b) hits no occluder.
  bool SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                    const std::string& ignore = "") const;

  const core::CameraConfig& camera() const { return camera_; }
  const VisibilityStats& last_stats() const { return stats_; }
  /// Number of static and dynamic occluder boxes in the world.
  int num_static() const;
  int num_dynamic() const;

 private:
  struct World;
  std::unique_ptr<World> world_;
  core::CameraConfig camera_;
  VisibilityOptions options_;
  mutable VisibilityStats stats_;
};

/// Sample points of an object box: its 8 corners pulled 10% toward the centre, the centre,
/// and the 6 face centres pulled 10% inward (15 points, map frame).
std::vector<Eigen::Vector3d> BoxSamplePoints(const core::Box& box, double shrink = 0.9);

/// Builds a BulletVisibility for a known layout: the factory the estimator's Session and the
/// planner's PlanService take (the nodes and the in-process harness alike).
std::function<std::unique_ptr<core::VisibilityModel>(const core::Household&)> Factory(
    const core::CameraConfig& camera);

/// The box of a ground-truth object placement (named after the object).
core::Box ObjectBox(const core::ObjectPlacement& o);

}  // namespace coco::visibility
