// BM_Replan/<layout>: one Planner::Solve on a generated grid house with a mid-episode belief
// (random room/surface beliefs, 64 weighted particles per surface, target not found), robot
// in the first room, goal surface in the last room. The Planner (FCL broadphase, parsed
// PDDL) is built once, as in the node; the time is the solve alone.
#include <benchmark/benchmark.h>

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <random>
#include <string>

#include "coco/core/util.h"
#include "coco/planner/planner.h"

namespace {

using namespace coco;

// cols x rows rooms of 4 m x 4 m; 1 m doorways in the middle of every interior wall;
// `per_room` 0.7 m boxes along the room sides (not in front of doorways).
core::Household GridHouse(int cols, int rows, int per_room) {
  core::Household h;
  h.name = std::to_string(cols * rows) + "r" + std::to_string(cols * rows * per_room) + "s";
  const double w = 4.0;
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    core::Box box;
    box.name = "wall_" + std::to_string(h.walls.size());
    const Eigen::Vector2d c = 0.5 * (a + b);
    box.center = {c.x(), c.y(), 1.0};
    box.half = {0.5 * (b - a).norm(), 0.05, 1.0};
    box.yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    h.walls.push_back(box);
  };
  const double W = cols * w, H = rows * w;
  wall({0, 0}, {W, 0});
  wall({0, H}, {W, H});
  wall({0, 0}, {0, H});
  wall({W, 0}, {W, H});
  for (int i = 1; i < cols; ++i)
    for (int j = 0; j < rows; ++j) {  // vertical wall x = i w, doorway at y = (j + 0.5) w
      wall({i * w, j * w}, {i * w, (j + 0.5) * w - 0.5});
      wall({i * w, (j + 0.5) * w + 0.5}, {i * w, (j + 1) * w});
    }
  for (int j = 1; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      wall({i * w, j * w}, {(i + 0.5) * w - 0.5, j * w});
      wall({(i + 0.5) * w + 0.5, j * w}, {(i + 1) * w, j * w});
    }
  // Box slots: the 4 corners, then the middles of the sides between corners and doorways.
  const Eigen::Vector2d slots[] = {{0.6, 0.6},  {3.4, 0.6},  {3.4, 3.4},  {0.6, 3.4},
                                   {1.2, 0.45}, {2.8, 3.55}, {0.45, 2.8}, {3.55, 1.2}};
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i) {
      core::Room r;
      r.name = "room_" + std::to_string(h.rooms.size());
      r.type = "room";
      r.bounds.min = {i * w, j * w};
      r.bounds.max = {(i + 1) * w, (j + 1) * w};
      for (int k = 0; k < per_room; ++k) {
        core::Surface s;
        s.name = r.name + "_box" + std::to_string(k);
        s.type = "table";
        s.room = r.name;
        const Eigen::Vector2d c = r.bounds.min + slots[k];
        s.box.name = s.name;
        s.box.center = {c.x(), c.y(), 0.35};
        s.box.half = {0.35, 0.35, 0.35};
        h.surfaces.push_back(s);
      }
      h.rooms.push_back(r);
    }
  h.object_classes = {"apple"};
  h.robot_start = {2.0, 2.0, 0.0};
  core::ValidateHousehold(h, h.name);
  return h;
}

core::ObjectBelief MidEpisodeBelief(const core::Household& h, uint64_t seed) {
  core::Rng rng(seed);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  core::ObjectBelief b;
  b.object = "apple";
  double sum = 0;
  for (size_t r = 0; r < h.rooms.size(); ++r) sum += b.room_prob.emplace_back(u(rng));
  for (auto& p : b.room_prob) p /= sum;
  b.surface_given_room.assign(h.surfaces.size(), 0.0);
  for (size_t r = 0; r < h.rooms.size(); ++r) {
    const auto ss = h.SurfacesInRoom(static_cast<int>(r));
    double s2 = 0;
    for (int s : ss) s2 += (b.surface_given_room[s] = u(rng));
    for (int s : ss) b.surface_given_room[s] /= s2;
  }
  b.surface_visibility.assign(h.surfaces.size(), 0.0);
  for (const auto& s : h.surfaces) {
    std::vector<core::Particle> ps;
    std::uniform_real_distribution<double> v(-1.0, 1.0);
    for (int i = 0; i < 64; ++i) {
      core::Particle p;
      p.position =
          s.box.ToWorld({v(rng) * s.box.half.x(), v(rng) * s.box.half.y(), s.box.half.z() + 0.04});
      p.weight = u(rng);
      ps.push_back(p);
    }
    b.particles.push_back(ps);
  }
  return b;
}

void BM_Replan(benchmark::State& state, int cols, int rows, int per_room) {
  const core::Household h = GridHouse(cols, rows, per_room);
  planner::PlannerConfig cfg;
  cfg.domain_file = std::string(COCO_SOURCE_DIR) + "/config/pddl/domain.pddl";
  cfg.stream_file = std::string(COCO_SOURCE_DIR) + "/config/pddl/stream.pddl";
  planner::Planner planner(h, cfg, core::CameraConfig{}, core::RobotConfig{}, nullptr);
  core::PlanRequest req;
  core::BeliefState belief;
  req.robot.base = h.robot_start;
  req.target_object = "apple";
  req.goal_surface = h.surfaces.back().name;
  belief.objects.push_back(MidEpisodeBelief(h, 3));
  req.time_budget_s = 10.0;
  if (getenv("PLANNER_DEBUG")) spdlog::set_level(spdlog::level::debug);
  int64_t solved = 0, calls = 0, iterations = 0, ompl = 0;
  uint64_t seed = 1;
  for (auto _ : state) {
    req.seed = seed++;
    const planner::PlanResult r = planner.Solve(req, belief);
    solved += r.status == core::PlanStatus::kSolved;
    calls += r.stream_calls;
    iterations += r.iterations;
    ompl += r.ompl_calls;
    benchmark::DoNotOptimize(r.total_cost);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["solved_frac"] = solved / n;
  state.counters["stream_calls"] = calls / n;
  state.counters["iterations"] = iterations / n;
  state.counters["ompl_calls"] = ompl / n;
}

BENCHMARK_CAPTURE(BM_Replan, 4r8s, 2, 2, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Replan, 8r32s, 4, 2, 4)->Unit(benchmark::kMillisecond);

}  // namespace
