// transport::ActionServer over memq:// with a scripted backend: what the executor sees on
// the bus, message by message, across COCO_ACTION_STATUS, COCO_OBSERVATION and
// COCO_ROBOT_STATE.
#include "coco/transport/action_server.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "coco/core/util.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::transport {
namespace {

using core::ActionKind;
using core::ActionOutcome;

// Synchronous (returns a result from Run) or asynchronous (returns nullopt; the test
// finishes the command through the server).
class FakeBackend : public ActionBackend {
 public:
  FakeBackend(Bus* bus, bool synchronous) : bus_(bus), synchronous_(synchronous) {}

  std::string Accept(int64_t id, const core::Action&) override {
    accepted.push_back(id);
    return refuse;
  }
  std::optional<ActionDone> Run(int64_t id, const core::Action& a) override {
    ran.push_back(id);
    if (!synchronous_) return std::nullopt;
    ActionDone d;
    d.result.outcome = ActionOutcome::kSucceeded;
    d.result.duration_s = 1.5;
    if (a.kind == ActionKind::kDetect) {
      d.observation = core::Observation{};
      d.observation->looked_at_surface = a.surface;
    }
    return d;
  }
  void Preempt(int64_t id, const std::string& reason) override {
    preempted.push_back(id);
    ActionDone d;
    d.result.outcome = ActionOutcome::kPreempted;
    d.result.reason = reason;
    server->Finish(id, d);
  }
  void PublishRobotState() override {
    core::RobotState s;
    s.head_pan = ++states_published;
    bus_->Publish(kRobotState, EncodeRobotState(s, core::NowUtime()));
  }

  ActionServer* server = nullptr;
  std::string refuse;  ///< what Accept answers
  std::vector<int64_t> accepted, ran, preempted;
  int states_published = 0;

 private:
  Bus* bus_;
  bool synchronous_;
};

// One entry per message, in the order they arrived, whatever the channel.
struct Msg {
  std::string channel;
  int64_t id = 0;  // command id (status, observation)
  ActionOutcome outcome = ActionOutcome::kRunning;
  std::string reason;
  double duration_s = 0.0;
  std::string surface;  // observation
};

class ActionServerTest : public ::testing::Test {
 protected:
  explicit ActionServerTest(bool synchronous) : bus_("memq://"), backend_(&bus_, synchronous) {
    server_ = std::make_unique<ActionServer>(&bus_, &backend_, core::CameraConfig{});
    backend_.server = server_.get();
    bus_.Subscribe<coco_lcm::action_status_t>(
        kActionStatus, [this](const coco_lcm::action_status_t& m) {
          const auto r = DecodeActionStatus(m);
          got_.push_back({kActionStatus, m.command_id, r.outcome, r.reason, r.duration_s, ""});
        });
    bus_.Subscribe<coco_lcm::observation_t>(kObservation, [this](const coco_lcm::observation_t& m) {
      const auto o = DecodeObservation(m);
      Msg g;
      g.channel = kObservation;
      g.id = o.command_id;
      g.surface = o.looked_at_surface;
      got_.push_back(g);
    });
    bus_.Subscribe<coco_lcm::robot_state_t>(kRobotState, [this](const coco_lcm::robot_state_t&) {
      Msg g;
      g.channel = kRobotState;
      got_.push_back(g);
    });
  }

  void Send(int64_t id, ActionKind kind = ActionKind::kMoveHead) {
    core::Action a;
    a.kind = kind;
    a.surface = "table";
    bus_.Publish(kActionCommand, EncodeAction(a, id, core::NowUtime()));
    bus_.Drain();
  }
  std::vector<Msg> Take() {
    bus_.Drain();
    std::vector<Msg> out;
    out.swap(got_);
    return out;
  }
  static std::vector<std::string> Channels(const std::vector<Msg>& ms) {
    std::vector<std::string> out;
    for (const auto& m : ms) out.push_back(m.channel);
    return out;
  }

