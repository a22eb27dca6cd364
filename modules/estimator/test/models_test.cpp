// The co-location model's stated properties (Sec. III-B-2) and the observation model.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coco/estimator/models.h"

namespace coco::estimator {
namespace {

TEST(CoLocation, SimOneIsKroneckerDelta) {
  for (int n : {2, 3, 8, 32}) {
    EXPECT_DOUBLE_EQ(CoLocation(1.0, true, n), 1.0);
    EXPECT_DOUBLE_EQ(CoLocation(1.0, false, n), 0.0);
  }
}

TEST(CoLocation, SimZeroIsUniform) {
  for (int n : {2, 3, 8, 32}) {
    EXPECT_DOUBLE_EQ(CoLocation(0.0, true, n), 1.0 / n);
    EXPECT_DOUBLE_EQ(CoLocation(0.0, false, n), 1.0 / n);
  }
}

TEST(CoLocation, SimMinusOneIsNormalisedComplement) {
  for (int n : {2, 3, 8, 32}) {
    EXPECT_DOUBLE_EQ(CoLocation(-1.0, true, n), 0.0);
    EXPECT_DOUBLE_EQ(CoLocation(-1.0, false, n), 1.0 / (n - 1));
  }
}

TEST(CoLocation, EveryRowIsADistribution) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const double sim = u(rng);
    for (int n : {1, 2, 5, 32}) {
      const double row = CoLocation(sim, true, n) + (n - 1) * CoLocation(sim, false, n);
      EXPECT_NEAR(row, 1.0, 1e-12) << "sim " << sim << " n " << n;
      EXPECT_GE(CoLocation(sim, false, n), 0.0);
      EXPECT_GE(CoLocation(sim, true, n), 0.0);
    }
  }
  // Both branches agree at sim = 0 (continuity of eq. 9).
  EXPECT_DOUBLE_EQ(CoLocation(0.0, true, 4), CoLocation(-0.0, true, 4));
}

TEST(ObservationModel, CasesOneAndTwo) {
  // Eq. 6 with p_fn = p_fp = 0.01, v = 0.3.
  EXPECT_DOUBLE_EQ(VisibilityAwareLikelihood(true, true, 0.3, 0.01, 0.01), 0.99 * 0.3);
  EXPECT_DOUBLE_EQ(VisibilityAwareLikelihood(true, false, 0.3, 0.01, 0.01), 0.7 + 0.003);
  EXPECT_DOUBLE_EQ(VisibilityAwareLikelihood(false, true, 0.3, 0.01, 0.01), 0.003);
  EXPECT_DOUBLE_EQ(VisibilityAwareLikelihood(false, false, 0.3, 0.01, 0.01), 1.0 - 0.003);
  // v = 0 carries no information.
  EXPECT_DOUBLE_EQ(VisibilityAwareLikelihood(true, false, 0.0, 0.01, 0.01), 1.0);
  EXPECT_DOUBLE_EQ(VisibilityAwareLikelihood(false, false, 0.0, 0.01, 0.01), 1.0);
  EXPECT_THROW(VisibilityAwareLikelihood(true, false, 1.5, 0.01, 0.01), std::invalid_argument);
}

TEST(SimilarityTransform, AffineClampAndIdentity) {
  EstimatorConfig c;
  EXPECT_EQ(c.similarity_transform, "affine_clamp");
  EXPECT_NEAR(TransformSimilarity(c, 0.20), 0.0, 1e-12);  // default b = 0.20: neutral
  c.sim_offset = 0.57;  // the reference implementation: a = 2, b = 0.57, c = 0.9
  EXPECT_NEAR(TransformSimilarity(c, 0.8), 0.46, 1e-12);
  EXPECT_NEAR(TransformSimilarity(c, 0.3), -0.54, 1e-12);
  EXPECT_NEAR(TransformSimilarity(c, 1.0), 0.86, 1e-12);
  EXPECT_NEAR(TransformSimilarity(c, 0.0), -0.9, 1e-12);
  EXPECT_NEAR(TransformSimilarity(c, 0.2, true), 0.95, 1e-12);
  c.similarity_transform = "identity";
  EXPECT_NEAR(TransformSimilarity(c, 0.8), 0.8, 1e-12);
  EXPECT_NEAR(TransformSimilarity(c, -0.5), -0.5, 1e-12);
}

TEST(PoseCoLocation, Eq15) {
  // d = 0: (1+sim)/2; d -> inf: (1-sim)/2; sim = 0: 0.5 everywhere.
  EXPECT_DOUBLE_EQ(PoseCoLocationWeight(0.8, 0.0, 0.5), 0.9);
  EXPECT_NEAR(PoseCoLocationWeight(0.8, 100.0, 0.5), 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(PoseCoLocationWeight(0.0, 0.37, 0.5), 0.5);
  // d = lambda: e = e^-1: 0.9 e^-1 + 0.1 (1 - e^-1)
  const double e = std::exp(-1.0);
  EXPECT_NEAR(PoseCoLocationWeight(0.8, 0.5, 0.5), 0.9 * e + 0.1 * (1 - e), 1e-12);
}

TEST(Methods, Table) {
  EXPECT_FALSE(ParseMethod("baseline").colocation);
  EXPECT_TRUE(ParseMethod("comodel").colocation);
  EXPECT_EQ(ParseMethod("comodel").prior, PriorSource::kUniform);
  EXPECT_TRUE(ParseMethod("lgbu").lgbu);
  EXPECT_EQ(ParseMethod("mcqa").prior, PriorSource::kLlm);
  EXPECT_TRUE(ParseMethod("mcqa_comodel").colocation);
  EXPECT_TRUE(ParseMethod("mcqa_lgbu").lgbu);
  EXPECT_EQ(ParseMethod("oracle").prior, PriorSource::kGiven);
  EXPECT_FALSE(ParseMethod("human_prior").colocation);
  EXPECT_TRUE(ParseMethod("human_prior", true).colocation);
  EXPECT_THROW(ParseMethod("magic"), std::invalid_argument);
}

TEST(Config, RejectsAnUnknownMethod) {
  // The defaults themselves: sim/stack config_defaults_test (every key, from the readers).
  EstimatorConfig cfg;
  auto bad = core::ConfigReader::FromString("estimator:\n  method: magic\n", "x.yaml");
  EXPECT_THROW(core::ReadSection(bad, "estimator", &cfg), core::ConfigError);
}

}  // namespace
}  // namespace coco::estimator
