#include "coco/planner/pddl.h"

#include <gtest/gtest.h>

#include <string>

namespace coco::planner {
namespace {

std::string ErrorOf(const std::string& text, bool domain = true) {
  try {
    if (domain) {
      ParseDomain(text, "d.pddl");
    } else {
      Domain d = ParseDomain("(define (domain d) (:predicates (p ?x)))", "d.pddl");
      ParseStreams(text, "s.pddl", &d);
    }
  } catch (const PddlError& e) {
    return e.what();
  }
  return "no error";
}

TEST(Pddl, ParsesTheRepositoryDomainAndStreams) {
  const Domain d = LoadDomain(std::string(COCO_SOURCE_DIR) + "/config/pddl/domain.pddl");
  EXPECT_EQ(d.name, "coco-fetch");
  ASSERT_EQ(d.actions.size(), 4u);
  const ActionSchema& detect = d.actions[1];
  EXPECT_EQ(detect.name, "detect");
  ASSERT_EQ(detect.params.size(), 7u);
  EXPECT_EQ(detect.params[3].name, "?pb");
  ASSERT_EQ(detect.cost.size(), 1u);
  EXPECT_FALSE(detect.cost[0].is_number);
  EXPECT_EQ(detect.cost[0].function, "detectcost");
  EXPECT_EQ(detect.cost[0].args, (std::vector<std::string>{"?o", "?s", "?r", "?pb", "?bq"}));
  int negated = 0;
  for (const auto& a : detect.pre) negated += a.negated;
  EXPECT_EQ(negated, 1);
  EXPECT_EQ(detect.add.size(), 4u);
  EXPECT_EQ(d.predicates.at("vis"), 5);
  const StreamSet s = LoadStreams(std::string(COCO_SOURCE_DIR) + "/config/pddl/stream.pddl", &d);
  ASSERT_EQ(s.streams.size(), 6u);
  const StreamDecl* vis = s.Find("inverse-visibility");
  ASSERT_NE(vis, nullptr);
  EXPECT_EQ(vis->inputs.size(), 3u);
  EXPECT_EQ(vis->outputs.size(), 3u);
  EXPECT_EQ(vis->outputs[2].name, "?bq");
  EXPECT_EQ(vis->certified[0].pred, "vis");
}

TEST(Pddl, TypesNumbersAndPaperKeywords) {
  const Domain d = ParseDomain(R"(
(define (domain t)
  (:requirements :typing :action-costs)
  (:types ball room - place thing)
  (:predicates (at ?b - ball ?r - room))
  (:functions (len ?a ?b) - number)
  (:action go :param (?a - room ?b - room) :pre (at ?a ?b)
     :eff (and (not (at ?a ?b)) (increase (total-cost) 3.5))))
)",
                               "t.pddl");
  EXPECT_TRUE(d.IsSubtype("ball", "place"));
  EXPECT_FALSE(d.IsSubtype("place", "ball"));
  EXPECT_EQ(d.actions[0].params[0].type, "room");
  EXPECT_DOUBLE_EQ(d.actions[0].cost[0].value, 3.5);
  EXPECT_EQ(d.actions[0].del.size(), 1u);
  EXPECT_EQ(d.functions.at("len"), 2);
}

// Columns are 1-based and count from the start of the line.
TEST(Pddl, UndeclaredPredicate) {
  EXPECT_EQ(ErrorOf("(define (domain d)\n"
                    "  (:predicates (p ?x))\n"
                    "  (:action a :parameters (?x) :precondition (q ?x) :effect (p ?x)))"),
            "d.pddl:3:46: expected a declared predicate, got 'q'");
}

TEST(Pddl, UnclosedParenthesis) {
  EXPECT_EQ(ErrorOf("(define (domain d)\n  (:predicates (p ?x))\n"),
            "d.pddl:3:1: expected ')', got end of file");
}

TEST(Pddl, WrongArity) {
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p ?x))\n"
                    " (:action a :parameters (?x ?y) :effect (p ?x ?y)))"),
            "d.pddl:2:41: expected 1 argument(s) for 'p', got 2");
}

TEST(Pddl, UnknownVariable) {
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p ?x))\n"
                    " (:action a :parameters (?x) :effect (p ?y)))"),
            "d.pddl:2:41: expected a declared parameter, got '?y'");
}

TEST(Pddl, UnknownSection) {
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicate (p ?x)))"),
            "d.pddl:1:21: expected one of ':requirements', ':types', ':constants', "
            "':predicates', ':functions', ':action', got ':predicate'");
}

TEST(Pddl, BadCostTerm) {
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p ?x))\n"
                    " (:action a :parameters (?x) :effect (increase (cost) 1)))"),
            "d.pddl:2:48: expected '(total-cost)', got '(cost ...)'");
  EXPECT_EQ(ErrorOf("(define (domain d) (:predicates (p ?x))\n"
                    " (:action a :parameters (?x) :effect (increase (total-cost) (f ?x))))"),
            "d.pddl:2:62: expected a declared function, got 'f'");
}

TEST(Pddl, StreamErrors) {
  EXPECT_EQ(ErrorOf("(define (stream s)\n"
                    "  (:stream a :inputs (?x) :domain (p ?x) :outputs (?y)))",
                    false),
            "s.pddl:2:3: expected ':certified' in stream 'a', got none");
  EXPECT_EQ(ErrorOf("(define (stream s)\n"
                    "  (:stream a :inp (?x) :dom (p ?x) :out (?y) :cert (p ?z)))",
                    false),
            "s.pddl:2:55: expected a declared parameter, got '?z'");
  EXPECT_EQ(ErrorOf("(define (stream s) (:stream a :inputs (x) :outputs () :certified ()))", false),
            "s.pddl:1:40: expected a variable '?name', got 'x'");
}

TEST(Pddl, ProblemErrors) {
  const Domain d = ParseDomain("(define (domain d) (:predicates (p ?x)))", "d.pddl");
  try {
    ParseProblem("(define (problem q) (:domain d) (:objects a)\n (:init (p b)) (:goal (p a)))",
                 "q.pddl", d);
    FAIL();
  } catch (const PddlError& e) {
    EXPECT_STREQ(e.what(), "q.pddl:2:12: expected a declared object or constant, got 'b'");
  }
  const Problem p = ParseProblem(
      "(define (problem q) (:domain d) (:objects a b) (:init (p b)) (:goal (and (p a)))"
      " (:metric minimize (total-cost)))",
      "q.pddl", d);
  EXPECT_EQ(p.objects.size(), 2u);
  EXPECT_TRUE(p.minimize_total_cost);
  EXPECT_EQ(p.goal[0].args[0], "a");
}

}  // namespace
}  // namespace coco::planner
