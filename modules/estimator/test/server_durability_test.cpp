// coco_estimator's LCM side when its snapshot cannot be written (a full disk), over memq://: a
// belief goes out only once it is in the snapshot. While writes fail, the last saved belief is
// re-published (never a newer one a restart would lose), the heartbeat says why, the file
// on disk stays whole; once the disk takes writes again, the retry saves and publishes the
// newer belief. The chaos soak found the old behaviour: the periodic re-publish sent the
// unsaved belief, and the failed commit was never retried (its changes were already taken).
#include <gtest/gtest.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "coco/core/util.h"
#include "coco/estimator/session.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/task_t.hpp"
#include "lcm/estimator_server.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

core::Observation BananaOnTable(int64_t id) {
  core::Observation obs;
  obs.command_id = id;
  obs.camera.position = {6.0, 2.5, 1.1};
  core::Detection d;
  d.object_class = "banana";
  d.surface = "table";
  d.position = {7.5, 2.5, 0.74};
  obs.detections.push_back(d);
  return obs;
}

int64_t SeqIn(const std::string& path) {
  std::string bytes;
  if (!core::ReadFile(path, &bytes)) return -1;
  core::CameraConfig cam;
  EstimatorConfig cfg;
  cfg.method = "baseline";
  cfg.num_particles = 50;
  Session r(cfg, cam, 5, [cam](const core::Household& h) {
    return std::make_unique<test::AnalyticVisibility>(h, cam);
  });
  r.SetPendingSnapshot(bytes, path);
  r.SetWorld(test::TwoRoomHouse());
  return r.ready() ? r.estimator()->seq() : -1;
}

TEST(EstimatorServer, BeliefIsPublishedOnlyOnceItIsInTheSnapshot) {
  const std::string dir = ::testing::TempDir() + "/est_durable_" + std::to_string(core::NowUtime());
  const std::string state = dir + "/state", snap = state + "/estimator.snapshot";
  std::filesystem::create_directories(state);
  core::CameraConfig cam;
  EstimatorConfig cfg;
  cfg.method = "baseline";
  cfg.num_particles = 50;
  cfg.memory.enabled = false;
  Session session(cfg, cam, 5, [cam](const core::Household& h) {
    return std::make_unique<test::AnalyticVisibility>(h, cam);
  });
  transport::Bus bus("memq://");
  transport::Loop loop(&bus);
  transport::Heartbeat heartbeat(&bus, nullptr, "coco_estimator");
  EstimatorServer server(&session, cfg, snap, &bus, &loop, &heartbeat);
  std::vector<int64_t> seqs;
  std::optional<coco_lcm::heartbeat_t> hb;
  bus.Subscribe<coco_lcm::belief_t>(transport::kBelief,
                                    [&](const coco_lcm::belief_t& b) { seqs.push_back(b.seq); });
  bus.Subscribe<coco_lcm::heartbeat_t>(transport::kHeartbeat,
                                       [&](const coco_lcm::heartbeat_t& m) { hb = m; });
  const core::Household house = test::TwoRoomHouse();
  bus.Publish(transport::kWorld, transport::EncodeWorld(house, core::NowUtime()));
  coco_lcm::task_t t;
  t.utime = core::NowUtime();
  t.episode_id = "ep";
  t.target_object = "apple";
  t.goal_surface = "coffee_table";
  bus.Publish(transport::kTask, t);
  bus.Drain();
  bus.Publish(transport::kObservation,
              transport::EncodeObservation(BananaOnTable(1), cam, core::NowUtime()));
  bus.Drain();
  ASSERT_FALSE(seqs.empty());
  EXPECT_EQ(seqs.back(), 1);
  EXPECT_EQ(SeqIn(snap), 1);
  EXPECT_TRUE(server.durable());

  // The disk refuses writes: the state folder is replaced by a file.
  std::filesystem::rename(state, state + ".away");
  {
    std::FILE* f = std::fopen(state.c_str(), "w");
    std::fclose(f);
  }
  bus.Publish(transport::kObservation,
              transport::EncodeObservation(BananaOnTable(2), cam, core::NowUtime()));
  bus.Drain();
  seqs.clear();
  for (int i = 0; i < 3; ++i) server.Periodic();  // the re-publish timer
  bus.Drain();
  EXPECT_FALSE(server.durable());
  ASSERT_FALSE(seqs.empty());
  for (int64_t s : seqs) EXPECT_EQ(s, 1) << "a belief went out that the snapshot does not hold";
  heartbeat.Publish();
  bus.Drain();
  ASSERT_TRUE(hb.has_value());
  EXPECT_EQ(hb->status, "degraded");
  EXPECT_NE(hb->detail.find("snapshot not written"), std::string::npos) << hb->detail;
  EXPECT_NE(hb->detail.find("held at seq 1"), std::string::npos) << hb->detail;
  EXPECT_EQ(SeqIn(state + ".away/estimator.snapshot"), 1);  // the old file, whole

  // Writes work again: the retry saves seq 2 and publishes it.
  std::filesystem::remove(state);
  std::filesystem::rename(state + ".away", state);
  seqs.clear();
  server.Periodic();
  bus.Drain();
  EXPECT_TRUE(server.durable());
  ASSERT_FALSE(seqs.empty());
  EXPECT_EQ(seqs.back(), 2);
  EXPECT_EQ(SeqIn(snap), 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace coco::estimator
