// One action table (coco/core/actions.h), read by the codec, the planner's plan extraction and
// the narrator. This file is built twice (CMakeLists.txt beside it): as the product
// (action_table_test: the dummy row "wave", wire value 6, is not in the table, and all three
// reject it) and with COCO_TEST_DUMMY_ACTION (action_table_dummy_test: the same sources with
// the row added; all three accept it, and no other file had to change).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "coco/core/actions.h"
#include "coco/core/household.h"
#include "coco/executor/narrator.h"
#include "coco/planner/pddl.h"
#include "coco/transport/codec.h"
#include "plan_actions.h"

namespace coco {
namespace {

#ifdef COCO_TEST_DUMMY_ACTION
constexpr bool kInTable = true;
#else
constexpr bool kInTable = false;
#endif
constexpr int kWave = 6;

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

core::Household OneSurface() {
  core::Household h;
  core::Room r;
  r.name = "kitchen";
  h.rooms.push_back(r);
  core::Surface s;
  s.name = "table";
  s.room = "kitchen";
  h.surfaces.push_back(s);
  return h;
}

TEST(ActionTable, ADummyRowIsAcceptedOrRejectedByTheCodecThePlannerAndTheNarratorTogether) {
  EXPECT_EQ(core::FindActionByWire(kWave) != nullptr, kInTable);
  core::Action wave;
  wave.kind = static_cast<core::ActionKind>(kWave);
  wave.object = "apple";

  bool codec = true;
  try {
    const core::Action back = transport::DecodeAction(transport::EncodeAction(wave, 1, 0));
    EXPECT_EQ(static_cast<int>(back.kind), kWave);
  } catch (const transport::InvalidMessage& e) {
    codec = false;
    EXPECT_NE(std::string(e.what()).find("kind has unknown value 6"), std::string::npos)
        << e.what();
  }

  bool extraction = true;
  const planner::Payload item;
  try {
    const core::Action a = planner::StepAction(
        "wave", {0}, 0.0, [&](int) -> const planner::Payload& { return item; }, OneSurface(),
        "apple", nullptr);
    EXPECT_EQ(static_cast<int>(a.kind), kWave);
  } catch (const std::invalid_argument& e) {
    extraction = false;
    EXPECT_NE(std::string(e.what()).find("'wave' is no row"), std::string::npos) << e.what();
  }

  // The planner's domain check: the repository domain plus a PDDL action "wave".
  std::string text = Slurp(std::string(COCO_SOURCE_DIR) + "/config/pddl/domain.pddl");
  text =
      text.substr(0, text.rfind(')')) +
      "(:action wave :parameters (?o) :precondition (and (IsItem ?o)) :effect (and (Found ?o))))";
  bool domain = true;
  try {
    planner::CheckDomainActions(planner::ParseDomain(text, "domain+wave.pddl"));
  } catch (const planner::PddlError& e) {
    domain = false;
    EXPECT_NE(std::string(e.what()).find("action 'wave' is no row"), std::string::npos) << e.what();
  }

  bool narrator = true;
  try {
    EXPECT_EQ(executor::DescribeAction(wave), "wave");
  } catch (const std::invalid_argument& e) {
    narrator = false;
    EXPECT_NE(std::string(e.what()).find("not in the action table"), std::string::npos) << e.what();
  }
  EXPECT_EQ(codec, kInTable);
  EXPECT_EQ(extraction, kInTable);
  EXPECT_EQ(domain, kInTable);
  EXPECT_EQ(narrator, kInTable);
}

TEST(ActionTable, EveryRowCrossesTheWireAndIsNarrated) {
  for (const auto& spec : core::ActionTable()) {
    EXPECT_EQ(static_cast<int>(spec.kind), spec.wire) << spec.name;
    core::Action a;
    a.kind = spec.kind;
    if (spec.Has(core::kFlagMovesBase)) a.path = {{0, 0, 0}, {1, 0, 0}};
    const core::Action back = transport::DecodeAction(transport::EncodeAction(a, 1, 0));
    EXPECT_EQ(back.kind, spec.kind) << spec.name;
    EXPECT_EQ(executor::DescribeAction(a).rfind(spec.name, 0), 0u) << spec.name;
    EXPECT_EQ(core::FindActionByPddl(spec.pddl), spec.pddl[0] ? &spec : nullptr) << spec.name;
  }
}

TEST(ActionTable, TheRepositoryDomainHasEveryPlannedRow) {
  const planner::Domain d =
      planner::LoadDomain(std::string(COCO_SOURCE_DIR) + "/config/pddl/domain.pddl");
  if (kInTable) {
    EXPECT_THROW(planner::CheckDomainActions(d), planner::PddlError);  // no "wave" in it
  } else {
    EXPECT_NO_THROW(planner::CheckDomainActions(d));
  }
}

}  // namespace
}  // namespace coco
