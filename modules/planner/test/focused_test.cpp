// The focused stream solver on a one-dimensional toy problem with a hand-written evaluator:
// which instances it evaluates, that failed ones are remembered, and the cost it returns.
#include "coco/planner/focused.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace coco::planner {
namespace {

// Reach a goal point in one of two regions on a line, moving from x = 0.
const char* kDomain = R"(
(define (domain line)
  (:requirements :strips :action-costs)
  (:predicates (region ?r) (conf ?q) (at ?q) (in ?q ?r) (motion ?a ?t ?b) (reached))
  (:functions (len ?t))
  (:action move :parameters (?a ?b ?t)
    :precondition (and (at ?a) (motion ?a ?t ?b))
    :effect (and (at ?b) (not (at ?a)) (increase (total-cost) (len ?t))))
  (:action finish :parameters (?q ?r)
    :precondition (and (at ?q) (in ?q ?r))
    :effect (reached)))
)";
const char* kStreams = R"(
(define (stream line)
  (:stream sample-point :inputs (?r) :domain (region ?r) :outputs (?q)
    :certified (and (conf ?q) (in ?q ?r)))
  (:stream motion :inputs (?a ?b) :domain (and (conf ?a) (conf ?b)) :outputs (?t)
    :certified (motion ?a ?t ?b)))
)";

// Region "near" is centred at x = 1 but every sample fails; region "far" at x = 5 always
// gives x = 5. Optimistic point = region centre; len = |xa - xb|.
class LineEvaluator : public StreamEvaluator {
 public:
  std::map<int, double> x;                  // object -> position (points and regions)
  std::map<int, std::pair<int, int>> traj;  // trajectory -> endpoints
  std::map<std::string, int> calls;
  int near = -1, far = -1;

  void OnOptimistic(const StreamDecl& s, const std::vector<int>& in,
                    const std::vector<int>& out) override {
    if (s.name == "sample-point") x[out[0]] = x.at(in[0]);
    if (s.name == "motion") traj[out[0]] = {in[0], in[1]};
  }
  bool Evaluate(const StreamDecl& s, const std::vector<int>& in, int call, ObjectTable* objects,
                std::vector<int>* out) override {
    ++calls[s.name + (s.name == "sample-point" ? (in[0] == near ? "/near" : "/far") : "")];
    if (s.name == "sample-point" && in[0] == near) return false;
    const int id = objects->Add(s.name + std::to_string(objects->size()));
    if (s.name == "sample-point") {
      x[id] = 5.0;
    } else {
      traj[id] = {in[0], in[1]};
    }
    out->push_back(id);
    return true;
  }
  double Cost(const std::string& fn, const std::vector<int>& args) override {
    const auto& [a, b] = traj.at(args[0]);
    if (a == b) return kInfCost;
    return std::abs(x.at(a) - x.at(b));
  }
};

TEST(Focused, FailedInstancesAreRememberedAndTheRealPlanIsReturned) {
  const Domain d = ParseDomain(kDomain, "line.pddl");
  const StreamSet s = ParseStreams(kStreams, "line-streams.pddl", &d);
  ObjectTable objects;
  LineEvaluator ev;
  const int q0 = objects.Add("q0");
  ev.near = objects.Add("near");
  ev.far = objects.Add("far");
  ev.x[q0] = 0.0;
  ev.x[ev.near] = 1.0;
  ev.x[ev.far] = 5.0;
  FocusedSolver solver(d, s, &objects, &ev);
  FocusedOptions o;
  o.max_failures = 2;
  const FocusedResult r =
      solver.Solve({{"conf", {q0}}, {"at", {q0}}, {"region", {ev.near}}, {"region", {ev.far}}},
                   {{"reached", {}}}, o);
  ASSERT_EQ(r.status, SearchStatus::kSolved) << r.reason;
  // Hand-worked: the optimistic plan via "near" (cost 1) is tried first and its point
  // sampler fails; it is then retried only after the search runs out of alternatives, never
  // more than max_failures times. The plan via "far" costs |0 - 5| = 5.
  EXPECT_DOUBLE_EQ(r.cost, 5.0);
  ASSERT_EQ(r.plan.size(), 2u);
  EXPECT_EQ(d.actions[r.plan[0].schema].name, "move");
  EXPECT_EQ(d.actions[r.plan[1].schema].name, "finish");
  EXPECT_GE(ev.calls["sample-point/near"], 1);
  EXPECT_LE(ev.calls["sample-point/near"], 2);
  EXPECT_EQ(ev.calls["sample-point/far"], 1);
  EXPECT_EQ(ev.calls["motion"], 1);  // only the skeleton's motion is evaluated
  EXPECT_GE(r.stream_failures, 1);
}

