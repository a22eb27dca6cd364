#include "coco/housekeep/placement_model.h"
#include "coco/core/config.h"
#include "coco/housekeep/splits.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace coco::housekeep {
namespace {

const std::string kCsv =
    std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/housekeep_rankings.csv";

TEST(AnnotatorScore, PaperExampleWithFifteenSurfaces) {
  // Appendix: N = 15; correct carpet=15 ... sink=11; incorrect chest=-15 ... stove=-11.
  const auto least = IncorrectOrder::kRank1LeastLikely;
  EXPECT_EQ(AnnotatorScore(1, 15, least, 5), 15);
  EXPECT_EQ(AnnotatorScore(5, 15, least, 5), 11);
  EXPECT_EQ(AnnotatorScore(-1, 15, least, 5), -15);
  EXPECT_EQ(AnnotatorScore(-5, 15, least, 5), -11);
  EXPECT_EQ(AnnotatorScore(0, 15, least, 5), 0);
  // The other reading of the incorrect list: its last rank is the least likely.
  const auto most = IncorrectOrder::kRank1MostLikely;
  EXPECT_EQ(AnnotatorScore(-5, 15, most, 5), -15);
  EXPECT_EQ(AnnotatorScore(-1, 15, most, 5), -11);
}

// One object in a 3-receptacle room, scores worked out by hand:
//   table:  ranks 1,1,1,1,1,2,2,2,-1,0  -> 3*5 + 2*3 + (-3) + 0 = 18
//   sink:   ranks 2,2,2,2,2,1,1,1,-2,-1 -> 2*5 + 3*3 + (-2) + (-3) = 14
//   toilet: 0 x 6, -1 x 4               -> dropped (6 > 5 implausible)
const char* kSmall =
    "object,room,receptacle,a0,a1,a2,a3,a4,a5,a6,a7,a8,a9\n"
    "apple,bathroom,sink,2,2,2,2,2,1,1,1,-2,-1\n"
    "apple,bathroom,table,1,1,1,1,1,2,2,2,-1,0\n"
    "apple,bathroom,toilet,0,0,0,0,0,0,-1,-1,-1,-1\n";

TEST(PlacementModel, ScoresDropsAndNormalisesByHand) {
  const PlacementModel m = PlacementModel::Parse(kSmall, "small.csv");
  const PlacementEntry* table = m.Find("bathroom", "table", "apple");
  const PlacementEntry* sink = m.Find("bathroom", "sink", "apple");
  const PlacementEntry* toilet = m.Find("bathroom", "toilet", "apple");
  ASSERT_TRUE(table && sink && toilet);
  EXPECT_EQ(table->n, 3);
  EXPECT_DOUBLE_EQ(table->score, 18);
  EXPECT_DOUBLE_EQ(sink->score, 14);
  EXPECT_TRUE(toilet->dropped);
  EXPECT_FALSE(table->dropped);
  EXPECT_EQ(table->implausible, 1);
  // absolute: (S + 10N) / (20N) with N = 3.
  EXPECT_DOUBLE_EQ(table->weight, (18.0 + 30.0) / 60.0);
  EXPECT_DOUBLE_EQ(sink->weight, (14.0 + 30.0) / 60.0);
  EXPECT_DOUBLE_EQ(toilet->weight, 0.0);
  EXPECT_NEAR(m.PSurfaceGivenRoom("bathroom", "table", "apple"), 0.8 / (0.8 + 44.0 / 60.0), 1e-12);
  EXPECT_DOUBLE_EQ(m.PSurfaceGivenRoom("bathroom", "toilet", "apple"), 0.0);
  // room min-max: the best kept receptacle 1, the worst 0.
  const PlacementModel mm = PlacementModel::Parse(kSmall, "small.csv", Normalisation::kRoomMinMax);
  EXPECT_DOUBLE_EQ(mm.Find("bathroom", "table", "apple")->weight, 1.0);
  EXPECT_DOUBLE_EQ(mm.Find("bathroom", "sink", "apple")->weight, 0.0);
  EXPECT_DOUBLE_EQ(mm.Weight("kitchen", "table", "apple"), PlacementModel::kUnknownWeight);
}

TEST(PlacementModel, HouseholdDistribution) {
  const PlacementModel m = PlacementModel::Parse(kSmall, "small.csv");
  core::Household h;
  h.rooms.push_back({"bath", "bathroom", {{0, 0}, {4, 4}}});
  h.rooms.push_back({"lab", "laboratory", {{4, 0}, {8, 4}}});
  for (auto [name, type, room] : {std::tuple{"t", "table", "bath"},
                                  {"s", "sink", "bath"},
                                  {"w", "toilet", "bath"},
                                  {"x", "bench", "lab"}}) {
    core::Surface s;
    s.name = name;
    s.type = type;
    s.room = room;
    h.surfaces.push_back(s);
  }
  const auto p = m.PlacementDistribution(h, "apple");
  const double z = 48.0 / 60 + 44.0 / 60 + 0.0 + 0.5;  // unknown pair -> 0.5
  ASSERT_EQ(p.size(), 4u);
  EXPECT_NEAR(p[0], 0.8 / z, 1e-12);
  EXPECT_NEAR(p[1], (44.0 / 60) / z, 1e-12);
  EXPECT_EQ(p[2], 0.0);
  EXPECT_NEAR(p[3], 0.5 / z, 1e-12);
  const auto pr = m.RoomDistribution(h, "apple");
  EXPECT_NEAR(pr[0] + pr[1], 1.0, 1e-12);
  EXPECT_NEAR(pr[1], 0.5 / z, 1e-12);
  const auto sg = m.SurfaceGivenRoomDistribution(h, "apple");
  EXPECT_NEAR(sg[0], 0.8 / (0.8 + 44.0 / 60), 1e-12);
  EXPECT_EQ(sg[2], 0.0);
  EXPECT_NEAR(sg[3], 1.0, 1e-12);  // the lab's only surface
}

TEST(PlacementModel, BadCsvNamesFileAndLine) {
  try {
    PlacementModel::Parse(
        "object,room,receptacle,a0,a1,a2,a3,a4,a5,a6,a7,a8,a9\n"
        "apple,bathroom,sink,2,2,x,2,2,1,1,1,-2,-1\n",
        "bad.csv");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:2: annotator a2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(PlacementModel::Load("/nonexistent.csv"), std::runtime_error);
}

TEST(PlacementModel, PositiveNormalisationByHand) {
  // positive: max(S, 0) / (10 N) with N = 3; the dropped toilet stays 0.
  const PlacementModel m = PlacementModel::Parse(kSmall, "small.csv", Normalisation::kPositive);
  EXPECT_EQ(m.normalisation(), Normalisation::kPositive);
  EXPECT_DOUBLE_EQ(m.Find("bathroom", "table", "apple")->weight, 18.0 / 30.0);
  EXPECT_DOUBLE_EQ(m.Find("bathroom", "sink", "apple")->weight, 14.0 / 30.0);
  EXPECT_DOUBLE_EQ(m.Find("bathroom", "toilet", "apple")->weight, 0.0);
  // A net-incorrect receptacle gets 0: S = -3 (one annotator, incorrect rank 1 of N = 3).
  const PlacementModel neg =
      PlacementModel::Parse("object,room,receptacle,a0\nx,r,s1,-1\nx,r,s2,1\nx,r,s3,2\n", "neg.csv",
                            Normalisation::kPositive);
  EXPECT_DOUBLE_EQ(neg.Find("r", "s1", "x")->score, -3);
  EXPECT_DOUBLE_EQ(neg.Find("r", "s1", "x")->weight, 0.0);
  EXPECT_DOUBLE_EQ(neg.Find("r", "s2", "x")->weight, 1.0);
  EXPECT_DOUBLE_EQ(neg.Find("r", "s3", "x")->weight, 2.0 / 3.0);
}

TEST(PlacementModel, NormalisationNames) {
  for (const auto n :
       {Normalisation::kAbsolute, Normalisation::kRoomMinMax, Normalisation::kPositive})
    EXPECT_EQ(ParseNormalisation(ToString(n)), n);
  EXPECT_THROW(ParseNormalisation("range"), std::invalid_argument);
  EXPECT_EQ(ParseIncorrectOrder("least_likely"), IncorrectOrder::kRank1LeastLikely);
  EXPECT_EQ(ParseIncorrectOrder("most_likely"), IncorrectOrder::kRank1MostLikely);
  EXPECT_THROW(ParseIncorrectOrder("first"), std::invalid_argument);
}

TEST(PlacementModel, AnnotatorCountFromHeader) {
  // Two annotators: the drop rule is "more than half" of them, the range 2N.
  const PlacementModel m =
      PlacementModel::Parse("object,room,receptacle,a0,a1\nx,r,s1,1,0\nx,r,s2,0,0\n", "two.csv");
  EXPECT_EQ(m.annotators(), 2);
  EXPECT_FALSE(m.Find("r", "s1", "x")->dropped);  // 1 of 2 is not more than half
  EXPECT_TRUE(m.Find("r", "s2", "x")->dropped);
  EXPECT_DOUBLE_EQ(m.Find("r", "s1", "x")->weight, (2.0 + 4.0) / 8.0);  // (S + 2N) / (4N)
  EXPECT_EQ(PlacementModel::Parse(kSmall, "small.csv").annotators(), 10);
}

TEST(PlacementModel, OutOfRangeRanksAreClamped) {
  // N = 2: rank 5 is clamped to 2 (score 1), rank -3 to -2 (score -2 + 1 = -1).
  const PlacementModel m =
      PlacementModel::Parse("object,room,receptacle,a0,a1\nx,r,s1,5,-3\nx,r,s2,1,1\n", "clamp.csv");
  EXPECT_EQ(m.clamped_labels(), 2);
  EXPECT_DOUBLE_EQ(m.Find("r", "s1", "x")->score, 1 + -1);
  EXPECT_DOUBLE_EQ(m.Find("r", "s2", "x")->score, 4);
}

TEST(PlacementModel, MalformedFilesNameSourceAndLine) {
  const auto message = [](const std::string& text) {
    try {
      PlacementModel::Parse(text, "m.csv");
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string header = "object,room,receptacle,a0,a1,a2,a3,a4,a5,a6,a7,a8,a9\n";
  EXPECT_NE(message("").find("m.csv: empty file"), std::string::npos) << message("");
  EXPECT_NE(message("obj,room,receptacle,a0\n").find("m.csv:1: expected header"),
            std::string::npos);
  EXPECT_NE(message("object,room,receptacle\n").find("m.csv:1: expected header"),
            std::string::npos);
  EXPECT_NE(message(header).find("m.csv: no data rows"), std::string::npos);
  const std::string short_row = header + "\napple,bathroom,sink,2,2,2,2,2,1,1,1,-2\n";
  EXPECT_NE(message(short_row).find("m.csv:3: expected 13 fields, got 12"), std::string::npos)
      << message(short_row);
  const std::string trailing = header + "apple,bathroom,sink,2,2,2,2,2,1,1,1,-2,1x\n";
  EXPECT_NE(message(trailing).find("m.csv:2: annotator a9: expected an integer rank, got '1x'"),
            std::string::npos)
      << message(trailing);
  const std::string dup = header + "apple,bathroom,sink,2,2,2,2,2,1,1,1,-2,-1\n" +
                          "apple,bathroom,sink,2,2,2,2,2,1,1,1,-2,-1\n";
  EXPECT_NE(message(dup).find("m.csv:3: duplicate row for (apple, bathroom, sink), first at "
                              "line 2"),
            std::string::npos)
      << message(dup);
  // CRLF line endings and blank lines are accepted.
  const PlacementModel crlf = PlacementModel::Parse(
      "object,room,receptacle,a0\r\n\r\nx,r,s1,1\r\nx,r,s2,-1\r\n", "crlf.csv");
  EXPECT_DOUBLE_EQ(crlf.Find("r", "s1", "x")->score, 2);
  EXPECT_DOUBLE_EQ(crlf.Find("r", "s2", "x")->score, -2);
}

TEST(PlacementModel, RealHousekeepData) {
  const PlacementModel m = PlacementModel::Load(kCsv);
  EXPECT_EQ(m.Objects().size(), 269u);
  EXPECT_EQ(m.RoomTypes().size(), 17u);
  EXPECT_EQ(m.Receptacles("kitchen").size(), 16u);
  EXPECT_EQ(m.annotators(), 10);
  for (const auto& room : m.RoomTypes()) {
    auto in_file_order = m.ReceptaclesInFileOrder(room);
    std::sort(in_file_order.begin(), in_file_order.end());
    EXPECT_EQ(in_file_order, m.Receptacles(room)) << room;
  }
  EXPECT_EQ(m.clamped_labels(), 1);  // clock / dining_room / carpet / a5 = -8 with N = 7
  // The appendix example's annotator (a2) is in the data: multiport_hub in the kitchen,
  // N = 16 here (coffee_machine is ranked first by a2). Check one summed score by hand:
  // stove labels -6,0,-5,0,-1,0,0,-1,-2,0 -> (-16+5) + (-16+4) + (-16) + (-16) + (-16+1)
  // = -11 - 12 - 16 - 16 - 15 = -70; 5 zeros: kept (dropping needs more than half).
  const PlacementEntry* stove = m.Find("kitchen", "stove", "multiport_hub");
  ASSERT_NE(stove, nullptr);
  EXPECT_DOUBLE_EQ(stove->score, -70);
  EXPECT_FALSE(stove->dropped);
  // coffee_machine -9,0,1,0,0,0,0,-9,-10,0 -> -8 + 16 - 8 - 7 = -7; 6 zeros: dropped.
  const PlacementEntry* cm = m.Find("kitchen", "coffee_machine", "multiport_hub");
  ASSERT_NE(cm, nullptr);
  EXPECT_DOUBLE_EQ(cm->score, -7);
  EXPECT_TRUE(cm->dropped);
  EXPECT_EQ(cm->weight, 0.0);
  // table: -2,-2,4,-3,2,-1,-2,-2,-1,6 -> correct 13 + 15 + 11 = 39, incorrect
  // (-15) x4 [ranks 2] + (-14) [rank 3] + (-16) x2 [rank 1] = -60 - 14 - 32 = -106 -> -67.
  const PlacementEntry* table = m.Find("kitchen", "table", "multiport_hub");
  ASSERT_NE(table, nullptr);
  EXPECT_DOUBLE_EQ(table->score, -67);
  EXPECT_NEAR(table->weight, (-67.0 + 160.0) / 320.0, 1e-12);
  for (const auto& room : m.RoomTypes())
    for (const auto& rec : m.Receptacles(room)) {
      const PlacementEntry* e = m.Find(room, rec, "apple");
      ASSERT_NE(e, nullptr);
      EXPECT_GE(e->weight, 0.0);
      EXPECT_LE(e->weight, 1.0);
      if (e->dropped) {
        EXPECT_EQ(e->weight, 0.0);
      }
    }
}

}  // namespace
}  // namespace coco::housekeep

namespace coco::housekeep {
namespace {

TEST(Splits, TheHousekeepSplitsAreDisjointAndComplete) {
  const ObjectSplits s =
      LoadSplits(std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/splits.yaml");
  EXPECT_EQ(s.train.size(), 110u);
  EXPECT_EQ(s.val.size(), 27u);
  EXPECT_EQ(s.test.size(), 132u);
  EXPECT_EQ(s.Get("all").size(), 269u);
  EXPECT_EQ(s.SplitOf("apple"), "test");
  EXPECT_EQ(s.SplitOf("unicorn"), "");
  EXPECT_THROW(s.Get("dev"), std::invalid_argument);
}

TEST(Splits, AnObjectInTwoSplitsIsAnErrorNamingTheFile) {
  try {
    ParseSplits("objects:\n  train: [a, b]\n  val: [c]\n  test: [b]\n", "s.yaml");
    FAIL();
  } catch (const core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("s.yaml:"), std::string::npos) << m;
    EXPECT_NE(m.find("'b' is also in split 'train'"), std::string::npos) << m;
  }
  EXPECT_THROW(ParseSplits("objects:\n  train: [a]\n  val: [c]\n", "s.yaml"), core::ConfigError);
}

TEST(PlacementModel, ShareIsTheFractionOfAnnotatorsWhoCallItCorrect) {
  const PlacementModel m = PlacementModel::Load(
      std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/housekeep_rankings.csv",
      Normalisation::kShare);
  // apple,kitchen,fridge,-6,1,-9,7,0,3,2,-6,-2,1: five annotators list it correct.
  const PlacementEntry* e = m.Find("kitchen", "fridge", "apple");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->correct, 5);
  EXPECT_DOUBLE_EQ(e->weight, 0.5);
}

TEST(PlacementModel, AnnotationSimilarityCorrelatesReceptacleShares) {
  const PlacementModel m = PlacementModel::Load(
      std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/housekeep_rankings.csv",
      Normalisation::kPositive);
  EXPECT_DOUBLE_EQ(m.AnnotationSimilarity("apple", "apple"), 1.0);
  const double ab = m.AnnotationSimilarity("apple", "banana");
  EXPECT_NEAR(ab, m.AnnotationSimilarity("banana", "apple"), 1e-12);
  // A hand-made two-receptacle world: x and y share receptacles, z sits elsewhere.
  const std::string csv =
      "object,room,receptacle,a0\n"
      "x,kitchen,counter,1\nx,kitchen,sink,-1\nx,kitchen,table,-1\n"
      "y,kitchen,counter,1\ny,kitchen,sink,-1\ny,kitchen,table,2\n"
      "z,kitchen,counter,-1\nz,kitchen,sink,1\nz,kitchen,table,-1\n";
  const PlacementModel t = PlacementModel::Parse(csv, "t.csv", Normalisation::kPositive);
  // Weights (N = 3, A = 1): x counter 1; y counter 1, table 2/3; z sink 1. Shares per
  // receptacle: counter x 1/2 y 1/2; sink z 1; table y 1. Profiles over (counter, sink,
  // table): x (.5, 0, 0), y (.5, 0, 1), z (0, 1, 0).
  // corr(x, y): x - mean = (1/3, -1/6, -1/6), y - mean = (0, -1/2, 1/2) -> cov 0 -> 0.
  EXPECT_NEAR(t.AnnotationSimilarity("x", "y"), 0.0, 1e-12);
  // corr(x, z): (1/3, -1/6, -1/6) . (-1/3, 2/3, -1/3) = -1/9 - 1/9 + 1/18 = -1/6;
  // |x| = sqrt(1/6), |z| = sqrt(2/3) -> -1/6 / sqrt(1/9) = -0.5.
  EXPECT_NEAR(t.AnnotationSimilarity("x", "z"), -0.5, 1e-12);
  EXPECT_THROW(m.AnnotationSimilarity("apple", "unicorn"), std::out_of_range);
}

}  // namespace
}  // namespace coco::housekeep
