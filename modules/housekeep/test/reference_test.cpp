// The reference distributions and metrics of coco_prior_eval (formerly modules/llm's
// housekeep_test, against the reader that lived in modules/llm/src/housekeep.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "coco/housekeep/metrics.h"
#include "coco/housekeep/placement_model.h"

namespace coco::housekeep {
namespace {

// Three annotators; room r1 has N = 2 receptacles, r2 has N = 1. Scores worked by hand:
//  x/r1/s1: 1,1,-2  -> 2 + 2 - (2-(2-1)) = 3
//  x/r1/s2: 2,-1,0  -> 1 - 2 + 0 = -1 (1 implausible: kept)
//  x/r2/s3: 0,0,1   -> 2 implausible of 3 (> half): dropped
//  y/r1/s1: -1,-1,-1 -> -6;  y/r1/s2: 1,1,1 -> 6;  y/r2/s3: 1,1,1 -> 3
const char* kThree =
    "object,room,receptacle,a0,a1,a2\n"
    "x,r1,s1,1,1,-2\nx,r1,s2,2,-1,0\nx,r2,s3,0,0,1\n"
    "y,r1,s1,-1,-1,-1\ny,r1,s2,1,1,1\ny,r2,s3,1,1,1\n";

std::string WriteCsv(const std::string& name, const std::string& text) {
  const std::string p = testing::TempDir() + "/" + name + "_" + std::to_string(getpid()) + ".csv";
  std::ofstream(p) << text;
  return p;
}

TEST(HousekeepReference, ScoresByHand) {
  // Through Load (a file), the way coco_prior_eval reads it.
  const PlacementModel d = PlacementModel::Load(WriteCsv("hk", kThree));
  const PlacementModel pos = PlacementModel::Load(WriteCsv("hk", kThree), Normalisation::kPositive);
  EXPECT_EQ(d.annotators(), 3);
  EXPECT_EQ(d.Objects(), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(d.RoomTypes(), (std::vector<std::string>{"r1", "r2"}));
  ASSERT_NE(d.Find("r1", "s1", "x"), nullptr);
  EXPECT_DOUBLE_EQ(d.Find("r1", "s1", "x")->score, 3);
  EXPECT_DOUBLE_EQ(d.Find("r1", "s2", "x")->score, -1);
  EXPECT_TRUE(d.Find("r2", "s3", "x")->dropped);
  EXPECT_FALSE(d.Find("r1", "s2", "x")->dropped);
  EXPECT_EQ(d.Find("r1", "s2", "x")->implausible, 1);
  EXPECT_DOUBLE_EQ(d.Find("r1", "s1", "y")->score, -6);
  // absolute ("range" in coco_prior_eval): (S + A N) / (2 A N) with A N = 6 in r1.
  EXPECT_DOUBLE_EQ(d.Weight("r1", "s1", "x"), 0.75);
  EXPECT_DOUBLE_EQ(d.Weight("r1", "s2", "x"), 5.0 / 12.0);
  EXPECT_DOUBLE_EQ(d.Weight("r2", "s3", "x"), 0.0);  // dropped
  EXPECT_DOUBLE_EQ(pos.Weight("r1", "s1", "x"), 0.5);
  EXPECT_DOUBLE_EQ(pos.Weight("r1", "s2", "x"), 0.0);
  const auto s = d.ReceptacleDistribution("x", "r1");
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR(s[0], 0.75 / (0.75 + 5.0 / 12.0), 1e-12);  // 0.642857
  const auto sp = pos.ReceptacleDistribution("x", "r1");
  EXPECT_DOUBLE_EQ(sp[0], 1.0);
  EXPECT_DOUBLE_EQ(sp[1], 0.0);
  const auto rx = d.RoomTypeDistribution("x", {"r1", "r2"});
  EXPECT_DOUBLE_EQ(rx[0], 1.0);  // r2's only receptacle is dropped
  EXPECT_DOUBLE_EQ(rx[1], 0.0);
  // y: r1 mean (0 + 1) / 2 = 0.5, r2: (3 + 3) / 6 = 1 -> 1/3, 2/3.
  const auto ry = d.RoomTypeDistribution("y", {"r1", "r2"});
  EXPECT_NEAR(ry[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(ry[1], 2.0 / 3, 1e-12);
  // The option order is the caller's: reversed rooms, reversed result.
  const auto ry_rev = d.RoomTypeDistribution("y", {"r2", "r1"});
  EXPECT_NEAR(ry_rev[0], 2.0 / 3, 1e-12);
  // positive, y: r1 mean (0 + 1) / 2 = 0.5, r2: 3 / 3 = 1 -> again 1/3, 2/3.
  const auto pry = pos.RoomTypeDistribution("y", {"r1", "r2"});
  EXPECT_NEAR(pry[0], 1.0 / 3, 1e-12);
}

TEST(HousekeepReference, AllZeroFallsBackToUniform) {
  // z/r1: s1 net incorrect (S = -6, positive weight 0), s2 dropped; z/r2/s3 S = -3.
  const char* csv =
      "object,room,receptacle,a0,a1,a2\n"
      "z,r1,s1,-1,-1,-1\nz,r1,s2,0,0,0\nz,r2,s3,-1,-1,-1\n";
  const PlacementModel pos = PlacementModel::Parse(csv, "zero.csv", Normalisation::kPositive);
  // The reference is uniform over *all* of the room's receptacles (the dropped one too) ...
  const auto s = pos.ReceptacleDistribution("z", "r1");
  EXPECT_DOUBLE_EQ(s[0], 0.5);
  EXPECT_DOUBLE_EQ(s[1], 0.5);
  // ... the generator's PSurfaceGivenRoom over the kept ones only.
  EXPECT_DOUBLE_EQ(pos.PSurfaceGivenRoom("r1", "s1", "z"), 1.0);
  EXPECT_DOUBLE_EQ(pos.PSurfaceGivenRoom("r1", "s2", "z"), 0.0);
  const auto r = pos.RoomTypeDistribution("z", {"r1", "r2"});
  EXPECT_DOUBLE_EQ(r[0], 0.5);
  EXPECT_DOUBLE_EQ(r[1], 0.5);
}

TEST(HousekeepReference, FileOrderAndUnknownNames) {
  const PlacementModel m =
      PlacementModel::Parse("object,room,receptacle,a0\nx,r,zeta,1\nx,r,alpha,2\n", "order.csv");
  EXPECT_EQ(m.ReceptaclesInFileOrder("r"), (std::vector<std::string>{"zeta", "alpha"}));
  EXPECT_EQ(m.Receptacles("r"), (std::vector<std::string>{"alpha", "zeta"}));
  EXPECT_TRUE(m.ReceptaclesInFileOrder("attic").empty());
  // N = 2: zeta 2 -> w 1, alpha 1 -> w 0.75; in file order.
  const auto p = m.ReceptacleDistribution("x", "r");
  EXPECT_NEAR(p[0], 1.0 / 1.75, 1e-12);
  EXPECT_NEAR(p[1], 0.75 / 1.75, 1e-12);
  EXPECT_THROW(m.ReceptacleDistribution("x", "attic"), std::out_of_range);
  EXPECT_THROW(m.ReceptacleDistribution("nobody", "r"), std::out_of_range);
  EXPECT_THROW(m.RoomTypeDistribution("x", {"r", "attic"}), std::out_of_range);
  EXPECT_THROW(m.RoomTypeDistribution("nobody", {"r"}), std::out_of_range);
}

TEST(HousekeepReference, MetricsByHand) {
  EXPECT_EQ(Top1Agreement({0.5, 0.5}, {0.3, 0.7}), 1.0);  // ties in h all count
  EXPECT_EQ(Top1Agreement({0.6, 0.4}, {0.3, 0.7}), 0.0);
  EXPECT_EQ(Top1Agreement({}, {}), 0.0);
  EXPECT_EQ(Top1Agreement({1.0}, {0.5, 0.5}), 0.0);  // mismatched sizes
  EXPECT_NEAR(KlDivergence({0.5, 0.5}, {0.25, 0.75}), 0.143841, 1e-6);
  EXPECT_NEAR(ExpectedLogLikelihood({0.5, 0.5}, {0.25, 0.75}), -0.836988, 1e-6);
  EXPECT_NEAR(KlDivergence({1.0, 0.0}, {0.5, 0.5}), std::log(2.0), 1e-12);
  EXPECT_NEAR(ExpectedLogLikelihood({1.0, 0.0}, {0.5, 0.0}), std::log(0.5), 1e-12);  // h=0 skipped
}

TEST(HousekeepReference, BadFileNamesLine) {
  const std::string p = WriteCsv("hk_bad", "object,room,receptacle,a0\nx,r1,s1,abc\n");
  try {
    PlacementModel::Load(p);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coco::housekeep