TEST(Focused, OnlyFailingStreamsGiveNoPlan) {
  const Domain d = ParseDomain(kDomain, "line.pddl");
  const StreamSet s = ParseStreams(kStreams, "line-streams.pddl", &d);
  ObjectTable objects;
  LineEvaluator ev;
  const int q0 = objects.Add("q0");
  ev.near = objects.Add("near");
  ev.x[q0] = 0.0;
  ev.x[ev.near] = 1.0;
  FocusedSolver solver(d, s, &objects, &ev);
  FocusedOptions o;
  o.max_failures = 3;
  const FocusedResult r =
      solver.Solve({{"conf", {q0}}, {"at", {q0}}, {"region", {ev.near}}}, {{"reached", {}}}, o);
  EXPECT_EQ(r.status, SearchStatus::kNoPlan);
  EXPECT_EQ(ev.calls["sample-point/near"], 3);  // exhausted after max_failures, not retried
}

// Every point of "near" (x = 1) is sampled fine but cannot be driven to (a wall): each
// binding of the cheap skeleton fails downstream of the sampler, which keeps offering new
// points. "far" (x = 5) works.
class WallEvaluator : public LineEvaluator {
 public:
  bool Evaluate(const StreamDecl& s, const std::vector<int>& in, int call, ObjectTable* objects,
                std::vector<int>* out) override {
    ++calls[s.name];
    if (s.name == "motion" && x.at(in[1]) == 1.0) return false;
    const int id = objects->Add(s.name + std::to_string(objects->size()));
    if (s.name == "sample-point")
      x[id] = x.at(in[0]);
    else
      traj[id] = {in[0], in[1]};
    out->push_back(id);
    return true;
  }
};

FocusedResult SolveWall(int max_fruitless, WallEvaluator* ev) {
  static const Domain d = ParseDomain(kDomain, "line.pddl");
  static const StreamSet s = ParseStreams(kStreams, "line-streams.pddl", &d);
  ObjectTable objects;
  const int q0 = objects.Add("q0");
  const int near = objects.Add("near"), far = objects.Add("far");
  ev->x[q0] = 0.0;
  ev->x[near] = 1.0;
  ev->x[far] = 5.0;
  FocusedSolver solver(d, s, &objects, ev);
  FocusedOptions o;
  o.max_failures = 2;
  o.max_iterations = 40;
  o.max_fruitless = max_fruitless;
  return solver.Solve({{"conf", {q0}}, {"at", {q0}}, {"region", {near}}, {"region", {far}}},
                      {{"reached", {}}}, o);
}

TEST(Focused, ASamplerWhoseSamplesAllFailDownstreamIsRetired) {
  // Without a bound the solver re-binds the cost-1 skeleton to a new near point every
  // iteration and runs out of iterations (the stuck benchmark episodes of docs/results.md).
  WallEvaluator unbounded;
  const FocusedResult r0 = SolveWall(0, &unbounded);
  EXPECT_EQ(r0.status, SearchStatus::kNoPlan);
  EXPECT_NE(r0.reason.find("iteration limit"), std::string::npos) << r0.reason;
  EXPECT_GE(unbounded.calls["sample-point"], 30);
  // With max_fruitless = 3 the near sampler is given up after its third point whose motion
  // failed; the far skeleton (cost |0 - 5| = 5) is then found.
  WallEvaluator bounded;
  const FocusedResult r3 = SolveWall(3, &bounded);
  ASSERT_EQ(r3.status, SearchStatus::kSolved) << r3.reason;
  EXPECT_DOUBLE_EQ(r3.cost, 5.0);
  EXPECT_EQ(bounded.calls["sample-point"], 3 + 1);  // three near points, one far point
}

}  // namespace
}  // namespace coco::planner