  Bus bus_;
  FakeBackend backend_;
  std::unique_ptr<ActionServer> server_;
  std::vector<Msg> got_;
};

class SyncActionServerTest : public ActionServerTest {
 protected:
  SyncActionServerTest() : ActionServerTest(true) {}
};

class AsyncActionServerTest : public ActionServerTest {
 protected:
  AsyncActionServerTest() : ActionServerTest(false) {}
  void FinishOk(int64_t id) {
    ActionDone d;
    d.result.outcome = ActionOutcome::kSucceeded;
    d.result.duration_s = 2.0;
    server_->Finish(id, d);
  }
};

TEST_F(SyncActionServerTest, NonPositiveIdsAreRejectedWithoutRunningOrMemory) {
  Send(0);
  Send(-4);
  Send(0);
  const auto got = Take();
  ASSERT_EQ(got.size(), 3u);
  for (const auto& m : got) {
    EXPECT_EQ(m.channel, kActionStatus);
    EXPECT_EQ(m.outcome, ActionOutcome::kRejected);
  }
  EXPECT_EQ(got[0].reason, "command_id must be > 0, got 0");
  EXPECT_EQ(got[1].reason, "command_id must be > 0, got -4");
  EXPECT_TRUE(backend_.accepted.empty());
  EXPECT_TRUE(backend_.ran.empty());
  EXPECT_EQ(server_->handled(), 0);
}

// The order coco_sim has always had and the executor relies on.
TEST_F(SyncActionServerTest, NewCommandIsRunningObservationStateFinal) {
  Send(7, ActionKind::kDetect);
  const auto got = Take();
  ASSERT_EQ(Channels(got),
            (std::vector<std::string>{kActionStatus, kObservation, kRobotState, kActionStatus}));
  EXPECT_EQ(got[0].id, 7);
  EXPECT_EQ(got[0].outcome, ActionOutcome::kRunning);
  EXPECT_EQ(got[1].id, 7);  // the observation carries the command id
  EXPECT_EQ(got[1].surface, "table");
  EXPECT_EQ(got[3].id, 7);
  EXPECT_EQ(got[3].outcome, ActionOutcome::kSucceeded);
  EXPECT_DOUBLE_EQ(got[3].duration_s, 1.5);
  EXPECT_FALSE(server_->running());
  EXPECT_EQ(server_->handled(), 1);

  Send(8);  // no observation for a move_head
  EXPECT_EQ(Channels(Take()),
            (std::vector<std::string>{kActionStatus, kRobotState, kActionStatus}));
}

TEST_F(SyncActionServerTest, RepeatedIdReplaysTheStoredResultWithoutRunning) {
  Send(3, ActionKind::kDetect);
  const auto first = Take();
  Send(3, ActionKind::kDetect);
  const auto again = Take();
  ASSERT_EQ(Channels(again), (std::vector<std::string>{kObservation, kRobotState, kActionStatus}));
  EXPECT_EQ(again[0].id, 3);
  EXPECT_EQ(again[0].surface, "table");
  EXPECT_EQ(again[2].id, 3);
  EXPECT_EQ(again[2].outcome, first[3].outcome);
  EXPECT_EQ(again[2].reason, first[3].reason);
  EXPECT_DOUBLE_EQ(again[2].duration_s, first[3].duration_s);
  EXPECT_EQ(backend_.ran, (std::vector<int64_t>{3}));  // acted once
  EXPECT_EQ(backend_.states_published, 2);             // the state is current, not stored
  EXPECT_EQ(server_->handled(), 2);
}

TEST_F(SyncActionServerTest, RefusedCommandIsRejectedWithoutRunningAndTriedAgain) {
  backend_.refuse = "no robot pose yet";
  Send(5);
  auto got = Take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].outcome, ActionOutcome::kRejected);
  EXPECT_EQ(got[0].reason, "no robot pose yet");
  EXPECT_TRUE(backend_.ran.empty());
  backend_.refuse = "";
  Send(5);  // not remembered: considered again, and now it runs
  got = Take();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].outcome, ActionOutcome::kRunning);
  EXPECT_EQ(got[2].outcome, ActionOutcome::kSucceeded);
  EXPECT_EQ(backend_.accepted, (std::vector<int64_t>{5, 5}));
}

TEST_F(SyncActionServerTest, MalformedMessagesAreLoggedWithTheChannelAndDoNotStopIt) {
  const char junk[] = "not an action command";
  bus_.PublishRaw(kActionCommand, junk, sizeof(junk));
  bus_.Drain();
  EXPECT_EQ(bus_.stats().decode_errors, 1);
  EXPECT_NE(bus_.stats().last_error.find(std::string("channel ") + kActionCommand),
            std::string::npos)
      << bus_.stats().last_error;

  coco_lcm::action_command_t bad = EncodeAction(core::Action{}, 9, core::NowUtime());
  bad.kind = 99;
  bus_.Publish(kActionCommand, bad);
  bus_.Drain();
  EXPECT_EQ(bus_.stats().invalid, 1);
  EXPECT_EQ(bus_.stats().last_error,
            std::string("channel ") + kActionCommand +
                ": rejected message: field kind has unknown value 99 (not in the action table, "
                "coco/core/actions.h)");
  EXPECT_TRUE(Take().empty());  // nothing answered, nothing remembered

  Send(9);  // still serving, and 9 was never taken
  const auto got = Take();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].outcome, ActionOutcome::kRunning);
  EXPECT_EQ(got[2].outcome, ActionOutcome::kSucceeded);
}

