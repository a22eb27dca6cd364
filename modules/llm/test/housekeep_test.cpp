#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include "coco/llm/housekeep.h"

namespace coco::llm {
namespace {

// Three annotators; room r1 has N = 2 receptacles, r2 has N = 1. Scores worked by hand:
//  x/r1/s1: 1,1,-2  -> 2 + 2 - (2-(2-1)) = 3
//  x/r1/s2: 2,-1,0  -> 1 - 2 + 0 = -1 (1 implausible: kept)
//  x/r2/s3: 0,0,1   -> 2 implausible of 3 (> half): dropped
//  y/r1/s1: -1,-1,-1 -> -6;  y/r1/s2: 1,1,1 -> 6;  y/r2/s3: 1,1,1 -> 3
std::string WriteCsv() {
  const std::string p = testing::TempDir() + "/hk_" + std::to_string(getpid()) + ".csv";
  std::ofstream(p) << "object,room,receptacle,a0,a1,a2\n"
                      "x,r1,s1,1,1,-2\nx,r1,s2,2,-1,0\nx,r2,s3,0,0,1\n"
                      "y,r1,s1,-1,-1,-1\ny,r1,s2,1,1,1\ny,r2,s3,1,1,1\n";
  return p;
}

TEST(Housekeep, ScoresByHand) {
  const HousekeepData d = HousekeepData::Load(WriteCsv());
  EXPECT_EQ(d.annotators(), 3);
  EXPECT_EQ(d.objects(), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(d.cell("x", "r1", "s1").score, 3);
  EXPECT_EQ(d.cell("x", "r1", "s2").score, -1);
  EXPECT_TRUE(d.Dropped("x", "r2", "s3"));
  EXPECT_FALSE(d.Dropped("x", "r1", "s2"));
  EXPECT_EQ(d.cell("y", "r1", "s1").score, -6);
  // range: (S + A N) / (2 A N) with A N = 6 in r1.
  EXPECT_DOUBLE_EQ(d.Weight("x", "r1", "s1", HumanNorm::kRange), 0.75);
  EXPECT_DOUBLE_EQ(d.Weight("x", "r1", "s2", HumanNorm::kRange), 5.0 / 12.0);
  EXPECT_DOUBLE_EQ(d.Weight("x", "r1", "s1", HumanNorm::kPositive), 0.5);
  EXPECT_DOUBLE_EQ(d.Weight("x", "r1", "s2", HumanNorm::kPositive), 0.0);
  const auto s = d.SurfaceDistribution("x", "r1", HumanNorm::kRange);
  EXPECT_NEAR(s[0], 0.75 / (0.75 + 5.0 / 12.0), 1e-12);  // 0.642857
  const auto rx = d.RoomDistribution("x", {"r1", "r2"}, HumanNorm::kRange);
  EXPECT_DOUBLE_EQ(rx[0], 1.0);  // r2's only receptacle is dropped
  EXPECT_DOUBLE_EQ(rx[1], 0.0);
  // y: r1 mean (0 + 1) / 2 = 0.5, r2: (3 + 3) / 6 = 1 -> 1/3, 2/3.
  const auto ry = d.RoomDistribution("y", {"r1", "r2"}, HumanNorm::kRange);
  EXPECT_NEAR(ry[0], 1.0 / 3, 1e-12);
  EXPECT_NEAR(ry[1], 2.0 / 3, 1e-12);
}

TEST(Housekeep, MetricsByHand) {
  EXPECT_EQ(Top1Agreement({0.5, 0.5}, {0.3, 0.7}), 1.0);  // ties in h all count
  EXPECT_EQ(Top1Agreement({0.6, 0.4}, {0.3, 0.7}), 0.0);
  EXPECT_NEAR(KlDivergence({0.5, 0.5}, {0.25, 0.75}), 0.143841, 1e-6);
  EXPECT_NEAR(ExpectedLogLikelihood({0.5, 0.5}, {0.25, 0.75}), -0.836988, 1e-6);
  EXPECT_NEAR(KlDivergence({1.0, 0.0}, {0.5, 0.5}), std::log(2.0), 1e-12);
}

TEST(Housekeep, BadFileNamesLine) {
  const std::string p = testing::TempDir() + "/hk_bad_" + std::to_string(getpid()) + ".csv";
  std::ofstream(p) << "object,room,receptacle,a0\nx,r1,s1,abc\n";
  try {
    HousekeepData::Load(p);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(p + ":2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coco::llm
