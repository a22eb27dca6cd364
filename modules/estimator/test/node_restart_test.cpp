// Restart of the real coco_estimator process: the node runs on a udpm bus inside a private
// network namespace (unshare(CLONE_NEWNET) of this test process, inherited by the child);
// this test plays world publisher, task sender, LLM gateway and simulator. After SIGTERM and
// a restart the node must publish the same belief (restored from its snapshot), not apply an
// already-applied observation again, and keep updating.
#include <gtest/gtest.h>

#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>

#include "coco/core/util.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/llm_request_t.hpp"
#include "coco_lcm/task_t.hpp"
#include "test_support.h"

namespace coco::estimator {
namespace {

constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0";

bool EnterPrivateNetwork() {
  if (unshare(CLONE_NEWNET) != 0) return false;
  return std::system("ip link set lo up && ip route add 224.0.0.0/4 dev lo") == 0;
}

pid_t StartNode(const std::string& snapshot) {
  const std::string bin = std::string(COCO_BINARY_DIR) + "/bin/coco_estimator";
  const pid_t pid = fork();
  if (pid == 0) {
    execl(bin.c_str(), bin.c_str(), "--config", "config/coco.yaml", "--lcm-url", kUrl, "--snapshot",
          snapshot.c_str(), "--method", "comodel", static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  return pid;
}

void StopNode(pid_t pid) {
  kill(pid, SIGTERM);
  int status = 0;
  waitpid(pid, &status, 0);
}

struct Harness {
  Harness() : bus(kUrl), house(test::TwoRoomHouse()) {
    bus.Subscribe<coco_lcm::belief_t>(transport::kBelief, [this](const coco_lcm::belief_t& m) {
      last_belief = transport::DecodeBelief(m, house);
    });
    bus.Subscribe<coco_lcm::heartbeat_t>(transport::kHeartbeat,
                                         [this](const coco_lcm::heartbeat_t& m) {
                                           if (m.process == "coco_estimator") last_hb = m;
                                         });
    // The gateway: similarity 0.9 (raw cosine) for the banana, 0.3 otherwise; no class spread.
    bus.Subscribe<coco_lcm::llm_request_t>(
        transport::kLlmRequest, [this](const coco_lcm::llm_request_t& q) {
          ++requests;
          coco_lcm::llm_reply_t r;
          r.utime = core::NowUtime();
          r.request_id = q.request_id;
          r.kind = q.kind;
          r.object = q.object;
          r.other_object = q.other_object;
          r.status = coco_lcm::llm_reply_t::OK;
          r.num_options = 0;
          r.num_values = 0;
          r.value = q.kind == coco_lcm::llm_request_t::SIMILARITY
                        ? (q.other_object == "banana" ? 0.9 : 0.3)
                        : 0.0;
          bus.Publish(transport::kLlmReply, r);
        });
  }
  // Handles messages until pred() or timeout; `every` runs twice a second.
  bool Until(const std::function<bool()>& pred, double timeout_s,
             const std::function<void()>& every = {}) {
    const double t0 = core::MonotonicSeconds();
    double next = t0;
    while (core::MonotonicSeconds() - t0 < timeout_s) {
      if (every && core::MonotonicSeconds() >= next) {
        every();
        next += 0.5;
      }
      bus.Handle(20);
      if (pred()) return true;
    }
    return false;
  }
  void PublishWorld() {
    bus.Publish(transport::kWorld, transport::EncodeWorld(house, core::NowUtime()));
  }
  void PublishTask() {
    coco_lcm::task_t t;
    t.utime = core::NowUtime();
    t.episode_id = "restart-test";
    t.target_object = "apple";
    t.goal_surface = "coffee_table";
    t.replan_limit = 0;
    bus.Publish(transport::kTask, t);
  }
  void PublishObservation(int64_t id, const Eigen::Vector3d& banana) {
    core::Observation o;
    o.command_id = id;
    const core::Pose2 base{6.3, 2.5, 0.0};
    double pan, tilt;
    core::AimHead(cam, base, 1.1, {7.5, 2.5, 0.7}, &pan, &tilt);
    o.robot.base = base;
    o.robot.head_pan = pan;
    o.robot.head_tilt = tilt;
    o.camera = core::CameraFromRobot(cam, base, pan, tilt, 1.1);
    o.looked_at_surface = "table";
    core::Detection d;
    d.object_class = "banana";
    d.object_id = "banana";
    d.surface = "table";
    d.position = banana;
    o.detections.push_back(d);
    bus.Publish(transport::kObservation, transport::EncodeObservation(o, cam, core::NowUtime()));
  }
  int64_t Seq() const { return last_belief ? last_belief->seq : -1; }

  transport::Bus bus;
  core::Household house;
  core::CameraConfig cam;
  std::optional<core::BeliefState> last_belief;
  std::optional<coco_lcm::heartbeat_t> last_hb;
  int requests = 0;
};

TEST(EstimatorNode, RestartReproducesTheBelief) {
  if (!EnterPrivateNetwork()) GTEST_SKIP() << "cannot create a private network namespace";
  const std::string snapshot = std::string(COCO_BINARY_DIR) + "/estimator_node_test.snapshot";
  std::remove(snapshot.c_str());
  Harness h;
  pid_t node = StartNode(snapshot);
  ASSERT_TRUE(h.Until([&] { return h.Seq() == 0; }, 20.0,
                      [&] {
                        h.PublishWorld();
                        h.PublishTask();
                      }))
      << "no initial belief (requests answered: " << h.requests << ")";
  EXPECT_GT(h.requests, 0);  // comodel asked for similarities and toggles
  EXPECT_NEAR(h.last_belief->objects.at(0).room_prob.at(1), 0.5, 1e-12);

  h.PublishObservation(1, {7.6, 2.4, 0.74});
  ASSERT_TRUE(h.Until([&] { return h.Seq() == 1; }, 10.0));
  const core::BeliefState before = *h.last_belief;
  // The look at the table (apple missed, banana seen) moved the belief.
  EXPECT_GT(std::abs(before.objects[0].room_prob[1] - 0.5), 1e-3);
  EXPECT_EQ(before.last_command_id, 1);

  StopNode(node);
  h.last_belief.reset();
  h.last_hb.reset();
  node = StartNode(snapshot);
  // Only the world is re-published (a restarted node is not told the task again).
  ASSERT_TRUE(h.Until([&] { return h.last_belief.has_value(); }, 20.0, [&] { h.PublishWorld(); }));
  const core::BeliefState& after = *h.last_belief;
  EXPECT_EQ(after.seq, 1);
  EXPECT_EQ(after.objects[0].room_prob, before.objects[0].room_prob);
  EXPECT_EQ(after.objects[0].surface_given_room, before.objects[0].surface_given_room);
  ASSERT_EQ(after.objects[0].particles.size(), before.objects[0].particles.size());
  for (size_t s = 0; s < after.objects[0].particles.size(); ++s)
    for (size_t i = 0; i < after.objects[0].particles[s].size(); ++i)
      EXPECT_EQ(after.objects[0].particles[s][i].position,
                before.objects[0].particles[s][i].position);
  ASSERT_TRUE(h.Until([&] { return h.last_hb.has_value(); }, 5.0));
  EXPECT_NE(
      h.last_hb->detail.find("restored belief seq=1 of episode 'restart-test' from " + snapshot),
      std::string::npos)
      << h.last_hb->detail;

  // The simulator resends command 1: not applied twice. Command 2 is.
  h.PublishObservation(1, {7.6, 2.4, 0.74});
  h.PublishObservation(2, {7.4, 2.6, 0.74});
  ASSERT_TRUE(h.Until([&] { return h.Seq() == 2; }, 10.0));
  EXPECT_NE(h.last_belief->objects[0].room_prob[1], before.objects[0].room_prob[1]);

  // A detection on an unknown surface is rejected and counted.
  h.last_hb.reset();
  {
    core::Observation o;
    o.command_id = 3;
    core::Detection d;
    d.object_class = "banana";
    d.surface = "sofa";
    d.position = {1, 1, 0.5};
    o.detections.push_back(d);
    h.bus.Publish(transport::kObservation, transport::EncodeObservation(o, h.cam, 1));
  }
  ASSERT_TRUE(h.Until([&] { return h.last_hb && h.last_hb->decode_errors > 0; }, 5.0));
  EXPECT_EQ(h.Seq(), 2);
  StopNode(node);
  std::remove(snapshot.c_str());
}

}  // namespace
}  // namespace coco::estimator
