// BM_EstimatorUpdate: one Estimator::Update after a detect on an 8-room / 32-surface house,
// 5 task objects, 1,000 particles per (object, surface), co-location on (a banana is seen,
// the targets are missed). Visibility: modules/visibility's BulletVisibility when built in this
// tree, else the analytic ray caster of the estimator tests. The house is generated here
// (4 x 2 rooms of 5 m x 5 m, 4 tables of 0.7 m per room, a box on each table).
#include <benchmark/benchmark.h>

#include <memory>

#include "../test/test_support.h"
#include "bench_visibility.h"
#include "coco/estimator/estimator.h"

namespace coco::estimator {
namespace {

core::Household BenchHouse() {
  core::Household h;
  h.name = "bench_8x32";
  const char* classes[] = {"apple", "mug", "book", "remote", "towel", "banana", "plate"};
  for (const char* c : classes) h.object_classes.push_back(c);
  for (int r = 0; r < 8; ++r) {
    core::Room room;
    room.name = "room_" + std::to_string(r);
    room.type = "room";
    const double x0 = 5.0 * (r % 4), y0 = 5.0 * (r / 4);
    room.bounds.min = {x0, y0};
    room.bounds.max = {x0 + 5.0, y0 + 5.0};
    h.rooms.push_back(room);
    for (int s = 0; s < 4; ++s) {
      const double x = x0 + 1.25 + 2.5 * (s % 2), y = y0 + 1.25 + 2.5 * (s / 2);
      h.surfaces.push_back(
          test::MakeSurface(room.name + "_table_" + std::to_string(s), room.name, x, y));
      core::Box o;
      o.name = h.surfaces.back().name + "_box";
      o.center = {x + 0.1, y, 0.85};
      o.half = {0.05, 0.15, 0.15};
      h.obstacles.push_back(o);
    }
  }
  return h;
}

void RunUpdate(benchmark::State& state, const core::Household& h, const core::CameraConfig& cam,
               core::VisibilityModel& vis);

void BM_EstimatorUpdate(benchmark::State& state) {
  const core::Household h = BenchHouse();
  core::CameraConfig cam;
  std::string label;
  auto vis = MakeBenchVisibility(h, cam, &label);
  state.SetLabel(label);
  RunUpdate(state, h, cam, *vis);
}

void BM_EstimatorUpdateFrustumOnly(benchmark::State& state) {
  const core::Household h = BenchHouse();
  core::CameraConfig cam;
  core::FrustumVisibility vis(cam);
  state.SetLabel("frustum only");
  RunUpdate(state, h, cam, vis);
}

void RunUpdate(benchmark::State& state, const core::Household& h, const core::CameraConfig& cam,
               core::VisibilityModel& vis) {
  EstimatorConfig cfg;
  cfg.method = "comodel";
  cfg.num_particles = 1000;
  const std::vector<std::string> targets = {"apple", "mug", "book", "remote", "towel"};
  SemanticInputs in;
  for (const auto& t : targets) in.similarity[{t, "banana"}] = 0.8;
  Estimator initial(h, cfg, cam, &vis, 1);
  initial.Initialize(targets, in);

  const auto& box = h.surfaces[5].box;  // a table in room 1
  const core::Pose2 base{box.center.x() - 1.2, box.center.y() - 0.2, 0.15};
  double pan, tilt;
  core::AimHead(cam, base, 1.1, box.center + Eigen::Vector3d(0, 0, box.half.z()), &pan, &tilt);
  core::Observation obs;
  obs.command_id = 1;
  obs.camera = core::CameraFromRobot(cam, base, pan, tilt, 1.1);
  obs.looked_at_surface = h.surfaces[5].name;
  core::Detection banana;
  banana.object_class = "banana";
  banana.surface = h.surfaces[5].name;
  banana.position = box.center + Eigen::Vector3d(-0.2, 0.1, box.half.z() + 0.04);
  obs.detections.push_back(banana);

  for (auto _ : state) {
    state.PauseTiming();
    Estimator est = initial;  // every iteration is the same first update
    state.ResumeTiming();
    auto rep = est.Update(obs);
    benchmark::DoNotOptimize(rep.seq);
  }
}
BENCHMARK(BM_EstimatorUpdate)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_EstimatorUpdateFrustumOnly)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace coco::estimator
