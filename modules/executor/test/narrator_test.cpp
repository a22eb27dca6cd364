#include "coco/executor/narrator.h"

#include <gtest/gtest.h>

#include <sstream>

namespace coco::executor {
namespace {

TEST(Narrator, EpisodeLineHasTheDocumentedForm) {
  core::EpisodeReport r;
  r.success = true;
  r.replans = 1;
  r.detects.resize(2);
  r.planning_s = 0.123;
  r.execution_s = 85.34;
  EXPECT_EQ(Narrator::EpisodeLine(r),
            "episode: success=1 replans=1 detects=2 planning_s=0.12 execution_s=85.3");
}

TEST(Narrator, TopOfBeliefSortsByJointBelief) {
  core::ConfigReader r = core::ConfigReader::FromString(R"(name: t
rooms:
  - {name: living_room, min: [0, 0], max: [4, 4]}
  - {name: kitchen, min: [4, 0], max: [8, 4]}
surfaces:
  - {name: coffee_table, room: living_room, center: [2, 2], size: [1, 1, 0.4]}
  - {name: bench, room: living_room, center: [1, 3], size: [1, 0.4, 0.4]}
  - {name: table, room: kitchen, center: [6, 2], size: [1, 1, 0.7]}
)",
                                                        "t.yaml");
  const core::Household h = core::ParseLayout(r);
  core::ObjectBelief b;
  b.room_prob = {0.4, 0.6};
  b.surface_given_room = {0.25, 0.75, 1.0};
  EXPECT_EQ(Narrator::TopOfBelief(h, b, 2), "table/kitchen 0.600 | bench/living_room 0.300");
  std::ostringstream out;
  Narrator n("apple", "", &out);
  n.OnWorld(h);
  core::BeliefState bs;
  bs.seq = 3;
  b.object = "apple";
  bs.objects = {b};
  n.OnBelief(bs);
  EXPECT_NE(out.str().find("belief apple (seq 3): table/kitchen 0.600"), std::string::npos)
      << out.str();
}

// A detect line shows the belief the plan charged DetectCost for: with c_a = 8 and
// bel(x_r, x_s) = 0.25 the cost is 32 and the line says bel=0.250 (1 / cost would be 0.031);
// under the clip (bel 0.001, cost min(1000, 8000) = 1000) still bel=0.001.
TEST(Narrator, DetectLinePrintsTheChargedBelief) {
  core::Plan plan;
  plan.request_id = 7;
  plan.status = core::PlanStatus::kSolved;
  core::Action d;
  d.kind = core::ActionKind::kDetect;
  d.object = "apple";
  d.surface = "table";
  d.room = "kitchen";
  d.belief = 0.25;
  d.cost = 8.0 / 0.25;
  core::Action clipped = d;
  clipped.surface = "bench";
  clipped.belief = 0.001;
  clipped.cost = 1000.0;
  plan.actions = {d, clipped};
  std::ostringstream out;
  Narrator n("apple", "", &out);
  n.OnPlan(plan);
  n.OnCommand(1, d);
  const std::string text = out.str();
  EXPECT_NE(text.find("detect apple @ table (kitchen) bel=0.250 cost=32.0"), std::string::npos)
      << text;
  EXPECT_NE(text.find("detect apple @ bench (kitchen) bel=0.001 cost=1000.0"), std::string::npos)
      << text;
  EXPECT_EQ(text.find("bel=0.031"), std::string::npos) << text;
}

}  // namespace
}  // namespace coco::executor
