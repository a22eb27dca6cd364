#include "coco/executor/episode.h"
#include "recording_port.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "coco/core/config.h"

namespace coco::executor {
namespace {

using test::RecordingPort;

core::Action Move(double x) {
  core::Action a;
  a.kind = core::ActionKind::kMoveBase;
  a.path = {{0, 0, 0}, {x, 0, 0}};
  a.cost = 1 + x;
  return a;
}

core::Action Detect(const std::string& surface, double bel) {
  core::Action a;
  a.kind = core::ActionKind::kDetect;
  a.object = "apple";
  a.surface = surface;
  a.room = "kitchen";
  // c_a = 4 as in the benchmark: the reported belief must be `bel`, not 1 / cost (which
  // reported bel / c_a until the plan carried the belief).
  a.cost = core::DetectCost(bel, 4.0, 1000.0);
  a.belief = bel;
  return a;
}

core::Action Simple(core::ActionKind k) {
  core::Action a;
  a.kind = k;
  a.object = "apple";
  return a;
}

core::Plan Solved(int64_t id, std::vector<core::Action> actions, double t = 0.5) {
  core::Plan p;
  p.request_id = id;
  p.status = core::PlanStatus::kSolved;
  p.actions = std::move(actions);
  p.planning_time_s = t;
  return p;
}

core::ActionResult Ok(double d) { return {core::ActionOutcome::kSucceeded, "", d}; }

core::Observation Obs(int64_t id, std::vector<std::string> classes) {
  core::Observation o;
  o.command_id = id;
  for (auto& c : classes) {
    core::Detection d;
    d.object_class = c;
    o.detections.push_back(d);
  }
  return o;
}

Task AppleTask() { return {"ep1", "apple", "coffee_table", "mcqa_comodel", 0}; }

TEST(Episode, MissThenFindThenFetch) {
  RecordingPort port;
  ExecutorConfig cfg;
  Episode ep(cfg, &port);
  ep.Start(AppleTask(), {}, 0, 0.0);
  ASSERT_EQ(port.requests.size(), 1u);
  // Plan 1: move, detect (table), then pick/move/place which must NOT be sent yet.
  ep.OnPlan(Solved(1, {Move(2), Detect("table", 0.5), Simple(core::ActionKind::kPick), Move(1),
                       Simple(core::ActionKind::kPlace)}),
            0.1);
  ASSERT_EQ(port.actions.size(), 1u);
  ep.OnActionStatus(port.actions[0].first, Ok(7.0), 1);
  ASSERT_EQ(port.actions.size(), 2u);
  EXPECT_EQ(port.actions[1].second.kind, core::ActionKind::kDetect);
  // The observation arrives before the status (as coco_sim publishes them).
  ep.OnObservation(Obs(port.actions[1].first, {"banana"}));
  ep.OnActionStatus(port.actions[1].first, Ok(2.0), 2);
  EXPECT_EQ(ep.state(), Episode::State::kWaitingBelief);
  EXPECT_EQ(port.actions.size(), 2u);  // cut after the detect
  ep.OnBelief(1, port.actions[1].first, 3);
  ASSERT_EQ(port.requests.size(), 2u);
  EXPECT_EQ(ep.report().replans, 1);
  EXPECT_EQ(port.requests[1].belief_seq, 1);
  // Plan 2: detect the table from elsewhere: found.
  ep.OnPlan(Solved(2, {Move(0.5), Detect("table", 0.8)}), 4);
  ep.OnActionStatus(port.actions[2].first, Ok(3.0), 5);
  ep.OnActionStatus(port.actions[3].first, Ok(2.0), 6);
  ep.OnObservation(Obs(port.actions[3].first, {"apple", "banana"}));  // after the status
  ep.OnBelief(2, port.actions[3].first, 7);
  EXPECT_EQ(ep.report().replans, 1);  // finding it is not a failure
  // Plan 3: fetch.
  ep.OnPlan(Solved(3, {Simple(core::ActionKind::kPick), Move(3), Simple(core::ActionKind::kPlace)}),
            8);
  ep.OnActionStatus(port.actions[4].first, Ok(8), 9);
  ep.OnActionStatus(port.actions[5].first, Ok(10), 10);
  ep.OnActionStatus(port.actions[6].first, Ok(8), 11);
  ASSERT_TRUE(ep.finished());
  const core::EpisodeReport& r = ep.report();
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.plans, 3);
  EXPECT_EQ(r.replans, 1);
  EXPECT_DOUBLE_EQ(r.planning_s, 1.5);
  EXPECT_DOUBLE_EQ(r.execution_s, 7 + 2 + 3 + 2 + 8 + 10 + 8);
  EXPECT_DOUBLE_EQ(r.base_distance, 2 + 0.5 + 3);
  ASSERT_EQ(r.detects.size(), 2u);
  EXPECT_FALSE(r.detects[0].found);
  EXPECT_EQ(r.detects[0].co_detected, std::vector<std::string>{"banana"});
  EXPECT_DOUBLE_EQ(r.detects[0].belief, 0.5);
  EXPECT_TRUE(r.detects[1].found);
  EXPECT_TRUE(port.reports.back().finished);
}

TEST(Episode, FailedActionReplansAndLimitStops) {
  RecordingPort port;
  ExecutorConfig cfg;
  Task t = AppleTask();
  t.replan_limit = 2;
  Episode ep(cfg, &port);
  ep.Start(t, {}, 0, 0.0);
  for (int i = 0; i < 3; ++i) {
    ep.OnPlan(Solved(port.requests.back().request_id, {Move(1), Detect("table", 0.5)}), i);
    ep.OnActionStatus(port.actions.back().first,
                      {core::ActionOutcome::kFailed, "path collides", 1.0}, i);
  }
  ASSERT_TRUE(ep.finished());
  EXPECT_FALSE(ep.report().success);
  EXPECT_EQ(ep.report().replans, 3);
  EXPECT_NE(ep.report().reason.find("replan limit 2"), std::string::npos);
  EXPECT_NE(ep.report().reason.find("path collides"), std::string::npos);
}

TEST(Episode, BeliefBeforeStatusStillContinues) {
  RecordingPort port;
  Episode ep(ExecutorConfig{}, &port);
  ep.Start(AppleTask(), {}, 0, 0.0);
  ep.OnPlan(Solved(1, {Detect("table", 0.5)}), 0);
  const int64_t id = port.actions[0].first;
  ep.OnObservation(Obs(id, {}));
  ep.OnBelief(4, id, 1);  // the estimator was faster than the status
  EXPECT_EQ(port.requests.size(), 1u);
  ep.OnActionStatus(id, Ok(2), 2);
  ASSERT_EQ(port.requests.size(), 2u);
  EXPECT_EQ(port.requests[1].belief_seq, 4);
  EXPECT_EQ(ep.report().replans, 1);
}

TEST(Episode, StaleAndRepeatedMessagesAreIgnored) {
  RecordingPort port;
  Episode ep(ExecutorConfig{}, &port);
  ep.Start(AppleTask(), {}, 0, 0.0);
  ep.OnPlan(Solved(99, {Move(1)}), 0);  // not our request
  EXPECT_TRUE(port.actions.empty());
  ep.OnPlan(Solved(1, {Move(1), Detect("table", 0.5)}), 0);
  ep.OnActionStatus(port.actions[0].first + 100, Ok(1), 0);  // unknown command
  EXPECT_EQ(port.actions.size(), 1u);
  ep.OnActionStatus(port.actions[0].first, {core::ActionOutcome::kRunning, "", 0}, 0);
  EXPECT_EQ(port.actions.size(), 1u);
  ep.OnActionStatus(port.actions[0].first, Ok(1), 0);
  ep.OnActionStatus(port.actions[0].first, Ok(1), 0);  // repeated status
  EXPECT_EQ(port.actions.size(), 2u);
  EXPECT_DOUBLE_EQ(ep.report().execution_s, 1.0);
}

TEST(Episode, NoPlanCountsAsReplanAndTimeoutsResend) {
  RecordingPort port;
  ExecutorConfig cfg;
  cfg.plan_timeout_s = 10;
  cfg.action_timeout_s = 10;
  Episode ep(cfg, &port);
  ep.Start(AppleTask(), {}, 0, 0.0);
  core::Plan none;
  none.request_id = 1;
  none.status = core::PlanStatus::kNoPlan;
  none.reason = "no base pose sees the table";
  ep.OnPlan(none, 1);
  EXPECT_EQ(ep.report().replans, 1);
  ASSERT_EQ(port.requests.size(), 2u);
  ep.Tick(5);  // past plan_resend_s: the same request again
  ASSERT_EQ(port.requests.size(), 3u);
  EXPECT_EQ(port.requests[2].request_id, port.requests[1].request_id);
  ep.Tick(12);
  ASSERT_EQ(port.requests.size(), 4u);  // past plan_timeout_s: re-asked, not a replan
  EXPECT_GT(port.requests[3].request_id, port.requests[2].request_id);
  EXPECT_EQ(ep.report().replans, 1);
  ep.OnPlan(Solved(port.requests.back().request_id, {Move(1)}), 13);
  ep.Tick(30);
  ASSERT_EQ(port.actions.size(), 2u);
  EXPECT_EQ(port.actions[0].first, port.actions[1].first);  // same id re-sent
}

// On a lossy link (LCM is UDP) each lost message used to cost a whole timeout (15 s for a
// plan, 10 s for a status, 20 s and a wasted look for an observation): the chaos soak's first
// tasks took minutes at 10 % loss. Now the same request / command id goes again after a short
// period, and while the belief with a look is missing the detect goes again (the robot
// replays its observation; the estimator applies a look once).
TEST(Episode, LostMessagesAreSentAgainSoon) {
  RecordingPort port;
  ExecutorConfig cfg;  // plan_resend_s 1.5, action_resend_s 1.5, belief_resend_s 2
  Episode ep(cfg, &port);
  ep.Start(AppleTask(), {}, 0, 0.0);
  ASSERT_EQ(port.requests.size(), 1u);
  ep.Tick(1.0);
  EXPECT_EQ(port.requests.size(), 1u);
  ep.Tick(2.0);
  ASSERT_EQ(port.requests.size(), 2u);
  EXPECT_EQ(port.requests[1].request_id, port.requests[0].request_id);
  EXPECT_EQ(port.requests[1].seed, port.requests[0].seed);
  core::Action look;
  look.kind = core::ActionKind::kDetect;
  look.object = "apple";
  look.surface = "table";
  ep.OnPlan(Solved(port.requests[0].request_id, {Move(1), look}), 2.5);
  ASSERT_EQ(port.actions.size(), 1u);
  const int64_t move = port.actions[0].first;
  ep.Tick(4.1);  // no status within action_resend_s: again
  ASSERT_EQ(port.actions.size(), 2u);
  EXPECT_EQ(port.actions[1].first, move);
  ep.OnActionStatus(move, {core::ActionOutcome::kRunning, "", 0}, 4.2);
  ep.Tick(8.0);  // RUNNING: the robot has it; only every action_timeout_s now
  EXPECT_EQ(port.actions.size(), 2u);
  ep.Tick(14.5);
  ASSERT_EQ(port.actions.size(), 3u);
  ep.OnActionStatus(move, Ok(1), 15);
  ASSERT_EQ(port.actions.size(), 4u);
  const int64_t detect = port.actions[3].first;
  ep.OnActionStatus(detect, Ok(1), 15.5);
  EXPECT_EQ(ep.state(), Episode::State::kWaitingBelief);
  ep.Tick(17.0);
  EXPECT_EQ(port.actions.size(), 4u);
  ep.Tick(17.6);  // no belief with the look after belief_resend_s: the detect again
  ASSERT_EQ(port.actions.size(), 5u);
  EXPECT_EQ(port.actions[4].first, detect);
  EXPECT_EQ(port.actions[4].second.kind, core::ActionKind::kDetect);
  EXPECT_EQ(ep.report().replans, 0);
  ep.OnBelief(1, detect, 18);         // the replayed look made it: plan on
  EXPECT_EQ(ep.report().replans, 1);  // not found on the table
}

TEST(ExecutorConfig, PlanTimeoutMustExceedThePlannerBudget) {
  // Asking again within the budget would make every answer stale: a config error that
  // names the key. The repository's config passes.
  auto bad = core::ConfigReader::FromString(
      "executor:\n  plan_budget_s: 5.0\n  plan_timeout_s: 5.0\n", "e.yaml");
  ExecutorConfig c;
  try {
    core::ReadSection(bad, "executor", &c);
    FAIL() << "plan_timeout_s == plan_budget_s was accepted";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("executor.plan_timeout_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must exceed plan_budget_s"), std::string::npos)
        << e.what();
  }
  auto repo = core::ConfigReader::FromFile(std::string(COCO_SOURCE_DIR) + "/config/coco.yaml");
  core::ReadSection(repo, "executor", &c);
  EXPECT_GT(c.plan_timeout_s, c.plan_budget_s);
  EXPECT_DOUBLE_EQ(c.action_timeout_s, ExecutorConfig{}.action_timeout_s);
}

