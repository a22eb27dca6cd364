// The belief as other modules see it: what the estimator exports and the planner consumes.
// Plain data, indexed like the Household's rooms and surfaces.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "coco/core/household.h"

namespace coco::core {

struct Particle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m], map
  double weight = 0.0;  ///< normalised within its (object, surface) filter
};

struct ObjectBelief {
  std::string object;                      ///< task object class
  std::vector<double> room_prob;           ///< bel(x_r), one per household room
  std::vector<double> surface_given_room;  ///< bel(x_s | x_r of s), one per surface
  std::vector<double> surface_visibility;  ///< v_s of the last look, one per surface
  /// Pose particles per surface (possibly a heaviest-first summary), one list per surface.
  std::vector<std::vector<Particle>> particles;
  bool found = false;  ///< detected at least once
  Eigen::Vector3d found_position = Eigen::Vector3d::Zero();
  int found_surface = -1;

  /// bel(x_r, x_s) for surface s.
  double SurfaceJoint(const Household& h, int s) const {
    return room_prob.at(h.RoomOfSurface(s)) * surface_given_room.at(s);
  }
};

struct BeliefState {
  int64_t seq = 0;
  std::string method;
  int64_t last_command_id = 0;
  std::vector<ObjectBelief> objects;
  /// Objects seen so far, as the boxes the estimator's visibility treats as occluders; the
  /// planner's inverse-visibility looks past them too (a view blocked by a cereal box is not
  /// proposed again).
  std::vector<Box> occluders;
  const ObjectBelief* Find(const std::string& object) const {
    for (const auto& o : objects)
      if (o.object == object) return &o;
    return nullptr;
  }
};

/// What the estimator's household memory publishes (COCO_MEMORY): the objects it has seen,
/// how sure it still is of each, and the move rate it has learned.
struct MemorySummary {
  struct Object {
    std::string cls;                                     ///< object class
    std::string surface;                                 ///< surface it was last seen on
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< where [m], map
    double last_seen_s = 0.0;                            ///< when, on the robot's clock [s]
    double p_there = 0.0;                                ///< P(still on that surface now) [0,1]
  };
  std::string layout;  ///< the household it belongs to
  int entries = 0;     ///< looks and placements kept
  int64_t bytes = 0;   ///< approximate size kept [bytes]
  double move_rate_per_h = 0.0, move_rate_lo_per_h = 0.0, move_rate_hi_per_h = 0.0;  ///< [1/h]
  std::vector<Object> objects;
};

}  // namespace coco::core
