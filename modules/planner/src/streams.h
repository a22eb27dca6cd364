// The C++ side of the streams of config/pddl/stream.pddl (docs/planner.md, "Streams"): what
// each object stands for (Payload), the samplers (belief poses, inverse visibility, grasp,
// simplified HSR inverse kinematics, place poses, base motion) and the cost functions
// (DetectCost, MoveCost and their lower bounds for optimistic objects). Internal to
// coco_planner: Planner::Solve builds one FetchStreams per request.
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "coco/core/belief.h"
#include "coco/core/camera.h"
#include "coco/core/geometry.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"
#include "coco/core/util.h"
#include "coco/planner/collision.h"
#include "coco/planner/config.h"
#include "coco/planner/focused.h"
#include "coco/planner/geodesic.h"
#include "coco/planner/motion.h"
#include "payload.h"

namespace coco::planner {

enum class StreamKind { kPoseB, kVisibility, kGrasp, kIk, kPlacePose, kMotion };

/// A stream the planner implements: its name in stream.pddl (lower case) and how many
/// inputs and outputs it must declare (read by position).
struct StreamSpec {
  const char* name;
  StreamKind kind;
  size_t inputs, outputs;
};
extern const StreamSpec kStreams[6];

/// Throws std::invalid_argument for a stream without a C++ implementation.
StreamKind KindOf(const std::string& name);

class FetchStreams : public StreamEvaluator {
 public:
  FetchStreams(const core::Household& h, const PlannerConfig& cfg, const core::CameraConfig& cam,
               const core::RobotConfig& robot, const core::VisibilityModel* vis,
               const CollisionWorld& world, const BaseMotionPlanner& motion, GeodesicMap* geo,
               const core::ObjectBelief* belief, const core::Pose2& start, uint64_t seed,
               double deadline_s)
      : h_(h),
        cfg_(cfg),
        cam_(cam),
        robot_(robot),
        vis_(vis),
        world_(world),
        motion_(motion),
        geo_(geo),
        belief_(belief),
        start_(start.xy()),
        seed_(seed),
        deadline_(deadline_s) {}

  std::deque<Payload> payload;  ///< deque: At() may grow it while references are held
  int goal_surface = -1;

  Payload& At(int id) {
    if (static_cast<int>(payload.size()) <= id) payload.resize(id + 1);
    return payload[id];
  }

  void OnOptimistic(const StreamDecl& s, const std::vector<int>& in,
                    const std::vector<int>& out) override;
  bool Evaluate(const StreamDecl& s, const std::vector<int>& in, int call, ObjectTable* objects,
                std::vector<int>* out) override;
  // Base motions a determinised fetch plan can use: from the start; from a view pose to a
  // grasp pose for the same belief pose (detect, then pick); between grasp poses of two
  // different poses (pick, then place). Prunes the O(N^2) motion clique to O(N).
  bool Relevant(const StreamDecl& s, const std::vector<int>& in) override;
  double Cost(const std::string& fn, const std::vector<int>& args) override;
  void SetConf(int id, const core::Pose2& q);

 private:
  // The call-th heaviest particle of (target, surface); uniform on the top face when the
  // belief carries no particles for that surface.
  bool BeliefPose(int si, int call, core::Rng* rng, Eigen::Vector3d* point);
  // Where the object may be on surface si, as weighted points for judging a view: the
  // belief's particles there, else a 5 x 5 grid on the top face.
  const std::vector<core::Particle>& Probes(int si);
  // Share of the probes' weight visible from `cp` (frustum + ray casts when a model is given).
  double Coverage(const core::CameraPose& cp, const std::vector<core::Particle>& probes);
  // A base pose on the ring around the belief pose, facing it, and a head configuration
  // (pan, tilt, camera height) that sees it. The height is chosen per base pose: the one whose
  // view covers the largest share of the surface's belief, the lowest unless a higher one
  // gains view_height_min_gain (a 1.3 m shelf top is invisible from a 1.0 m head).
  bool InverseVisibility(const Payload& pb, core::Rng* rng, core::Pose2* base, Payload* head,
                         double* share = nullptr);
  // The arm reaches over furniture and clutter but not through a wall: true iff the
  // straight reach from the base centre to the point crosses a wall footprint (2 cm steps).
  bool ArmCrossesWall(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const;
  // Simplified HSR arm: reachable iff the point is within [min_reach, reach] of the base
  // centre horizontally, the reach crosses no wall, and the surface top is at most
  // arm_max_height.
  bool InverseKinematics(const Payload& p, core::Rng* rng, core::Pose2* base);

  const core::Household& h_;
  const PlannerConfig& cfg_;
  const core::CameraConfig& cam_;
  const core::RobotConfig& robot_;
  const core::VisibilityModel* vis_;
  const CollisionWorld& world_;
  const BaseMotionPlanner& motion_;
  GeodesicMap* geo_;
  const StreamDecl* motion_decl_ = nullptr;
  const core::ObjectBelief* belief_;
  std::map<int, std::vector<core::Particle>> probes_;  // Probes() per surface, this solve
  Eigen::Vector2d start_;
  uint64_t seed_;
  double deadline_;
};

}  // namespace coco::planner