TEST(Episode, RepeatedNoPlanStopsAsStuck) {
  // no_plan_limit 3: two failures replan, the third in a row ends the episode with its own
  // reason; a solved plan in between resets the streak.
  RecordingPort port;
  ExecutorConfig cfg;
  cfg.no_plan_limit = 3;
  Episode ep(cfg, &port);
  ep.Start(AppleTask(), {}, 0, 0.0);
  auto none = [&](int64_t id) {
    core::Plan p;
    p.request_id = id;
    p.status = core::PlanStatus::kNoPlan;
    p.reason = "no base pose sees the shelf";
    return p;
  };
  ep.OnPlan(none(port.requests.back().request_id), 1);
  ep.OnPlan(none(port.requests.back().request_id), 2);
  EXPECT_FALSE(ep.report().finished);
  ep.OnPlan(Solved(port.requests.back().request_id, {Move(1)}), 3);
  ep.OnActionStatus(port.actions.back().first, {core::ActionOutcome::kFailed, "blocked", 1}, 4);
  ASSERT_EQ(ep.report().replans, 3);
  ep.OnPlan(none(port.requests.back().request_id), 5);
  ep.OnPlan(none(port.requests.back().request_id), 6);
  EXPECT_FALSE(ep.report().finished);
  // The streak (2) survives a restart: one more failure after Restore stops the episode.
  RecordingPort port2;
  Episode again(cfg, &port2);
  again.Restore(ep.Snapshot());
  again.Resume({}, 0, 7);  // re-asks the planner (request id + 1)
  ASSERT_EQ(port2.requests.size(), 1u);
  again.OnPlan(none(port2.requests.back().request_id), 7);
  EXPECT_TRUE(again.report().finished);
  EXPECT_FALSE(again.report().success);
  EXPECT_EQ(again.report().replans, 6);
  EXPECT_NE(again.report().reason.find("stuck: no plan 3 times in a row"), std::string::npos)
      << again.report().reason;
  EXPECT_NE(again.report().reason.find("no base pose sees the shelf"), std::string::npos);
}

