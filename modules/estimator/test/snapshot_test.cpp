// Restart: snapshot -> restore reproduces the belief exactly (every particle, the RNG, seq,
// the applied command ids), through a file written with core::WriteFileAtomic.
#include <gtest/gtest.h>

#include <cstdio>

#include "coco/core/util.h"
#include "coco/estimator/estimator.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

core::Observation Look(const core::Household& h, const core::CameraConfig& cam, int s, int64_t id) {
  const auto& box = h.surfaces[s].box;
  const core::Pose2 base{box.center.x() - 1.2, box.center.y() - 0.2, 0.1};
  double pan, tilt;
  core::AimHead(cam, base, 1.1, box.center + Eigen::Vector3d(0, 0, box.half.z()), &pan, &tilt);
  core::Observation o;
  o.command_id = id;
  o.camera = core::CameraFromRobot(cam, base, pan, tilt, 1.1);
  o.looked_at_surface = h.surfaces[s].name;
  return o;
}

void ExpectSameBelief(const core::BeliefState& a, const core::BeliefState& b) {
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.last_command_id, b.last_command_id);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const auto &x = a.objects[i], &y = b.objects[i];
    EXPECT_EQ(x.room_prob, y.room_prob);
    EXPECT_EQ(x.surface_given_room, y.surface_given_room);
    EXPECT_EQ(x.surface_visibility, y.surface_visibility);
    EXPECT_EQ(x.found, y.found);
    ASSERT_EQ(x.particles.size(), y.particles.size());
    for (size_t s = 0; s < x.particles.size(); ++s) {
      ASSERT_EQ(x.particles[s].size(), y.particles[s].size());
      for (size_t p = 0; p < x.particles[s].size(); ++p) {
        EXPECT_EQ(x.particles[s][p].position, y.particles[s][p].position);
        EXPECT_EQ(x.particles[s][p].weight, y.particles[s][p].weight);
      }
    }
  }
}

TEST(Snapshot, RestoreReproducesTheBeliefAndTheFuture) {
  const auto h = test::TwoRoomHouse();
  core::CameraConfig cam;
  EstimatorConfig cfg;
  cfg.method = "mcqa_comodel";
  SemanticInputs in;
  in.room_prior["apple"] = {0.3, 0.7};
  in.surface_prior["apple"] = {0.2, 0.2, 0.6};
  in.room_prior["screwdriver"] = {0.5, 0.5};
  in.surface_prior["screwdriver"] = {0.3, 0.3, 0.4};
  in.similarity[{"apple", "banana"}] = 0.85;
  in.similarity[{"screwdriver", "banana"}] = 0.3;
  in.toggle["banana"] = 0.1;

  test::AnalyticVisibility vis_a(h, cam);
  Estimator a(h, cfg, cam, &vis_a, 77);
  a.Initialize({"apple", "screwdriver"}, in);
  auto o1 = Look(h, cam, 0, 1);
  core::Detection banana;
  banana.object_class = "banana";
  banana.surface = "coffee_table";
  banana.position = {2.1, 2.0, 0.74};
  o1.detections.push_back(banana);
  a.Update(o1);
  a.Update(Look(h, cam, 2, 2));

  const std::string path = std::string(COCO_BINARY_DIR) + "/estimator_snapshot_test.snapshot";
  core::WriteFileAtomic(path, a.Snapshot());

  // "Restart": a new estimator (other seed, never initialised) restores from the file.
  test::AnalyticVisibility vis_b(h, cam);
  Estimator b(h, cfg, cam, &vis_b, 1);
  std::string bytes;
  ASSERT_TRUE(core::ReadFile(path, &bytes));
  b.Restore(bytes);
  EXPECT_EQ(b.seq(), 2);
  EXPECT_EQ(b.task_objects(), a.task_objects());
  ExpectSameBelief(a.Export(0), b.Export(0));
  EXPECT_EQ(b.Snapshot(), a.Snapshot());
  // The detected banana is an occluder again after the restart.
  EXPECT_EQ(vis_b.num_dynamic(), 1u);

  // Already-applied observations stay applied once; new ones evolve identically (RNG state).
  EXPECT_EQ(b.Update(o1).status, UpdateStatus::kDuplicate);
  const auto o3 = Look(h, cam, 1, 3);
  a.Update(o3);
  b.Update(o3);
  ExpectSameBelief(a.Export(0), b.Export(0));
  EXPECT_EQ(b.Snapshot(), a.Snapshot());
  std::remove(path.c_str());
}

TEST(Snapshot, RejectsAnotherHouseholdOrGarbage) {
  const auto h = test::TwoRoomHouse();
  core::CameraConfig cam;
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "baseline";
  Estimator a(h, cfg, cam, &vis, 1);
  a.Initialize({"apple"}, {});
  const std::string snap = a.Snapshot();

  auto other = h;
  other.surfaces[2].name = "counter";
  Estimator b(other, cfg, cam, &vis, 1);
  EXPECT_THROW(b.Restore(snap), std::invalid_argument);
  EXPECT_THROW(b.Restore("not a snapshot"), std::invalid_argument);
  EXPECT_THROW(b.Restore(snap.substr(0, snap.size() / 2)), std::invalid_argument);
  cfg.method = "comodel";
  Estimator c(h, cfg, cam, &vis, 1);
  EXPECT_THROW(c.Restore(snap), std::invalid_argument);
  EXPECT_FALSE(c.initialized());
}

}  // namespace
}  // namespace coco::estimator
