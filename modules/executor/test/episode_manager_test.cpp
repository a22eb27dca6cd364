// executor::EpisodeManager: when an episode starts, repeated tasks, fallbacks that arrive
// before the start, a new task after a finished one, persistence and resume.
#include "coco/executor/episode_manager.h"

#include <unistd.h>

#include "recording_port.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace coco::executor {
namespace {

using test::RecordingPort;

Task MakeTask(const std::string& id) { return {id, "apple", "table", "baseline", 0}; }

core::Plan PlaceOnly(int64_t request_id) {  // a plan that ends the episode when it succeeds
  core::Plan p;
  p.request_id = request_id;
  p.status = core::PlanStatus::kSolved;
  core::Action a;
  a.kind = core::ActionKind::kPlace;
  a.object = "apple";
  a.surface = "table";
  p.actions = {a};
  return p;
}

TEST(EpisodeManager, StartsOnlyWithTaskRobotStateAndATrackingBelief) {
  RecordingPort port;
  EpisodeManager m(ExecutorConfig{}, &port, "");
  m.OnTask(MakeTask("e1"), 0);
  m.OnBelief(3, 0, {"banana"}, 0);  // does not track the target
  m.OnRobotState(core::RobotState{}, 0);
  EXPECT_EQ(m.episode(), nullptr);
  EXPECT_TRUE(port.requests.empty());
  m.OnBelief(4, 0, {"apple"}, 0);
  ASSERT_NE(m.episode(), nullptr);
  ASSERT_EQ(port.requests.size(), 1u);
  EXPECT_EQ(port.requests[0].belief_seq, 4);
}

TEST(EpisodeManager, RejectsEmptyFieldsAndAcknowledgesARepeatedTask) {
  RecordingPort port;
  EpisodeManager m(ExecutorConfig{}, &port, "");
  Task bad = MakeTask("e1");
  bad.goal_surface = "";
  EXPECT_THROW(m.OnTask(bad, 0), std::invalid_argument);
  m.OnRobotState(core::RobotState{}, 0);
  m.OnBelief(1, 0, {"apple"}, 0);  // before the task: of whatever episode the estimator had
  m.OnTask(MakeTask("e1"), 0);
  EXPECT_TRUE(port.requests.empty());
  m.OnBelief(1, 0, {"apple"}, 0);  // the estimator's belief for e1
  ASSERT_EQ(port.requests.size(), 1u);
  m.OnTask(MakeTask("e1"), 1);  // repeated: the progress report, no restart
  EXPECT_EQ(port.requests.size(), 1u);
  ASSERT_FALSE(port.reports.empty());
  EXPECT_EQ(port.reports.back().episode_id, "e1");
}

TEST(EpisodeManager, FallbacksBeforeTheStartAreInTheReportOnce) {
  RecordingPort port;
  EpisodeManager m(ExecutorConfig{}, &port, "");
  m.OnTask(MakeTask("e1"), 0);
  m.OnLlmFallback("llm apple: server down");
  m.OnLlmFallback("llm apple: server down");
  m.OnRobotState(core::RobotState{}, 0);
  m.OnBelief(1, 0, {"apple"}, 0);
  ASSERT_NE(m.episode(), nullptr);
  EXPECT_EQ(m.episode()->report().fallbacks, std::vector<std::string>{"llm apple: server down"});
}

TEST(EpisodeManager, ANewTaskWaitsForTheNewEpisodesBeliefNotTheOldSeq) {
  // The estimator restarts its seq for a new episode. The second task's first plan request
  // must ask for that belief (seq 1), not for >= the first episode's last seq (9): a request
  // for seq 9 would wait out planner.belief_wait_s before every plan (found by the soak).
  RecordingPort port;
  EpisodeManager m(ExecutorConfig{}, &port, "");
  m.OnTask(MakeTask("e1"), 0);
  m.OnRobotState(core::RobotState{}, 0);
  m.OnBelief(9, 0, {"apple"}, 0);
  m.OnPlan(PlaceOnly(port.requests.back().request_id), 0);
  ASSERT_EQ(port.actions.size(), 1u);
  m.OnActionStatus(port.actions.back().first, {core::ActionOutcome::kSucceeded, "", 1.0}, 1);
  ASSERT_TRUE(m.finished());
  EXPECT_TRUE(m.episode()->report().success);

  m.OnTask(MakeTask("e2"), 2);
  EXPECT_EQ(m.episode(), nullptr);  // waits for a belief of the new episode
  m.OnBelief(1, 0, {"apple"}, 2);
  ASSERT_NE(m.episode(), nullptr);
  EXPECT_EQ(m.episode()->report().episode_id, "e2");
  EXPECT_EQ(port.requests.back().belief_seq, 1);
}

TEST(EpisodeManager, CommandIdsRunOnAcrossTasksWithoutPersistence) {
  // A robot (and the simulator's ExecuteOnce) answers a command id it has run with the old
  // result: the second task must not start again at id 1 (it did without a state path).
  RecordingPort port;
  EpisodeManager m(ExecutorConfig{}, &port, "");
  m.OnTask(MakeTask("e1"), 0);
  m.OnRobotState(core::RobotState{}, 0);
  m.OnBelief(1, 0, {"apple"}, 0);
  m.OnPlan(PlaceOnly(port.requests.back().request_id), 0);
  ASSERT_EQ(port.actions.size(), 1u);
  const int64_t first = port.actions.back().first;
  m.OnActionStatus(first, {core::ActionOutcome::kSucceeded, "", 1.0}, 1);
  m.OnTask(MakeTask("e2"), 2);
  m.OnBelief(1, 0, {"apple"}, 2);
  m.OnPlan(PlaceOnly(port.requests.back().request_id), 2);
  ASSERT_EQ(port.actions.size(), 2u);
  EXPECT_GT(port.actions.back().first, first);
}

TEST(EpisodeManager, ResumesThePersistedEpisodeAfterARestart) {
  const std::string path = ::testing::TempDir() + "/episode_manager_test.json";
  std::remove(path.c_str());
  int64_t first_command = 0;
  {
    RecordingPort port;
    EpisodeManager m(ExecutorConfig{}, &port, path);
    m.OnTask(MakeTask("e1"), 0);
    m.OnRobotState(core::RobotState{}, 0);
    m.OnBelief(2, 0, {"apple"}, 0);
    m.OnPlan(PlaceOnly(port.requests.back().request_id), 0);
    ASSERT_EQ(port.actions.size(), 1u);
    first_command = port.actions.back().first;
  }
  RecordingPort port;
  EpisodeManager back(ExecutorConfig{}, &port, path);  // a restarted executor
  ASSERT_NE(back.episode(), nullptr);
  EXPECT_TRUE(back.episode()->paused());
  back.OnRobotState(core::RobotState{}, 10);  // resumes: the in-flight command again
  ASSERT_FALSE(port.actions.empty());
  EXPECT_EQ(port.actions.back().first, first_command);
  back.OnActionStatus(first_command, {core::ActionOutcome::kSucceeded, "", 1.0}, 11);
  EXPECT_TRUE(back.finished());
  std::remove(path.c_str());
}

// A full disk: the episode state cannot be written. Nothing the episode sends may go out
// before the state that sent it is saved: a restart from the old state would send the same
// command id again for a different action, and the robot would answer it with the old
// result (the chaos soak's check "a new instance never reuses a command id"). The held
// messages go out, in order and without duplicates, once the state is saved again.
TEST(EpisodeManager, NothingGoesOutBeforeTheStateThatSentItIsSaved) {
  const std::string dir = ::testing::TempDir() + "/em_full_" + std::to_string(::getpid());
  const std::string state = dir + "/state", path = state + "/executor.json";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(state);
  RecordingPort port;
  EpisodeManager m(ExecutorConfig{}, &port, path);
  m.OnTask(MakeTask("e1"), 0);
  m.OnRobotState(core::RobotState{}, 0);
  m.OnBelief(2, 0, {"apple"}, 0);
  ASSERT_EQ(port.requests.size(), 1u);
  EXPECT_TRUE(m.durable());
  // The disk refuses writes (the state folder replaced by a file).
  std::filesystem::rename(state, state + ".away");
  {
    std::FILE* f = std::fopen(state.c_str(), "w");
    std::fclose(f);
  }
  m.OnPlan(PlaceOnly(port.requests.back().request_id), 1);
  EXPECT_TRUE(port.actions.empty()) << "a command went out that the state file does not know";
  EXPECT_FALSE(m.durable());
  EXPECT_NE(m.durability().find("not saved"), std::string::npos) << m.durability();
  for (double t = 1.2; t < 10; t += 0.2) m.Tick(t);  // re-sends while held: not piled up
  EXPECT_TRUE(port.actions.empty());
  // The disk takes writes again: the next tick saves and sends the command, once.
  std::filesystem::remove(state);
  std::filesystem::rename(state + ".away", state);
  m.Tick(10.2);
  EXPECT_TRUE(m.durable());
  ASSERT_EQ(port.actions.size(), 1u);
  const int64_t id = port.actions[0].first;
  // A restart now knows the command: it re-sends the same id, and never reuses it.
  RecordingPort port2;
  EpisodeManager back(ExecutorConfig{}, &port2, path);
  back.OnRobotState(core::RobotState{}, 11);
  ASSERT_FALSE(port2.actions.empty());
  EXPECT_EQ(port2.actions.back().first, id);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace coco::executor