TEST_F(SyncActionServerTest, RemembersTheLastKMaxDoneCommands) {
  const int64_t n = static_cast<int64_t>(ActionServer::kMaxDone) + 1;
  for (int64_t id = 1; id <= n; ++id) Send(id);
  Take();
  Send(2);  // still remembered: replayed
  auto got = Take();
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[1].outcome, ActionOutcome::kSucceeded);
  Send(1);  // the oldest is forgotten: runs again
  got = Take();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[0].outcome, ActionOutcome::kRunning);
  EXPECT_EQ(backend_.ran.size(), static_cast<size_t>(n) + 1);
}

TEST_F(AsyncActionServerTest, RunningUntilTheBackendFinishes) {
  Send(4);
  auto got = Take();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].outcome, ActionOutcome::kRunning);
  ASSERT_TRUE(server_->running());
  EXPECT_EQ(*server_->running(), 4);

  Send(4);  // a duplicate delivery while it runs: nothing
  EXPECT_TRUE(Take().empty());
  EXPECT_EQ(backend_.ran, (std::vector<int64_t>{4}));

  FinishOk(4);
  got = Take();
  ASSERT_EQ(Channels(got), (std::vector<std::string>{kRobotState, kActionStatus}));
  EXPECT_EQ(got[1].id, 4);
  EXPECT_EQ(got[1].outcome, ActionOutcome::kSucceeded);
  EXPECT_DOUBLE_EQ(got[1].duration_s, 2.0);
  EXPECT_FALSE(server_->running());

  Send(4);  // finished: replayed, no RUNNING
  got = Take();
  ASSERT_EQ(Channels(got), (std::vector<std::string>{kRobotState, kActionStatus}));
  EXPECT_EQ(got[1].outcome, ActionOutcome::kSucceeded);
}

TEST_F(AsyncActionServerTest, FinishWithAnObservationPublishesItFirst) {
  Send(6, ActionKind::kDetect);
  Take();
  ActionDone d;
  d.observation = core::Observation{};
  d.observation->looked_at_surface = "shelf";
  server_->Finish(6, d);
  const auto got = Take();
  ASSERT_EQ(Channels(got), (std::vector<std::string>{kObservation, kRobotState, kActionStatus}));
  EXPECT_EQ(got[0].id, 6);
  EXPECT_EQ(got[0].surface, "shelf");
}

TEST_F(AsyncActionServerTest, NewCommandPreemptsTheRunningOne) {
  Send(10);
  Take();
  Send(11);
  const auto got = Take();
  EXPECT_EQ(backend_.preempted, (std::vector<int64_t>{10}));
  ASSERT_EQ(Channels(got), (std::vector<std::string>{kRobotState, kActionStatus, kActionStatus}));
  EXPECT_EQ(got[1].id, 10);
  EXPECT_EQ(got[1].outcome, ActionOutcome::kPreempted);
  EXPECT_EQ(got[1].reason, "superseded by command 11");
  EXPECT_EQ(got[2].id, 11);
  EXPECT_EQ(got[2].outcome, ActionOutcome::kRunning);
  EXPECT_EQ(*server_->running(), 11);

  Send(10);  // the preempted one is finished: its PREEMPTED is replayed, 11 keeps running
  const auto replay = Take();
  ASSERT_EQ(replay.size(), 2u);
  EXPECT_EQ(replay[1].outcome, ActionOutcome::kPreempted);
  EXPECT_EQ(*server_->running(), 11);
}

TEST_F(AsyncActionServerTest, RefusalAfterPreemptionLeavesNothingRunning) {
  Send(20);
  Take();
  backend_.refuse = "ROS master unreachable";
  Send(21);
  const auto got = Take();
  ASSERT_EQ(got.size(), 3u);
  EXPECT_EQ(got[1].outcome, ActionOutcome::kPreempted);
  EXPECT_EQ(got[2].id, 21);
  EXPECT_EQ(got[2].outcome, ActionOutcome::kRejected);
  EXPECT_FALSE(server_->running());
}

TEST_F(AsyncActionServerTest, FinishOfACommandThatIsNotRunningThrows) {
  EXPECT_THROW(FinishOk(1), std::logic_error);
  Send(2);
  EXPECT_THROW(FinishOk(3), std::logic_error);
  EXPECT_EQ(*server_->running(), 2);
}

TEST(ActionBackend, SynchronousBackendCannotBePreempted) {
  Bus bus("memq://");
  FakeBackend sync(&bus, true);
  EXPECT_THROW(sync.ActionBackend::Preempt(1, "x"), std::logic_error);
}

}  // namespace
}  // namespace coco::transport
