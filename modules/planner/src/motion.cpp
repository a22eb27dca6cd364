#include "coco/planner/motion.h"

#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <mutex>
#include <random>

#include "coco/core/util.h"

namespace coco::planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

const char* ToString(MotionStatus s) {
  switch (s) {
    case MotionStatus::kStraight:
      return "straight";
    case MotionStatus::kGridPath:
      return "grid path";
    case MotionStatus::kPlanned:
      return "planned";
    case MotionStatus::kStartInvalid:
      return "start in collision";
    case MotionStatus::kGoalInvalid:
      return "goal in collision";
    case MotionStatus::kFailed:
      return "no path found";
  }
  return "?";
}

void SeedOmplOnce(uint64_t seed) {
  static std::once_flag once;
  static uint64_t used = 0;
  std::call_once(once, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // failures are reported as statuses
    // OMPL seeds are 32-bit positive; 0 would mean "random".
    used = seed % 2147483647ull;
    if (used == 0) used = 1;
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(used));
  });
  if (seed % 2147483647ull != used && !(used == 1 && seed % 2147483647ull == 0))
    spdlog::debug("OMPL already seeded with {}; ignoring seed {}", used, seed);
}

namespace {

// SE(2) sampler with its own seeded engine, so a query's result depends on its seed only
// (OMPL's samplers draw from the process-global seed sequence instead).
class SeededSE2Sampler : public ob::StateSampler {
 public:
  SeededSE2Sampler(const ob::StateSpace* space, uint64_t seed)
      : ob::StateSampler(space), rng_(seed) {}
  void sampleUniform(ob::State* state) override {
    const auto* se2 = space_->as<ob::SE2StateSpace>();
    const ob::RealVectorBounds& b = se2->getBounds();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(U(b.low[0], b.high[0]), U(b.low[1], b.high[1]));
    s->setYaw(U(-core::kPi, core::kPi));
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto* n = near->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    s->setXY(n->getX() + U(-distance, distance), n->getY() + U(-distance, distance));
    s->setYaw(n->getYaw() + U(-distance, distance));
    space_->enforceBounds(state);
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double std_dev) override {
    const auto* n = mean->as<ob::SE2StateSpace::StateType>();
    auto* s = state->as<ob::SE2StateSpace::StateType>();
    std::normal_distribution<double> g(0.0, std_dev);
    s->setXY(n->getX() + g(rng_), n->getY() + g(rng_));
    s->setYaw(n->getYaw() + g(rng_));
    space_->enforceBounds(state);
  }

