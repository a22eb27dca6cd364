// Base motion in SE(2): a straight line when it is collision-free, else a shortcut path on
// the geodesic grid if it is collision-free at the planning clearance, else OMPL (RRTConnect
// or PRM) with an FCL validity checker, shortcut, bounded by the household bounds.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "coco/core/geometry.h"
#include "coco/planner/collision.h"
#include "coco/planner/geodesic.h"

namespace coco::planner {

struct MotionOptions {
  double radius_m = 0.25;  ///< base radius incl. clearance used for validity [m]
  double footprint_radius_m =
      0.22;              ///< bare base radius, used only if the start violates radius_m [m]
  double step_m = 0.02;  ///< collision-check spacing along segments [m]
  std::string planner = "rrtconnect";  ///< "rrtconnect" or "prm"
  double max_time_s = 0.5;             ///< OMPL time per query [s] (also bounded by the deadline)
  bool simplify = true;
};

enum class MotionStatus { kStraight, kGridPath, kPlanned, kStartInvalid, kGoalInvalid, kFailed };
const char* ToString(MotionStatus s);

/// Seeds OMPL's global RNG. OMPL only honours this before its first RNG is built, so the
/// first call in a process wins; later calls with another seed are ignored (and logged).
void SeedOmplOnce(uint64_t seed);

class BaseMotionPlanner {
 public:
  /// `grid` (optional, may be null) offers a shortcut grid path before OMPL is called.
  BaseMotionPlanner(const CollisionWorld& world, MotionOptions options,
                    GeodesicMap* grid = nullptr);
  /// Plans a to b; on success `path` holds waypoints from a to b (yaw of b at the end).
  /// `deadline_s` is a core::MonotonicSeconds() time. OMPL samples with `seed`, and the
  /// shortcutting is deterministic, so the result depends only on (a, b, seed) unless the
  /// time limit cuts the search short.
  MotionStatus Plan(const core::Pose2& a, const core::Pose2& b, double deadline_s, uint64_t seed,
                    std::vector<core::Pose2>* path) const;
  int64_t num_ompl_calls() const { return ompl_calls_; }

 private:
  const CollisionWorld& world_;
  MotionOptions opt_;
  GeodesicMap* grid_;
  mutable int64_t ompl_calls_ = 0;
};

}  // namespace coco::planner
