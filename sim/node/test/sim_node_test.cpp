// coco_sim's message side over memq://, with the real simulator and codecs.
#include "coco/sim_node/sim_node.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "coco/core/util.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace coco::sim_node {
namespace {
using namespace coco::sim;

struct Status {
  int64_t id;
  core::ActionOutcome outcome;
  std::string reason;
  double duration_s;
};

class SimNodeTest : public ::testing::Test {
 protected:
  SimNodeTest()
      : sim_(
            core::LoadLayout(std::string(COCO_SOURCE_DIR) + "/config/scenarios/hsr_apartment.yaml"),
            SimConfig{}, core::CameraConfig{}, core::RobotConfig{}, 1),
        bus_("memq://"),
        node_(&sim_, &bus_, core::CameraConfig{}) {
    bus_.Subscribe<coco_lcm::action_status_t>(
        transport::kActionStatus, [this](const coco_lcm::action_status_t& m) {
          const auto r = transport::DecodeActionStatus(m);
          statuses_.push_back({m.command_id, r.outcome, r.reason, r.duration_s});
        });
    bus_.Subscribe<coco_lcm::observation_t>(
        transport::kObservation, [this](const coco_lcm::observation_t& m) {
          observations_.push_back(transport::DecodeObservation(m));
        });
    bus_.Subscribe<coco_lcm::world_layout_t>(transport::kWorld,
                                             [this](const coco_lcm::world_layout_t& m) {
                                               worlds_.push_back(transport::DecodeWorld(m));
                                             });
    bus_.Subscribe<coco_lcm::robot_state_t>(transport::kRobotState,
                                            [this](const coco_lcm::robot_state_t& m) {
                                              states_.push_back(transport::DecodeRobotState(m));
                                            });
  }

  void Send(int64_t id, const core::Action& a) {
    bus_.Publish(transport::kActionCommand, transport::EncodeAction(a, id, core::NowUtime()));
    bus_.Drain();
  }

