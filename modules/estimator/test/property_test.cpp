// Property tests over random (seeded) observation sequences: the beliefs stay normalised,
// non-negative and finite; particles stay on their surface's top face.
#include <gtest/gtest.h>

#include <random>

#include "coco/estimator/estimator.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

core::Household GridHouse(int rooms, int per_room) {
  core::Household h;
  h.name = "grid";
  for (int r = 0; r < rooms; ++r) {
    core::Room room;
    room.name = "room_" + std::to_string(r);
    room.type = "room";
    room.bounds.min = {5.0 * r, 0.0};
    room.bounds.max = {5.0 * r + 5.0, 5.0};
    h.rooms.push_back(room);
    for (int s = 0; s < per_room; ++s)
      h.surfaces.push_back(test::MakeSurface(room.name + "_s" + std::to_string(s), room.name,
                                             5.0 * r + 1.0 + 1.5 * s, 1.0 + 1.5 * s));
  }
  h.object_classes = {"apple", "banana", "mug", "book", "switch"};
  return h;
}

void CheckBelief(const core::Household& h, const core::BeliefState& b) {
  for (const auto& o : b.objects) {
    double sum = 0.0;
    for (double p : o.room_prob) {
      ASSERT_TRUE(std::isfinite(p));
      ASSERT_GE(p, 0.0);
      sum += p;
    }
    ASSERT_NEAR(sum, 1.0, 1e-9) << o.object;
    for (size_t r = 0; r < h.rooms.size(); ++r) {
      double s = 0.0;
      for (int i : h.SurfacesInRoom(static_cast<int>(r))) {
        ASSERT_GE(o.surface_given_room[i], 0.0);
        ASSERT_TRUE(std::isfinite(o.surface_given_room[i]));
        s += o.surface_given_room[i];
      }
      ASSERT_NEAR(s, 1.0, 1e-9) << o.object << " room " << r;
    }
    for (size_t s = 0; s < o.surface_visibility.size(); ++s) {
      ASSERT_GE(o.surface_visibility[s], 0.0);
      ASSERT_LE(o.surface_visibility[s], 1.0 + 1e-12);
    }
  }
}

void CheckFilters(const core::Household& h, const Estimator& est) {
  for (const auto& k : est.task_objects())
    for (size_t s = 0; s < h.surfaces.size(); ++s) {
      const auto& f = est.filter(k, static_cast<int>(s));
      double sum = 0.0;
      for (double w : f.weights()) {
        ASSERT_GE(w, 0.0);
        sum += w;
      }
      ASSERT_NEAR(sum, 1.0, 1e-9);
      for (const auto& p : f.positions()) {
        ASSERT_TRUE(h.surfaces[s].box.FootprintContains(p.head<2>(), 1e-9));
        ASSERT_GE(p.z(), h.surfaces[s].box.TopZ() - 1e-9);
      }
    }
}

class RandomSequences : public ::testing::TestWithParam<std::string> {};

TEST_P(RandomSequences, BeliefsStayNormalisedAndNonNegative) {
  const std::string method = GetParam();
  for (uint64_t seed : {1u, 2u, 3u}) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const core::Household h = seed == 1 ? test::TwoRoomHouse() : GridHouse(4, 2);
    test::FractionVisibility vis(h);
    EstimatorConfig cfg;
    cfg.method = method;
    cfg.num_particles = 100;
    cfg.p_fn = seed == 3 ? 0.0 : 0.01;  // an extreme detector as well
    core::CameraConfig cam;
    cam.max_range_m = 100.0;
    Estimator est(h, cfg, cam, &vis, seed);
    SemanticInputs in;
    for (const auto& k : {"apple", "mug"}) {
      std::vector<double> rp(h.rooms.size()), sp(h.surfaces.size());
      for (double& p : rp) p = u(rng);
      for (double& p : sp) p = u(rng);
      in.room_prior[k] = rp;
      in.surface_prior[k] = sp;
      for (const auto& c : h.object_classes) in.similarity[{k, c}] = 2.0 * u(rng) - 1.0;
    }
    in.toggle["switch"] = 0.9;
    est.Initialize({"apple", "mug"}, in);
    for (int step = 0; step < 40; ++step) {
      vis.Clear();
      const int S = static_cast<int>(h.surfaces.size());
      const int look = static_cast<int>(u(rng) * S) % S;
      // Extremes (0, 1) are frequent on purpose.
      const double f = u(rng) < 0.3 ? (u(rng) < 0.5 ? 0.0 : 1.0) : u(rng);
      vis.Set(h.surfaces[look].name, f);
      core::Observation obs;
      obs.command_id = step + 1;
      obs.looked_at_surface = h.surfaces[look].name;
      const int ndet = static_cast<int>(u(rng) * 3);
      for (int d = 0; d < ndet; ++d) {
        core::Detection det;
        det.object_class = h.object_classes[static_cast<size_t>(u(rng) * 5) % 5];
        const int s = u(rng) < 0.7 ? look : static_cast<int>(u(rng) * S) % S;
        det.surface = h.surfaces[s].name;
        det.position = h.surfaces[s].box.center + Eigen::Vector3d(0.1, -0.1, 0.39);
        obs.detections.push_back(det);
      }
      const auto rep = est.Update(obs);
      ASSERT_EQ(rep.status, UpdateStatus::kApplied);
      if (est.method().lgbu)
        for (const auto& q : rep.lgbu_queries) {
          LlmAnswer a;
          for (size_t i = 0; i < q.options.size(); ++i) a.distribution.push_back(u(rng));
          est.ApplyLgbu(q, a);
        }
      CheckBelief(h, est.Export());
    }
    CheckFilters(h, est);
  }
}

INSTANTIATE_TEST_SUITE_P(AllMethods, RandomSequences,
                         ::testing::Values("baseline", "comodel", "lgbu", "mcqa", "mcqa_comodel",
                                           "mcqa_lgbu", "oracle", "human_prior"));

TEST(RandomSequences, AnalyticVisibilityKeepsBeliefsValid) {
  const core::Household h = GridHouse(3, 2);
  core::CameraConfig cam;
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "comodel";
  cfg.num_particles = 200;
  Estimator est(h, cfg, cam, &vis, 11);
  SemanticInputs in;
  in.similarity[{"apple", "banana"}] = 0.9;
  est.Initialize({"apple"}, in);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int step = 0; step < 30; ++step) {
    const int s = static_cast<int>(u(rng) * h.surfaces.size()) % h.surfaces.size();
    const auto& box = h.surfaces[s].box;
    core::Pose2 base{box.center.x() - 1.2, box.center.y() - 0.3, 0.2};
    core::Observation obs;
    obs.command_id = step + 1;
    double pan, tilt;
    core::AimHead(cam, base, 1.1, box.center + Eigen::Vector3d(0, 0, box.half.z()), &pan, &tilt);
    obs.camera = core::CameraFromRobot(cam, base, pan, tilt, 1.1);
    obs.looked_at_surface = h.surfaces[s].name;
    if (u(rng) < 0.4) {
      core::Detection d;
      d.object_class = "banana";
      d.surface = h.surfaces[s].name;
      d.position = box.center + Eigen::Vector3d(0, 0, box.half.z() + 0.04);
      obs.detections.push_back(d);
    }
    est.Update(obs);
    CheckBelief(h, est.Export());
  }
  CheckFilters(h, est);
}

}  // namespace
}  // namespace coco::estimator
