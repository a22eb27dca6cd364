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
)", "t.yaml");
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
  EXPECT_NE(out.str().find("belief apple (seq 3): table/kitchen 0.600"), std::string::npos) << out.str();
}

}  // namespace
}  // namespace coco::executor