 private:
  double U(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  core::Rng rng_;
};

}  // namespace

BaseMotionPlanner::BaseMotionPlanner(const CollisionWorld& world, MotionOptions options,
                                     GeodesicMap* grid)
    : world_(world), opt_(std::move(options)), grid_(grid) {}

namespace {
// Greedy string pulling: from each kept point jump to the farthest later one reachable in a
// straight line. Deterministic (OMPL's simplifier draws from the global RNG).
std::vector<core::Pose2> Shortcut(const CollisionWorld& world, const std::vector<core::Pose2>& raw,
                                  double radius, double step) {
  std::vector<core::Pose2> out{raw.front()};
  size_t i = 0;
  while (i + 1 < raw.size()) {
    size_t j = raw.size() - 1;
    while (j > i + 1 && !world.SegmentFree(raw[i].xy(), raw[j].xy(), radius, step)) --j;
    out.push_back(raw[j]);
    i = j;
  }
  return out;
}
}  // namespace

MotionStatus BaseMotionPlanner::Plan(const core::Pose2& a, const core::Pose2& b, double deadline_s,
                                     uint64_t seed, std::vector<core::Pose2>* path) const {
  path->clear();
  // The start may sit closer to geometry than the clearance (e.g. a real robot after a pick);
  // then this one motion is planned with the bare footprint.
  double radius = opt_.radius_m;
  if (!world_.Free(a.xy(), radius)) {
    radius = opt_.footprint_radius_m;
    if (!world_.Free(a.xy(), radius)) return MotionStatus::kStartInvalid;
  }
  if (!world_.Free(b.xy(), radius)) return MotionStatus::kGoalInvalid;
  if (world_.SegmentFree(a.xy(), b.xy(), radius, opt_.step_m)) {
    *path = {a, b};
    return MotionStatus::kStraight;
  }
  if (grid_) {
    std::vector<Eigen::Vector2d> pts;
    if (grid_->Path(a.xy(), b.xy(), &pts)) {
      std::vector<core::Pose2> raw;
      for (size_t i = 0; i < pts.size(); ++i) {
        const double yaw = i + 1 < pts.size() ? std::atan2(pts[i + 1].y() - pts[i].y(),
                                                           pts[i + 1].x() - pts[i].x())
                                              : b.yaw;
        raw.push_back({pts[i].x(), pts[i].y(), yaw});
      }
      raw.front() = a;
      raw.back() = b;
      std::vector<core::Pose2> cut = Shortcut(world_, raw, radius, opt_.step_m);
      if (world_.PathFree(cut, radius, opt_.step_m)) {
        *path = std::move(cut);
        return MotionStatus::kGridPath;
      }
    }
  }
  ++ompl_calls_;
  auto space = std::make_shared<ob::SE2StateSpace>();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, world_.bounds().min.x());
  bounds.setLow(1, world_.bounds().min.y());
  bounds.setHigh(0, world_.bounds().max.x());
  bounds.setHigh(1, world_.bounds().max.y());
  space->setBounds(bounds);
  space->setStateSamplerAllocator([seed](const ob::StateSpace* sp) -> ob::StateSamplerPtr {
    return std::make_shared<SeededSE2Sampler>(sp, seed);
  });
  og::SimpleSetup ss(space);
  const CollisionWorld& world = world_;
  ss.setStateValidityChecker([&world, radius](const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return world.Free(Eigen::Vector2d(se2->getX(), se2->getY()), radius);
  });
  // Resolution is a fraction of the space's extent (OMPL convention).
  const double extent = space->getMaximumExtent();
  ss.getSpaceInformation()->setStateValidityCheckingResolution(
      std::clamp(opt_.step_m / extent, 1e-5, 0.05));
  if (opt_.planner == "prm")
    ss.setPlanner(std::make_shared<og::PRM>(ss.getSpaceInformation()));
  else
    ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(a.x, a.y);
  start->setYaw(a.yaw);
  goal->setXY(b.x, b.y);
  goal->setYaw(b.yaw);
  // SO(2) rejects yaw = +pi exactly as out of bounds; normalise (the endpoints are restored
  // exactly in the returned path).
  space->enforceBounds(start.get());
  space->enforceBounds(goal.get());
  ss.setStartAndGoalStates(start, goal);
  const double t_end = std::min(deadline_s, core::MonotonicSeconds() + opt_.max_time_s);
  ob::PlannerTerminationCondition ptc([t_end] { return core::MonotonicSeconds() > t_end; });
  const ob::PlannerStatus st = ss.solve(ptc);
  if (st != ob::PlannerStatus::EXACT_SOLUTION) return MotionStatus::kFailed;
  const og::PathGeometric& p = ss.getSolutionPath();
  std::vector<core::Pose2> raw;
  for (size_t i = 0; i < p.getStateCount(); ++i) {
    const auto* s = p.getState(i)->as<ob::SE2StateSpace::StateType>();
    raw.push_back({s->getX(), s->getY(), s->getYaw()});
  }
  raw.front() = a;
  raw.back() = b;
  if (!opt_.simplify) {
    *path = std::move(raw);
  } else {
    *path = Shortcut(world_, raw, radius, opt_.step_m);
  }
  // OMPL checks motions at a resolution relative to the extent; re-check exactly at step_m.
  if (!world_.PathFree(*path, radius, opt_.step_m)) {
    path->clear();
    return MotionStatus::kFailed;
  }
  return MotionStatus::kPlanned;
}

}  // namespace coco::planner