  Simulator sim_;
  transport::Bus bus_;
  SimNode node_;
  std::vector<Status> statuses_;
  std::vector<core::Observation> observations_;
  std::vector<core::Household> worlds_;
  std::vector<core::RobotState> states_;
};

TEST_F(SimNodeTest, WorldCarriesTheLayoutButNoObjects) {
  node_.PublishWorld();
  bus_.Drain();
  ASSERT_EQ(worlds_.size(), 1u);
  EXPECT_EQ(worlds_[0].surfaces.size(), 3u);
  EXPECT_TRUE(worlds_[0].objects.empty());
  EXPECT_EQ(worlds_[0].name, "hsr_apartment");
}

TEST_F(SimNodeTest, MoveThenDetectReportsRunningThenResult) {
  core::Action move;
  move.kind = core::ActionKind::kMoveBase;
  move.path = {{1.0, 1.0, 0.0}, {4.0, 1.0, 0.0}, {4.0, 2.0, 0.0}, {6.0, 2.0, 0.0}};
  Send(1, move);
  ASSERT_EQ(statuses_.size(), 2u);
  EXPECT_EQ(statuses_[0].outcome, core::ActionOutcome::kRunning);
  EXPECT_EQ(statuses_[1].outcome, core::ActionOutcome::kSucceeded) << statuses_[1].reason;
  EXPECT_NEAR(statuses_[1].duration_s, MoveBaseDuration(TimeModel{}, 0.0, move.path), 1e-9);
  ASSERT_FALSE(states_.empty());
  EXPECT_NEAR(states_.back().base.x, 6.0, 1e-9);

  core::Action detect;
  detect.kind = core::ActionKind::kDetect;
  detect.object = "apple";
  detect.surface = "table";
  detect.room = "kitchen";
  core::AimHead(core::CameraConfig{}, {6.0, 2.0, 0.0}, core::CameraConfig{}.min_height_m,
                {7.2, 2.0, 0.75}, &detect.head_pan, &detect.head_tilt);
  Send(2, detect);
  ASSERT_EQ(observations_.size(), 1u);
  EXPECT_EQ(observations_[0].command_id, 2);
  bool banana = false, apple = false;
  for (const auto& d : observations_[0].detections) {
    banana |= d.object_class == "banana";
    apple |= d.object_class == "apple";
  }
  EXPECT_TRUE(banana);
  EXPECT_FALSE(apple);  // hidden behind the boxes
  ASSERT_EQ(statuses_.size(), 4u);
  EXPECT_EQ(statuses_[2].outcome, core::ActionOutcome::kRunning);
  EXPECT_EQ(statuses_[3].outcome, core::ActionOutcome::kSucceeded);  // a miss is still a look
  EXPECT_EQ(statuses_[3].id, 2);

  // Resent (executor restart): the same answer, no RUNNING, no second execution.
  const double t = sim_.sim_time_s();
  Send(2, detect);
  ASSERT_EQ(statuses_.size(), 5u);
  EXPECT_EQ(statuses_[4].outcome, core::ActionOutcome::kSucceeded);
  EXPECT_EQ(statuses_[4].reason, statuses_[3].reason);
  EXPECT_EQ(observations_.size(), 2u);
  EXPECT_EQ(sim_.sim_time_s(), t);
}

TEST_F(SimNodeTest, NonPositiveIdIsRejected) {
  core::Action a;
  a.kind = core::ActionKind::kMoveHead;
  Send(0, a);
  ASSERT_EQ(statuses_.size(), 1u);
  EXPECT_EQ(statuses_[0].outcome, core::ActionOutcome::kRejected);
}

TEST_F(SimNodeTest, ScenarioLoadsAnotherHouseholdWithoutRestart) {
  std::vector<transport::SimScenario> answers;
  bus_.Subscribe<coco_lcm::sim_scenario_t>(transport::kSimScenarioStatus,
                                           [&](const coco_lcm::sim_scenario_t& m) {
                                             answers.push_back(transport::DecodeSimScenario(m));
                                           });
  int built = 0;
  node_.EnableScenarios([&](const core::Household& h) {
    ++built;
    return std::make_unique<Simulator>(h, SimConfig{}, core::CameraConfig{}, core::RobotConfig{},
                                       2);
  });
  core::Household other = sim_.truth();
  other.name = "other_household";
  const std::string path = ::testing::TempDir() + "/sim_node_other_household.yaml";
  core::SaveLayout(other, path);
  auto request = [&](int64_t id, const std::string& file) {
    transport::SimScenario r;
    r.request_id = id;
    r.layout_path = file;
    bus_.Publish(transport::kSimScenario, transport::EncodeSimScenario(r, core::NowUtime()));
    bus_.Drain();
  };
  request(1, path);
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_EQ(answers[0].status, transport::SimScenario::Status::kLoaded) << answers[0].reason;
  EXPECT_EQ(answers[0].layout_name, "other_household");
  ASSERT_FALSE(worlds_.empty());  // the new world went out before the answer
  EXPECT_EQ(worlds_.back().name, "other_household");
  EXPECT_EQ(node_.scenarios_loaded(), 1);
  request(1, path);  // re-sent: answered again, not reloaded
  EXPECT_EQ(answers.size(), 2u);
  EXPECT_EQ(built, 1);
  request(2, path + ".missing");  // a bad file: FAILED, household kept
  ASSERT_EQ(answers.size(), 3u);
  EXPECT_EQ(answers[2].status, transport::SimScenario::Status::kFailed);
  EXPECT_NE(answers[2].reason.find(".missing"), std::string::npos) << answers[2].reason;
  node_.PublishWorld();
  bus_.Drain();
  EXPECT_EQ(worlds_.back().name, "other_household");
}

// A restarted coco_sim must come back in the household it had loaded (the soak's chaos killed
// the simulator mid-task: it came back in the launch file's household, the estimator reset its
// belief and memory for that "new" layout and the task failed). The scenario is recorded before
// LOADED is answered; when it cannot be recorded (a full disk) there is no answer until the
// re-sent request finds it written.
TEST_F(SimNodeTest, ScenarioIsRecordedBeforeItIsAnsweredAndSurvivesARestart) {
  std::vector<transport::SimScenario> answers;
  bus_.Subscribe<coco_lcm::sim_scenario_t>(transport::kSimScenarioStatus,
                                           [&](const coco_lcm::sim_scenario_t& m) {
                                             answers.push_back(transport::DecodeSimScenario(m));
                                           });
  const std::string dir =
      ::testing::TempDir() + "/sim_node_state_" + std::to_string(core::NowUtime());
  const std::string state = dir + "/sim.json";  // dir does not exist yet: writes fail
  int built = 0;
  auto make = [&](const core::Household& h) {
    ++built;
    return std::make_unique<Simulator>(h, SimConfig{}, core::CameraConfig{}, core::RobotConfig{},
                                       2);
  };
  node_.EnableScenarios(make, state);
  core::Household other = sim_.truth();
  other.name = "recorded_household";
  const std::string path = ::testing::TempDir() + "/sim_node_recorded_household.yaml";
  core::SaveLayout(other, path);
  transport::SimScenario r;
  r.request_id = 7;
  r.layout_path = path;
  auto send = [&] {
    bus_.Publish(transport::kSimScenario, transport::EncodeSimScenario(r, core::NowUtime()));
    bus_.Drain();
  };
  send();
  EXPECT_TRUE(answers.empty()) << "LOADED answered before it was recorded";
  EXPECT_FALSE(SimNode::ReadScenarioState(state));
  std::filesystem::create_directories(dir);
  send();  // the re-send: recorded now, answered, not loaded again
  ASSERT_EQ(answers.size(), 1u);
  EXPECT_EQ(answers[0].status, transport::SimScenario::Status::kLoaded);
  EXPECT_EQ(built, 1);
  const auto restored = SimNode::ReadScenarioState(state);
  ASSERT_TRUE(restored);
  EXPECT_EQ(restored->layout_path, path);
  EXPECT_EQ(restored->layout_name, "recorded_household");
  EXPECT_EQ(restored->request_id, 7);
  // A restarted node on the same state answers the request again without loading it.
  Simulator again(core::LoadLayout(restored->layout_path), SimConfig{}, core::CameraConfig{},
                  core::RobotConfig{}, 1);
  transport::Bus bus2("memq://");
  SimNode node2(&again, &bus2, core::CameraConfig{});
  int built2 = 0;
  node2.EnableScenarios(
      [&](const core::Household& h) {
        ++built2;
        return std::make_unique<Simulator>(h, SimConfig{}, core::CameraConfig{},
                                           core::RobotConfig{}, 2);
      },
      state);
  std::vector<transport::SimScenario> answers2;
  bus2.Subscribe<coco_lcm::sim_scenario_t>(transport::kSimScenarioStatus,
                                           [&](const coco_lcm::sim_scenario_t& m) {
                                             answers2.push_back(transport::DecodeSimScenario(m));
                                           });
  bus2.Publish(transport::kSimScenario, transport::EncodeSimScenario(r, core::NowUtime()));
  bus2.Drain();
  ASSERT_EQ(answers2.size(), 1u);
  EXPECT_EQ(answers2[0].status, transport::SimScenario::Status::kLoaded);
  EXPECT_EQ(built2, 0);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace coco::sim_node
