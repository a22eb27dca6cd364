// The task a request searched, written as PDDL (planner.export_dir) and read back: the
// request's own plan is valid on it at the cost it was charged, the task parses with the
// planner's own parser, and a wrong plan is rejected naming its step.
#include "coco/planner/task_export.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "planner_fixture.h"

namespace coco::planner {
namespace {

using namespace testing_apartment;  // NOLINT: the fixture helpers of the planner tests

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

struct ExportDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("coco_task_export_" + std::to_string(getpid()));
  ExportDir() { std::filesystem::remove_all(path); }
  ~ExportDir() { std::filesystem::remove_all(path); }
};

TEST(TaskExport, TheRequestsPlanIsValidOnItsTaskAtTheCostCharged) {
  const ExportDir dir;
  const core::Household h = Apartment();
  PlannerConfig cfg = Config();
  cfg.export_dir = dir.path.string();
  core::CameraConfig cam;
  core::RobotConfig robot;
  Planner planner(h, cfg, cam, robot, nullptr);
  // Belief on the kitchen table: move, detect, move, pick, move, place.
  TestRequest req = Request(h, Belief(h, {0.1, 0.9}, {0.5, 0.5, 1.0}));
  req.request_id = 3;
  const PlanResult p = SolveReq(planner, req);
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  ASSERT_EQ(p.actions.size(), 6u);

  const Domain d = ParseDomain(Slurp(dir.path / "domain.pddl"), "domain.pddl");
  const Problem prob = ParseProblem(Slurp(dir.path / "req0003.problem.pddl"), "req0003", d);
  EXPECT_TRUE(prob.minimize_total_cost);
  const std::string plan = Slurp(dir.path / "req0003.plan");
  const PlanCheck c = CheckPlan(d, prob, plan, "req0003.plan");
  ASSERT_TRUE(c.valid) << c.reason << "\n" << plan;
  EXPECT_EQ(c.steps, 6);
  // Integer units: round(1000 x cost) per action, so within 0.5 unit per step of the total.
  EXPECT_NEAR(c.cost, kExportCostScale * p.total_cost, 0.5 * c.steps);
  EXPECT_NE(plan.find("; cost = " + std::to_string(static_cast<int64_t>(c.cost)) + " "),
            std::string::npos);
  const std::string meta = Slurp(dir.path / "req0003.json");
  EXPECT_NE(meta.find("\"status\": \"solved\""), std::string::npos) << meta;
  EXPECT_NE(meta.find("\"plan_cost\": " + std::to_string(static_cast<int64_t>(c.cost))),
            std::string::npos)
      << meta;

  // The exported task has only real objects, and its optimum (blind A*: admissible) is at
  // most the request's plan.
  EXPECT_EQ(Slurp(dir.path / "req0003.problem.pddl").find('#'), std::string::npos);
  SearchOptions so;
  so.heuristic = Heuristic::kBlind;
  const ClassicalResult opt = SolveClassical(d, prob, so);
  ASSERT_EQ(opt.search.status, SearchStatus::kSolved);
  EXPECT_LE(opt.search.cost, c.cost + 1e-9);
}

TEST(TaskExport, AWrongPlanIsRejectedNamingTheStep) {
  const ExportDir dir;
  const core::Household h = Apartment();
  PlannerConfig cfg = Config();
  cfg.export_dir = dir.path.string();
  core::CameraConfig cam;
  core::RobotConfig robot;
  Planner planner(h, cfg, cam, robot, nullptr);
  const PlanResult p = SolveReq(planner, Request(h, Belief(h, {0.1, 0.9}, {0.5, 0.5, 1.0})));
  ASSERT_EQ(p.status, PlanStatus::kSolved) << p.reason;
  const Domain d = ParseDomain(Slurp(dir.path / "domain.pddl"), "domain.pddl");
  const Problem prob = ParseProblem(Slurp(dir.path / "req0000.problem.pddl"), "req0000", d);
  std::istringstream in(Slurp(dir.path / "req0000.plan"));
  std::vector<std::string> steps;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] == '(') steps.push_back(line);
  ASSERT_EQ(steps.size(), 6u);

  // Without the detect the pick's precondition (atposeb item pb..) does not hold.
  std::string no_detect;
  for (size_t i = 0; i < steps.size(); ++i)
    if (i != 1) no_detect += steps[i] + "\n";
  const PlanCheck a = CheckPlan(d, prob, no_detect, "x.plan");
  EXPECT_FALSE(a.valid);
  EXPECT_NE(a.reason.find("step 3 "), std::string::npos) << a.reason;
  EXPECT_NE(a.reason.find("atposeb"), std::string::npos) << a.reason;
  // Stopping after the detect leaves the goal unmet.
  const PlanCheck b = CheckPlan(d, prob, steps[0] + "\n" + steps[1] + "\n", "x.plan");
  EXPECT_FALSE(b.valid);
  EXPECT_NE(b.reason.find("goal (at item s"), std::string::npos) << b.reason;
  EXPECT_FALSE(CheckPlan(d, prob, "(wave item)\n", "x.plan").valid);
  try {
    CheckPlan(d, prob, "; a comment\nmove_base q_start q1 t2\n", "x.plan");
    FAIL() << "a line that is not a step must throw";
  } catch (const PddlError& e) {
    EXPECT_NE(std::string(e.what()).find("x.plan:2: expected a step"), std::string::npos)
        << e.what();
  }
}

TEST(TaskExport, TheWrittenDomainParsesToTheSameSchemas) {
  const Domain d = LoadDomain(std::string(COCO_SOURCE_DIR) + "/config/pddl/domain.pddl");
  const Domain w = ParseDomain(WriteDomain(d), "written");
  EXPECT_EQ(w.predicates, d.predicates);
  EXPECT_EQ(w.functions, d.functions);
  ASSERT_EQ(w.actions.size(), d.actions.size());
  for (size_t i = 0; i < d.actions.size(); ++i) {
    EXPECT_EQ(w.actions[i].name, d.actions[i].name);
    EXPECT_EQ(w.actions[i].params.size(), d.actions[i].params.size());
    EXPECT_EQ(w.actions[i].pre.size(), d.actions[i].pre.size());
    EXPECT_EQ(w.actions[i].add.size(), d.actions[i].add.size());
    EXPECT_EQ(w.actions[i].del.size(), d.actions[i].del.size());
    EXPECT_EQ(w.actions[i].cost.size(), d.actions[i].cost.size());
  }
  EXPECT_EQ(ExportCost(1.23456), 1235);
  EXPECT_THROW(ExportCost(kInfCost), std::invalid_argument);
  EXPECT_THROW(ExportCost(-1.0), std::invalid_argument);
}

}  // namespace
}  // namespace coco::planner
