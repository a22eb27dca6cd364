// RequiredQueries / StoreAnswer / Missing: what the estimator asks the gateway for.
#include <gtest/gtest.h>

#include <algorithm>

#include "coco/estimator/estimator.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

int Count(const std::vector<LlmQuery>& qs, QueryKind k) {
  return static_cast<int>(
      std::count_if(qs.begin(), qs.end(), [&](const LlmQuery& q) { return q.kind == k; }));
}

TEST(SurfaceOption, SaysWhatTheSurfaceIsNotItsName) {
  // Generated households name surfaces <room>_<type>: the option must be the type, or every
  // option of a room would start with the room's word (the cloze prior scores first tokens).
  core::Household h = test::TwoRoomHouse();
  h.surfaces[0].name = "living_room_coffee_table";
  h.surfaces[0].type = "coffee_table";
  EXPECT_EQ(SurfaceOption(h, 0), "coffee table in living room");
  // Two surfaces of one type in a room: their names tell them apart.
  h.surfaces[1].name = "living_room_coffee_table_2";
  h.surfaces[1].type = "coffee_table";
  EXPECT_EQ(SurfaceOption(h, 0), "living room coffee table in living room");
  EXPECT_EQ(SurfaceOption(h, 1), "living room coffee table 2 in living room");
  h.surfaces[1].type = "";  // no type: the name
  EXPECT_EQ(SurfaceOption(h, 1), "living room coffee table 2 in living room");
  EXPECT_EQ(SurfaceOption(h, 0), "coffee table in living room");
}

TEST(RequiredQueries, PerMethod) {
  const auto h = test::TwoRoomHouse();  // 5 classes, one of them the task object "apple"
  EXPECT_TRUE(RequiredQueries(h, {"apple"}, ParseMethod("baseline")).empty());
  EXPECT_TRUE(RequiredQueries(h, {"apple"}, ParseMethod("oracle")).empty());
  EXPECT_TRUE(RequiredQueries(h, {"apple"}, ParseMethod("lgbu")).empty());
  const auto mcqa = RequiredQueries(h, {"apple"}, ParseMethod("mcqa"));
  ASSERT_EQ(mcqa.size(), 2u);
  EXPECT_EQ(mcqa[0].kind, QueryKind::kPriorRoom);
  EXPECT_EQ(mcqa[0].options, (std::vector<std::string>{"living room", "kitchen"}));
  EXPECT_EQ(mcqa[1].kind, QueryKind::kPriorSurface);
  EXPECT_EQ(mcqa[1].options,
            (std::vector<std::string>{"coffee table in living room", "bench in living room",
                                      "table in kitchen"}));
  const auto co = RequiredQueries(h, {"apple"}, ParseMethod("mcqa_comodel"), {"remote"});
  EXPECT_EQ(Count(co, QueryKind::kPriorRoom), 1);
  EXPECT_EQ(Count(co, QueryKind::kSimilarity), 5);  // 4 other classes + "remote"
  EXPECT_EQ(Count(co, QueryKind::kToggle), 5);
  for (const auto& q : co)
    if (q.kind == QueryKind::kSimilarity) {
      EXPECT_EQ(q.object, "apple");
      EXPECT_NE(q.other_object, "apple");
    }
  // Two task objects: each is a co-detection for the other.
  const auto two = RequiredQueries(h, {"apple", "banana"}, ParseMethod("comodel"));
  EXPECT_EQ(Count(two, QueryKind::kSimilarity), 8);
  EXPECT_EQ(Count(two, QueryKind::kToggle), 5);
}

TEST(StoreAnswer, FillsInputsAndMissingShrinks) {
  const auto h = test::TwoRoomHouse();
  const auto req = RequiredQueries(h, {"apple"}, ParseMethod("mcqa_comodel"));
  SemanticInputs in;
  EXPECT_EQ(Missing(req, in).size(), req.size());
  for (const auto& q : req) {
    LlmAnswer a;
    if (q.kind == QueryKind::kPriorRoom) {
      a.options = {"kitchen", "living room"};  // another order: matched by text
      a.distribution = {0.8, 0.2};
    } else if (q.kind == QueryKind::kPriorSurface) {
      a.distribution = {0.1, 0.1, 0.8};
    } else if (q.kind == QueryKind::kSimilarity) {
      a.value = q.other_object == "banana" ? 0.83 : 0.2;
    } else {
      a.value = 0.1;
    }
    StoreAnswer(q, a, &in);
  }
  EXPECT_TRUE(Missing(req, in).empty());
  EXPECT_EQ(in.room_prior.at("apple"), (std::vector<double>{0.2, 0.8}));
  EXPECT_DOUBLE_EQ(*in.Similarity("banana", "apple"), 0.83);
  EXPECT_FALSE(in.Spread("banana", 0.5));
  // The assembled inputs initialise an estimator.
  core::CameraConfig cam;
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "mcqa_comodel";
  Estimator est(h, cfg, cam, &vis, 1);
  est.Initialize({"apple"}, in);
  EXPECT_NEAR(est.Export().objects[0].room_prob[1], 0.8, 1e-12);
}

TEST(StoreAnswer, RejectsMismatchedAnswers) {
  const auto h = test::TwoRoomHouse();
  const auto req = RequiredQueries(h, {"apple"}, ParseMethod("mcqa"));
  SemanticInputs in;
  LlmAnswer a;
  a.distribution = {1.0};
  EXPECT_THROW(StoreAnswer(req[0], a, &in), std::invalid_argument);
  a.options = {"garage", "kitchen"};
  a.distribution = {0.5, 0.5};
  EXPECT_THROW(StoreAnswer(req[0], a, &in), std::invalid_argument);
  LlmQuery sim{QueryKind::kSimilarity, "apple", "banana", {}, ""};
  LlmAnswer s;
  s.value = 3.0;
  EXPECT_THROW(StoreAnswer(sim, s, &in), std::invalid_argument);
  EXPECT_TRUE(in.room_prior.empty());
}

TEST(Initialize, MissingPriorsAreNamed) {
  const auto h = test::TwoRoomHouse();
  core::CameraConfig cam;
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "oracle";
  Estimator est(h, cfg, cam, &vis, 1);
  try {
    est.Initialize({"apple"}, {});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'apple'"), std::string::npos);
  }
  SemanticInputs in;  // the true location: table in the kitchen
  in.room_prior["apple"] = {0, 1};
  in.surface_prior["apple"] = {0, 0, 1};
  est.Initialize({"apple"}, in);
  const auto b = est.Export().objects[0];
  EXPECT_EQ(b.room_prob[1], 1.0);
  EXPECT_EQ(b.SurfaceJoint(h, 2), 1.0);
}

}  // namespace
}  // namespace coco::estimator
