// BM_VisibilityParticles: points tested per second on an 8r32s generated house, 10,000
// particles uniform over all surface tops, camera in the first room aimed at one of its
// surfaces. Counter "ray_cast_frac" = share of points that passed the frustum test and
// needed a ray cast.
#include <benchmark/benchmark.h>

#include "coco/core/util.h"
#include "coco/generator/generator.h"
#include "coco/visibility/bullet_visibility.h"

namespace {

using namespace coco;

struct Scene {
  core::Household h;
  std::vector<Eigen::Vector3d> points;
  std::vector<core::CameraPose> poses;  // one per surface of the first room
};

const Scene& GetScene() {
  static const Scene scene = [] {
    Scene s;
    const auto model = generator::PlacementModel::Load(
        std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/housekeep_rankings.csv");
    generator::GeneratorConfig cfg;
    cfg.mode = "per_object";  // the layout is what matters here; fixed classes need no split
    s.h = generator::Generate(model, cfg, generator::LayoutSpec::Parse("8r32s"), 1);
    core::Rng rng(7);
    const size_t n = 10000;
    for (size_t i = 0; i < n; ++i) {
      const core::Box& b = s.h.surfaces[i % s.h.surfaces.size()].box;
      const double u = generator::Uniform01(rng), v = generator::Uniform01(rng);
      Eigen::Vector3d p = b.ToWorld({(2 * u - 1) * b.half.x(), (2 * v - 1) * b.half.y(), 0});
      p.z() = b.TopZ() + 0.04;
      s.points.push_back(p);
    }
    const core::CameraConfig cam;
    const core::Pose2 base = s.h.robot_start;  // centre of room 0
    for (int si : s.h.SurfacesInRoom(0)) {
      const core::Box& b = s.h.surfaces[si].box;
      const Eigen::Vector3d target(b.center.x(), b.center.y(), b.TopZ());
      core::Pose2 facing = base;
      facing.yaw = std::atan2(target.y() - base.y, target.x() - base.x);
      double pan, tilt;
      core::AimHead(cam, facing, 1.1, target, &pan, &tilt);
      s.poses.push_back(core::CameraFromRobot(cam, facing, pan, tilt, 1.1));
    }
    return s;
  }();
  return scene;
}

void BM_VisibilityParticles(benchmark::State& state) {
  const Scene& s = GetScene();
  visibility::BulletVisibility vis(s.h, core::CameraConfig{});
  std::vector<uint8_t> mask;
  int64_t tested = 0, cast = 0, visible = 0;
  size_t k = 0;
  for (auto _ : state) {
    vis.Visible(s.poses[k++ % s.poses.size()], s.points, &mask);
    benchmark::DoNotOptimize(mask.data());
    tested += vis.last_stats().tested;
    cast += vis.last_stats().in_frustum;
    visible += vis.last_stats().visible;
  }
  state.SetItemsProcessed(tested);
  state.counters["ray_cast_frac"] = static_cast<double>(cast) / static_cast<double>(tested);
  state.counters["visible_frac"] = static_cast<double>(visible) / static_cast<double>(tested);
}
BENCHMARK(BM_VisibilityParticles)->Unit(benchmark::kMillisecond);

// Rays only: every point in the frustum (camera looking at one dense surface patch).
void BM_VisibilityRaysOnly(benchmark::State& state) {
  const Scene& s = GetScene();
  visibility::BulletVisibility vis(s.h, core::CameraConfig{});
  const core::Box& b = s.h.surfaces[s.h.SurfacesInRoom(0)[0]].box;
  std::vector<Eigen::Vector3d> pts;
  core::Rng rng(3);
  for (int i = 0; i < 2000; ++i) {
    Eigen::Vector3d p = b.ToWorld({(2 * generator::Uniform01(rng) - 1) * b.half.x(),
                                   (2 * generator::Uniform01(rng) - 1) * b.half.y(), 0});
    p.z() = b.TopZ() + 0.04;
    pts.push_back(p);
  }
  const core::CameraPose pose = s.poses[0];
  std::vector<uint8_t> mask;
  int64_t cast = 0;
  for (auto _ : state) {
    vis.Visible(pose, pts, &mask);
    cast += vis.last_stats().in_frustum;
  }
  state.SetItemsProcessed(cast);
}
BENCHMARK(BM_VisibilityRaysOnly)->Unit(benchmark::kMillisecond);

}  // namespace
