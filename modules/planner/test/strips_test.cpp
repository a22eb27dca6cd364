// Small PDDL problems whose optimal costs were worked out by hand.
#include "coco/planner/strips.h"

#include <gtest/gtest.h>

namespace coco::planner {
namespace {

const char* kRoadsDomain = R"(
(define (domain roads)
  (:requirements :strips :action-costs)
  (:predicates (at ?x) (road ?x ?y))
  (:functions (dist ?x ?y))
  (:action move :parameters (?from ?to)
    :precondition (and (at ?from) (road ?from ?to))
    :effect (and (at ?to) (not (at ?from)) (increase (total-cost) (dist ?from ?to)))))
)";

// a-b 1, b-d 5, a-c 2, c-d 2, a-d 10, d-e 1, c-e 6 (one way each).
// Paths a->e: a-c-d-e = 5, a-b-d-e = 7, a-c-e = 8, a-d-e = 11: optimum 5.
const char* kRoadsProblem = R"(
(define (problem r1) (:domain roads)
  (:objects a b c d e)
  (:init (at a)
    (road a b) (= (dist a b) 1) (road b d) (= (dist b d) 5) (road a c) (= (dist a c) 2)
    (road c d) (= (dist c d) 2) (road a d) (= (dist a d) 10) (road d e) (= (dist d e) 1)
    (road c e) (= (dist c e) 6))
  (:goal (at e))
  (:metric minimize (total-cost)))
)";

// One gripper (negative precondition: not busy), two balls from ra to rb. Moves cost 1,
// pick/drop 0. Optimal: pick b1, move, drop, move back, pick b2, move, drop = 3.
// Without the one-ball limit it would be 1.
const char* kGripperDomain = R"(
(define (domain gripper)
  (:requirements :strips :typing :negative-preconditions :action-costs)
  (:types ball room)
  (:predicates (at-robby ?r - room) (at-ball ?b - ball ?r - room) (carry ?b - ball) (busy))
  (:action move :parameters (?from ?to - room)
    :precondition (at-robby ?from)
    :effect (and (at-robby ?to) (not (at-robby ?from)) (increase (total-cost) 1)))
  (:action pick :parameters (?b - ball ?r - room)
    :precondition (and (at-ball ?b ?r) (at-robby ?r) (not (busy)))
    :effect (and (carry ?b) (busy) (not (at-ball ?b ?r))))
  (:action drop :parameters (?b - ball ?r - room)
    :precondition (and (carry ?b) (at-robby ?r))
    :effect (and (at-ball ?b ?r) (not (carry ?b)) (not (busy)))))
)";
const char* kGripperProblem = R"(
(define (problem g1) (:domain gripper)
  (:objects b1 b2 - ball ra rb - room)
  (:init (at-robby ra) (at-ball b1 ra) (at-ball b2 ra))
  (:goal (and (at-ball b1 rb) (at-ball b2 rb))))
)";

TEST(Strips, RoadsOptimalCostWithEveryAdmissibleSetting) {
  const Domain d = ParseDomain(kRoadsDomain, "roads.pddl");
  const Problem p = ParseProblem(kRoadsProblem, "r1.pddl", d);
  for (Heuristic h : {Heuristic::kBlind, Heuristic::kHMax}) {
    SearchOptions o;
    o.heuristic = h;
    const ClassicalResult r = SolveClassical(d, p, o);
    ASSERT_EQ(r.search.status, SearchStatus::kSolved) << ToString(h);
    EXPECT_DOUBLE_EQ(r.search.cost, 5.0) << ToString(h);
    EXPECT_EQ(r.plan, (std::vector<std::string>{"(move a c)", "(move c d)", "(move d e)"}));
  }
  // Only roads in :init are grounded: 7 move actions.
  const ClassicalResult r = SolveClassical(d, p, SearchOptions{});
  EXPECT_EQ(r.task.actions.size(), 7u);
  EXPECT_DOUBLE_EQ(r.search.cost, 5.0);
  // Single goal: h_max = h_add = h_FF = shortest relaxed distance = 5.
  for (Heuristic h : {Heuristic::kHMax, Heuristic::kHAdd, Heuristic::kHff})
    EXPECT_DOUBLE_EQ(EvaluateHeuristic(r.task, h, r.task.init), 5.0) << ToString(h);
}

TEST(Strips, GripperNegativePreconditionsAndTyping) {
  const Domain d = ParseDomain(kGripperDomain, "gripper.pddl");
  const Problem p = ParseProblem(kGripperProblem, "g1.pddl", d);
  SearchOptions o;
  o.heuristic = Heuristic::kHMax;
  const ClassicalResult r = SolveClassical(d, p, o);
  ASSERT_EQ(r.search.status, SearchStatus::kSolved);
  EXPECT_DOUBLE_EQ(r.search.cost, 3.0);
  EXPECT_EQ(r.plan.size(), 7u);
  // Typing: move is grounded over rooms only (2 x 2), pick/drop over ball x room (4 each).
  EXPECT_EQ(r.task.actions.size(), 12u);
  // Hand-computed heuristics of the initial state: each ball needs move(1)+pick(0)+drop(0)
  // in the relaxation; h_add sums the two (2), h_max takes one (1), the relaxed plan shares
  // the single move (1).
  EXPECT_DOUBLE_EQ(EvaluateHeuristic(r.task, Heuristic::kHAdd, r.task.init), 2.0);
  EXPECT_DOUBLE_EQ(EvaluateHeuristic(r.task, Heuristic::kHMax, r.task.init), 1.0);
  EXPECT_DOUBLE_EQ(EvaluateHeuristic(r.task, Heuristic::kHff, r.task.init), 1.0);
  // FF-guided weighted A* is not optimal in general; here it still finds cost 3.
  SearchOptions ff;
  ff.weight = 2.0;
  EXPECT_DOUBLE_EQ(SolveClassical(d, p, ff).search.cost, 3.0);
}

TEST(Strips, UnreachableGoalIsNoPlan) {
  const Domain d = ParseDomain(kRoadsDomain, "roads.pddl");
  const Problem p = ParseProblem(R"(
(define (problem r2) (:domain roads) (:objects a b e)
  (:init (at a) (road a b) (= (dist a b) 1) (road b a) (= (dist b a) 1))
  (:goal (at e))))",
                                 "r2.pddl", d);
  const ClassicalResult r = SolveClassical(d, p, SearchOptions{});
  EXPECT_EQ(r.search.status, SearchStatus::kNoPlan);
  EXPECT_TRUE(r.task.goal_unreachable);
}

TEST(Strips, ActionWithoutCostValueIsNotGrounded) {
  // (dist b c) is undefined, which makes (move b c) inapplicable: a-b-c (cost 1 + ?) is not
  // available and the only plan is the direct road of cost 9.
  const Domain d = ParseDomain(kRoadsDomain, "roads.pddl");
  const Problem p = ParseProblem(R"(
(define (problem r3) (:domain roads) (:objects a b c)
  (:init (at a) (road a b) (= (dist a b) 1) (road b c) (road a c) (= (dist a c) 9))
  (:goal (at c))))",
                                 "r3.pddl", d);
  const ClassicalResult r = SolveClassical(d, p, SearchOptions{});
  ASSERT_EQ(r.search.status, SearchStatus::kSolved);
  EXPECT_DOUBLE_EQ(r.search.cost, 9.0);
  EXPECT_EQ(r.plan, std::vector<std::string>{"(move a c)"});
}

}  // namespace
}  // namespace coco::planner
