// The headless simulator: the true household (with objects), the robot state, and the
// execution of core::Action with a simulated duration from the time model. No transport.
//
// Collision checking for the base is 2-D: the base disc (RobotConfig.base_radius_m) against
// the footprints (oriented rectangles) of walls, surfaces and obstacles, sampled every
// SimConfig.path_step_m along each path segment. Detection uses BulletVisibility with every
// true object in the world, ignoring the object whose visibility is asked.
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "coco/core/camera.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/core/util.h"
#include "coco/simulator/sim_config.h"
#include "coco/visibility/bullet_visibility.h"

namespace coco::sim {

/// Distance [m] from point p to the footprint rectangle of box b (0 inside).
double FootprintDistance(const core::Box& b, const Eigen::Vector2d& p);

/// Time model values (pure functions; the simulator uses exactly these).
/// move_base: path length / speed + total |turn| / turn rate, the turn summed over the
/// start yaw -> path[0] -> path[1] ... (omni base: translation and rotation in sequence).
double MoveBaseDuration(const TimeModel& t, double start_yaw, const std::vector<core::Pose2>& path);
/// move_head: max(|d pan| / head speed, |d tilt| / head speed, |d height| / lift speed): the
/// head joints and the torso lift move simultaneously.
double MoveHeadDuration(const TimeModel& t, const core::RobotState& from, double pan1, double tilt1,
                        double height1_m);

/// The result of one action, with its observation for detect.
struct ExecutedAction {
  core::ActionResult result;
  std::optional<core::Observation> observation;
};

class Simulator {
 public:
  /// `truth` must contain the objects. `seed` feeds detection noise (DeriveSeed'ed inside).
  Simulator(core::Household truth, SimConfig cfg, core::CameraConfig camera,
            core::RobotConfig robot, uint64_t seed);
  ~Simulator();

  /// Executes one action and advances the simulated clock by its duration.
  ExecutedAction Execute(const core::Action& action);
  /// Idempotent execution for the node: an id seen before returns the stored result again
  /// without acting (the executor may resend after a restart).
  ExecutedAction ExecuteOnce(int64_t command_id, const core::Action& action, bool* repeated);
  /// Whether ExecuteOnce has already run `command_id`.
  bool Executed(int64_t command_id) const { return done_.count(command_id) > 0; }

  const core::RobotState& state() const { return state_; }
  void set_state(const core::RobotState& s) { state_ = s; }
  /// The true household, objects at their current places (held object: at the gripper).
  const core::Household& truth() const { return truth_; }
  /// What a robot is told: layout without object placements.
  core::Household KnownLayout() const { return truth_.KnownLayout(); }
  double sim_time_s() const { return sim_time_s_; }
  /// Time passes with the robot idle (between tasks: people live in the house) [s].
  void AdvanceClock(double dt_s);
  /// People moved things: the household's objects are now these (same layout). Throws
  /// std::invalid_argument for an object on an unknown surface.
  void SetObjects(std::vector<core::ObjectPlacement> objects);
  core::CameraPose CameraPose() const;

  /// True iff the base disc at p touches a wall/surface/obstacle footprint; `what` names it.
  bool BaseCollides(const core::Pose2& p, std::string* what = nullptr) const;
  /// Visible fraction of the true object `name` from the current camera pose.
  double ObjectVisibleFraction(const std::string& name) const;
  /// The largest visible fraction of the true object `name` from a fixed set of views the
  /// robot can take: base poses inside the house and clear of its footprints, on rings
  /// 0.9-2.4 m around the object, facing it, the camera at its lowest and highest and aimed
  /// at it within the head's limits (ray casts against the layout and the other objects).
  /// Below SimConfig::detect_min_visible_fraction no look finds it: people have hidden it.
  /// Costs 256 views of 15 ray casts (about a millisecond).
  double BestViewFraction(const std::string& name) const;
  /// BestViewFraction(name) >= findable_min_visible_fraction: plainly in sight from some
  /// view, so a look the planner chooses without knowing the objects can find it.
  bool Findable(const std::string& name) const {
    return BestViewFraction(name) >= cfg_.findable_min_visible_fraction;
  }

 private:
  core::ActionResult MoveBase(const core::Action& a);
  core::ActionResult MoveHead(const core::Action& a);
  core::ActionResult Detect(const core::Action& a, core::Observation* obs);
  core::ActionResult Pick(const core::Action& a);
  core::ActionResult Place(const core::Action& a);
  int FindObject(const std::string& name_or_class) const;
  void RebuildVisibility();

  core::Household truth_;
  SimConfig cfg_;
  core::CameraConfig camera_;
  core::RobotConfig robot_;
  core::RobotState state_;
  core::Rng rng_;
  double sim_time_s_ = 0.0;
  std::unique_ptr<visibility::BulletVisibility> vis_;  // layout + objects not held
  std::map<int64_t, ExecutedAction> done_;
};

}  // namespace coco::sim
