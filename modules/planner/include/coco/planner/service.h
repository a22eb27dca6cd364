// The coco_planner process without its transport: the known layout (a new Planner when it
// changes), the latest belief, and at most one request that waits for a fresh belief. The LCM
// node (planner_node.cpp) and the in-process harness (sim/stack) both drive this class, so
// the request -> plan conversion and the waiting policy exist once.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include "coco/core/belief.h"
#include "coco/core/camera.h"
#include "coco/core/episode.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/planner/planner.h"

namespace coco::planner {

class PlanService {
 public:
  /// Builds the visibility model of a known layout (null: room-based views, see Planner).
  using VisibilityFactory =
      std::function<std::unique_ptr<core::VisibilityModel>(const core::Household& known)>;
  /// A belief as received, read against a layout (throws if it does not fit the layout).
  using BeliefReader = std::function<core::BeliefState(const core::Household& known)>;

  /// Loads and checks the PDDL files now (throws), not at the first world.
  PlanService(PlannerConfig cfg, core::CameraConfig camera, core::RobotConfig robot,
              VisibilityFactory visibility);
  ~PlanService();

  /// The known layout. Returns false (and keeps everything) if it equals the one held;
  /// otherwise builds a new planner and reads the held belief against the new layout.
  bool SetWorld(const core::Household& known);
  /// The latest belief, kept as a reader so that a belief arriving before its world is read
  /// once the world is known. Throws (from `read`) if it does not fit the layout held.
  void SetBelief(BeliefReader read);
  /// Queues `request` (replacing an unanswered one) at monotonic time `now_s`. A request
  /// sent again (the same id and content: its plan was lost, or the request, or it was
  /// duplicated on the way) is answered with the plan made for it, without planning again;
  /// a repeat of the request still waiting changes nothing. Same id, other content (an
  /// executor restarted from an old state) is a new request.
  void Submit(const core::PlanRequest& request, double now_s);
  /// Repeated requests answered from the stored plan since start.
  int64_t replayed() const { return replayed_; }
  /// The queued request's plan once a belief at least as recent as request.belief_seq is held,
  /// or once planner.belief_wait_s has passed (then with the latest belief, logged). A request
  /// whose goal surface is not in the held layout waits up to planner.world_wait_s for a world
  /// that has it, then is answered (kInvalidInput naming the surface).
  std::optional<core::Plan> Poll(double now_s);
  /// Plans `request` now against the belief held (status kInvalidInput without a world).
  core::Plan Answer(const core::PlanRequest& request);

  bool has_world() const { return planner_ != nullptr; }
  const core::Household* world() const { return known_ ? &*known_ : nullptr; }
  const core::BeliefState* belief() const { return belief_ ? &*belief_ : nullptr; }
  /// One line for the heartbeat: the world or the last request's status.
  const std::string& status() const { return status_; }
  bool ok() const { return has_world(); }

 private:
  PlannerConfig cfg_;
  core::CameraConfig camera_;
  core::RobotConfig robot_;
  VisibilityFactory make_visibility_;
  std::optional<core::Household> known_;
  std::string known_yaml_;
  std::unique_ptr<core::VisibilityModel> vis_;
  std::unique_ptr<Planner> planner_;
  BeliefReader read_belief_;
  std::optional<core::BeliefState> belief_;
  std::optional<core::PlanRequest> pending_;
  double pending_since_ = 0.0;
  std::optional<std::pair<core::PlanRequest, core::Plan>> answered_;  ///< the last one
  std::optional<core::Plan> replay_;  ///< a repeated request's stored plan, for Poll
  int64_t replayed_ = 0;
  std::string status_ = "no world yet";
};

}  // namespace coco::planner
