#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "coco/llm/scoring.h"

namespace coco::llm {
namespace {

TEST(Scoring, McqaLettersSoftmaxFloorByHand) {
  // Top logprobs A = -0.5, " B" = -1.5, C absent, plus a non-letter.
  const TopLogprobs top = {{"A", -0.5}, {" B", -1.5}, {"The", -0.7}};
  const auto l = LetterLogprobs(top, 3);
  EXPECT_DOUBLE_EQ(l[0], -0.5);
  EXPECT_DOUBLE_EQ(l[1], -1.5);
  EXPECT_TRUE(std::isinf(l[2]));
  const auto p = Softmax(l);
  // e^-0.5 / (e^-0.5 + e^-1.5) = 1 / (1 + e^-1) = 0.731059
  EXPECT_NEAR(p[0], 0.731059, 1e-6);
  EXPECT_NEAR(p[1], 0.268941, 1e-6);
  EXPECT_EQ(p[2], 0.0);
  // Floor 0.01 then normalise: sum = 1.01.
  const auto f = FloorNormalise(p, 0.01);
  EXPECT_NEAR(f[0], 0.731059 / 1.01, 1e-6);
  EXPECT_NEAR(f[1], 0.268941 / 1.01, 1e-6);
  EXPECT_NEAR(f[2], 0.01 / 1.01, 1e-9);
}

TEST(Scoring, LetterVariantsAreCombined) {
  // "A" and "(A" are both answer A: log(e^-1 + e^-1) = -1 + log 2.
  const auto l = LetterLogprobs({{"A", -1.0},
                                 {"(A", -1.0},
                                 {"\xE2\x96\x81"
                                  "B",
                                  -2.0}},
                                2);
  EXPECT_NEAR(l[0], -1.0 + std::log(2.0), 1e-12);
  EXPECT_DOUBLE_EQ(l[1], -2.0);
}

TEST(Scoring, CyclicOrders) {
  EXPECT_EQ(CyclicOrder(3, 0, 2), (std::vector<size_t>{0, 1, 2}));
  EXPECT_EQ(CyclicOrder(3, 1, 2), (std::vector<size_t>{1, 2, 0}));  // shift floor(3/2) = 1
  EXPECT_EQ(CyclicOrder(4, 1, 4), (std::vector<size_t>{1, 2, 3, 0}));
  EXPECT_EQ(CyclicOrder(4, 3, 4), (std::vector<size_t>{3, 0, 1, 2}));
}

TEST(Scoring, ClozeCalibratedByHand) {
  // object: -1, -3, -5; content-free: -2, -2.5, -4 -> scores 1, -0.5, -1.
  const auto p = ClozeDistribution({-1, -3, -5}, {-2, -2.5, -4});
  const double z = std::exp(1.0) + std::exp(-0.5) + std::exp(-1.0);  // 3.692690
  EXPECT_NEAR(p[0], std::exp(1.0) / z, 1e-12);
  EXPECT_NEAR(p[0], 0.736125, 1e-6);
  EXPECT_NEAR(p[1], 0.164252, 1e-6);
  EXPECT_NEAR(p[2], 0.099624, 1e-6);
  // Temperature 2 halves the scores: 0.5, -0.25, -0.5.
  const auto t = ClozeDistribution({-1, -3, -5}, {-2, -2.5, -4}, 2.0);
  const double z2 = std::exp(0.5) + std::exp(-0.25) + std::exp(-0.5);
  EXPECT_NEAR(t[0], std::exp(0.5) / z2, 1e-12);
  EXPECT_NEAR(t[2], std::exp(-0.5) / z2, 1e-12);
}

TEST(Scoring, FirstTokenMatching) {
  const TopLogprobs top = {{" the", -0.5},
                           {" l", -4.0},
                           {"\xE2\x96\x81"
                            "living",
                            -2.0},
                           {" Kitchen", -1.0},
                           {" kitchen", -1.5}};
  std::string m;
  EXPECT_DOUBLE_EQ(FirstTokenLogprob(top, " living room", &m), -2.0);  // longest prefix wins
  EXPECT_EQ(m, " living");
  EXPECT_DOUBLE_EQ(FirstTokenLogprob(top, " kitchen", &m), -1.0);  // case-insensitive, best
  EXPECT_EQ(m.size(), 8u);
  EXPECT_DOUBLE_EQ(FirstTokenLogprob(top, " garage", &m), -4.0);  // absent: lowest returned
  EXPECT_TRUE(m.empty());
}

TEST(Scoring, TrueProbability) {
  // P(true) = (e^-0.2 + e^-2) / (e^-0.2 + e^-2 + e^-1).
  const double p = TrueProbability({{"True", -0.2}, {" true", -2.0}, {"False", -1.0}, {"X", -0.1}});
  const double e = std::exp(-0.2) + std::exp(-2.0);
  EXPECT_NEAR(p, e / (e + std::exp(-1.0)), 1e-12);
  EXPECT_LT(TrueProbability({{"Maybe", -0.1}}), 0);
}

TEST(Scoring, FloorHandlesNan) {
  const auto f = FloorNormalise({std::numeric_limits<double>::quiet_NaN(), 0.99}, 0.01);
  EXPECT_NEAR(f[0] + f[1], 1.0, 1e-12);
  EXPECT_NEAR(f[0], 0.01, 1e-12);
}

}  // namespace
}  // namespace coco::llm