TEST(Episode, SnapshotRestoreResumesInFlightCommand) {
  RecordingPort port;
  Episode ep(ExecutorConfig{}, &port);
  ep.Start(AppleTask(), {}, 0, 0.0);
  ep.OnPlan(Solved(1, {Move(2), Detect("table", 0.25)}), 0);
  ep.OnActionStatus(port.actions[0].first, Ok(4), 1);
  const std::string snap = ep.Snapshot();

  RecordingPort port2;
  Episode back(ExecutorConfig{}, &port2);
  back.Restore(snap);
  EXPECT_EQ(back.Snapshot(), snap);
  back.Resume({}, 0, 2);
  ASSERT_EQ(port2.actions.size(), 1u);
  EXPECT_EQ(port2.actions[0].first, port.actions[1].first);
  EXPECT_EQ(port2.actions[0].second.kind, core::ActionKind::kDetect);
  back.OnActionStatus(port2.actions[0].first, Ok(2), 3);
  EXPECT_DOUBLE_EQ(back.report().execution_s, 6.0);
  EXPECT_EQ(back.state(), Episode::State::kWaitingBelief);
}

TEST(Episode, RestoredEpisodeWaitsForResume) {
  // A restarted executor restores its episode before the first robot state arrives. Until
  // Resume() it must not act on the dead process's timers (they would re-request a plan from
  // a default robot pose at the origin) nor on plans or beliefs; after Resume() it plans from
  // the robot's real pose and acts on a belief that arrived meanwhile.
  RecordingPort port;
  Episode ep(ExecutorConfig{}, &port);
  ep.Start(AppleTask(), {}, 0, 0.0);
  ep.OnPlan(Solved(1, {Detect("table", 0.5)}), 0);
  ep.OnActionStatus(port.actions[0].first, Ok(2), 1);
  ASSERT_EQ(ep.state(), Episode::State::kWaitingBelief);
  const int64_t look = port.actions[0].first;

  RecordingPort port2;
  Episode back(ExecutorConfig{}, &port2);
  back.Restore(ep.Snapshot());
  EXPECT_TRUE(back.paused());
  back.Tick(1e6);                          // far past every timeout
  back.OnPlan(Solved(1, {Move(1)}), 1e6);  // stale plan of the old request
  back.OnBelief(1, look, 1e6);             // the belief that folds in the look
  EXPECT_TRUE(port2.requests.empty());
  EXPECT_TRUE(port2.actions.empty());
  EXPECT_EQ(back.report().replans, 0);

  core::RobotState robot;
  robot.base = {3.0, 1.5, 0.25};
  back.Resume(robot, 1, 1e6);
  EXPECT_FALSE(back.paused());
  EXPECT_EQ(back.report().replans, 1);  // the look missed: one replan
  ASSERT_EQ(port2.requests.size(), 1u);
  EXPECT_DOUBLE_EQ(port2.requests[0].robot.base.x, 3.0);
  EXPECT_DOUBLE_EQ(port2.requests[0].robot.base.y, 1.5);
  EXPECT_EQ(port2.requests[0].belief_seq, 1);
}

}  // namespace
}  // namespace coco::executor
