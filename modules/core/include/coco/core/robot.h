// Robot state, actions and observations as plain data (no LCM): what the executor sends,
// what the robot (sim or HSR bridge) reports, what the estimator consumes.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <vector>

#include "coco/core/actions.h"
#include "coco/core/camera.h"
#include "coco/core/geometry.h"

namespace coco::core {

struct RobotState {
  Pose2 base;              ///< map frame
  double head_pan = 0.0;   ///< [rad]
  double head_tilt = 0.0;  ///< [rad]
  /// Camera optical centre above the floor [m], set by the torso lift (HSR arm_lift_joint);
  /// the default is CameraConfig's min_height_m (torso down).
  double head_height_m = 1.0;
  std::string held_object;  ///< "" if the gripper is empty
};

// ActionKind and its table (wire value, PDDL name, what it does): coco/core/actions.h.

struct Action {
  ActionKind kind = ActionKind::kMoveBase;
  std::string object;       ///< detect/pick/place: object (class) the action is about
  std::string surface;      ///< detect/pick/place: surface
  std::string room;         ///< room of that surface
  std::vector<Pose2> path;  ///< move_base: waypoints including start and goal
  double head_pan = 0.0;    ///< move_head/detect: head joints [rad]
  double head_tilt = 0.0;
  /// move_head/detect: camera height above the floor [m] (torso lift); <= 0 = keep the
  /// current height.
  double head_height_m = 0.0;
  Eigen::Vector3d target = Eigen::Vector3d::Zero();  ///< detect: belief pose; place: point
  double cost = 0.0;                                 ///< planner cost
  /// detect: bel(x_r, x_s) of the looked-at surface in the belief the plan was made on (the
  /// belief DetectCost was charged for); 0 for other kinds.
  double belief = 0.0;
  double timeout_s = 0.0;  ///< 0 = robot default
};

/// The paper's DetectCost = c_a / bel(x_r, x_s) (Sec. II), clipped to `max_cost` (also when
/// bel <= 0). The one definition: the planner charges it, the estimator's pose variant uses it.
double DetectCost(double bel, double c_a, double max_cost);

/// Numeric values equal the action_status_t constants.
enum class ActionOutcome : int8_t {
  kRunning = 1,
  kSucceeded = 2,
  kFailed = 3,
  kPreempted = 4,
  kRejected = 5
};
const char* ToString(ActionOutcome o);

/// The camera pose of a robot state.
CameraPose CameraOf(const CameraConfig& cam, const RobotState& s);

struct ActionResult {
  ActionOutcome outcome = ActionOutcome::kSucceeded;
  std::string reason;       ///< why, if not succeeded
  double duration_s = 0.0;  ///< simulated (sim) or measured (HSR) execution time [s]
};

struct Detection {
  std::string object_class;                            ///< e.g. "banana"
  std::string object_id;                               ///< instance label if known, else the class
  double confidence = 1.0;                             ///< [0,1]
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m], map
  /// Extent of its axis-aligned box [m] (a 2-D box and depth give it); zero = unknown.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string surface;  ///< surface it rests on ("" if unknown)
};

/// What one detect action saw.
struct Observation {
  int64_t command_id = 0;
  /// Capture time [s] on the robot's clock (over LCM the message's utime; in-process the
  /// simulator's clock). The household memory orders and ages its looks by it.
  double time_s = 0.0;
  RobotState robot;   ///< robot state at capture
  CameraPose camera;  ///< camera pose at capture
  std::string looked_at_surface;
  std::vector<Detection> detections;
};

}  // namespace coco::core
