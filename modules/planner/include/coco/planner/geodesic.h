// Approximate shortest base-path lengths in the known layout: 8-connected Dijkstra on an
// occupancy grid of the household bounds (a cell is free if the bare base disc at its
// centre is collision-free). Used only for the optimistic MoveCost estimates that order plan
// skeletons; real motions come from BaseMotionPlanner. Distance fields are cached per target
// cell, so repeated queries (and repeated solves in the same layout) are cheap.
#pragma once

#include <Eigen/Core>

#include <unordered_map>
#include <vector>

#include "coco/planner/collision.h"

namespace coco::planner {

class GeodesicMap {
 public:
  GeodesicMap(const CollisionWorld& world, double cell_m, double radius_m);
  /// Path length estimate from a to b [m]; Euclidean if no grid path exists.
  double Distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b);
  /// The grid path from a to b as points (a, cell centres..., b) by descending the distance
  /// field of b; false if none. Not collision-checked at the planner's clearance.
  bool Path(const Eigen::Vector2d& a, const Eigen::Vector2d& b, std::vector<Eigen::Vector2d>* pts);
  int num_fields() const { return static_cast<int>(fields_.size()); }

 private:
  int Cell(const Eigen::Vector2d& p) const;
  Eigen::Vector2d Center(int c) const;
  const std::vector<float>& Field(int target);

  double cell_;
  Eigen::Vector2d origin_;
  int nx_ = 0, ny_ = 0;
  std::vector<uint8_t> free_;
  std::vector<int> nearest_free_;  // cell -> nearest free cell (itself if free, -1 if none)
  std::unordered_map<int, std::vector<float>> fields_;
};

}  // namespace coco::planner
