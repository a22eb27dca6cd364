// What an object of the planner stands for (a surface, a belief pose, a base configuration, a
// trajectory ...): the streams fill it (streams.h), the plan extraction reads it
// (plan_actions.h). Internal to coco_planner.
#pragma once

#include <Eigen/Core>

#include <vector>

#include "coco/core/geometry.h"

namespace coco::planner {

/// What an object stands for. Optimistic objects carry only an anchor for cost bounds.
struct Payload {
  enum Kind { kNone, kItem, kSurface, kRoom, kPoint, kConf, kHead, kGrasp, kTraj } kind = kNone;
  int index = -1;  ///< surface / room index; surface of a point
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  core::Pose2 conf;
  double pan = 0.0, tilt = 0.0, height = 0.0;  ///< head: joints [rad], camera height [m]
  std::vector<core::Pose2> path;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();  ///< the value is within `slack` of it [m]
  double slack = 0.0;
  int q1 = -1, q2 = -1;                                             ///< trajectory end confs
  enum Role { kNoRole, kStart, kView, kGraspConf } role = kNoRole;  ///< confs
  int pose = -1;        ///< view / grasp confs: the pose object they were made for
  double share = -1.0;  ///< view confs: share of the surface belief the view sees (-1 unknown)
};

}  // namespace coco::planner
