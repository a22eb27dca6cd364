// Prior calibration: the transform against hand-worked numbers, the fit against known
// exponents (one of them negative), and the file format's errors.
#include "coco/llm/calibration.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>

#include "coco/core/config.h"

namespace coco::llm {
namespace {

TEST(Calibration, ApplyMatchesHandWorkedNumbers) {
  // q ~ m^1 b^-1 = (0.5/0.2, 0.3/0.3, 0.2/0.5) = (2.5, 1, 0.4), / 3.9 = (.641026, .256410,
  // .102564); p = 0.9 q + 0.1 / 3 = (.610256, .264103, .125641).
  const LevelCalibration c{1.0, -1.0, 0.1};
  const auto p = c.Apply({0.5, 0.3, 0.2}, {0.2, 0.3, 0.5}, 0.0);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0], 0.610256, 1e-6);
  EXPECT_NEAR(p[1], 0.264103, 1e-6);
  EXPECT_NEAR(p[2], 0.125641, 1e-6);
  // The identity leaves an answer alone; a = 0, b = 0 is uniform whatever the model says.
  const auto id = LevelCalibration{}.Apply({0.7, 0.2, 0.1}, {}, 0.0);
  EXPECT_NEAR(id[0], 0.7, 1e-12);
  const auto u = LevelCalibration{0.0, 0.0, 0.0}.Apply({0.7, 0.2, 0.1}, {}, 0.0);
  for (double v : u) EXPECT_NEAR(v, 1.0 / 3.0, 1e-12);
  // The floor: (0.98, 0.01, 0.01) floored at 0.05 -> (0.98, 0.05, 0.05) / 1.08.
  const auto f = LevelCalibration{}.Apply({0.98, 0.01, 0.01}, {}, 0.05);
  EXPECT_NEAR(f[1], 0.05 / 1.08, 1e-9);
  EXPECT_THROW(c.Apply({0.5, 0.5}, {1.0}, 0.0), std::invalid_argument);
}

TEST(Calibration, GroupsOptionsByRoom) {
  const std::vector<std::string> opts = {"counter in kitchen", "bed in bedroom", "sink in kitchen"};
  const auto g = OptionGroups(opts, true);
  ASSERT_EQ(g.size(), 2u);
  EXPECT_EQ(g[0], (std::vector<size_t>{0, 2}));
  EXPECT_EQ(g[1], (std::vector<size_t>{1}));
  EXPECT_EQ(OptionGroups(opts, false).size(), 1u);
}

// Synthetic questions: model and base rate random, the truth p ~ m^a b^b mixed with uniform.
std::vector<CalibrationItem> Synthetic(const LevelCalibration& truth, int n_questions, bool sample,
                                       uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<CalibrationItem> items;
  for (int q = 0; q < n_questions; ++q) {
    const int n = 3 + q % 5;
    CalibrationItem it;
    for (int i = 0; i < n; ++i) {
      it.model.push_back(std::exp(3.0 * u(rng)));
      it.base.push_back(std::exp(2.0 * u(rng)));
    }
    const auto p = truth.Apply(it.model, it.base, 0.0);
    it.reference.assign(n, 0.0);
    if (!sample) {
      it.reference = p;
    } else {
      double x = u(rng), acc = 0.0;
      int k = 0;
      for (; k < n - 1; ++k)
        if ((acc += p[k]) > x) break;
      it.reference[k] = 1.0;
    }
    items.push_back(std::move(it));
  }
  return items;
}

TEST(Calibration, FitRecoversKnownExponentsIncludingANegativeOne) {
  const LevelCalibration truth{1.3, -0.7, 0.2};
  // Expected references (the true distribution): the likelihood peaks exactly at the truth.
  const LevelFit exact = FitLevel(Synthetic(truth, 400, false, 7), 0.0);
  EXPECT_NEAR(exact.cal.model_exponent, 1.3, 0.01);
  EXPECT_NEAR(exact.cal.base_rate_exponent, -0.7, 0.01);
  EXPECT_NEAR(exact.cal.uniform_weight, 0.2, 0.01);
  EXPECT_GT(exact.ll, exact.ll_model);
  EXPECT_GT(exact.ll, exact.ll_uniform);
  // Sampled true locations (what the tools fit on): close, within sampling noise.
  const LevelFit sampled = FitLevel(Synthetic(truth, 4000, true, 11), 0.0);
  EXPECT_NEAR(sampled.cal.model_exponent, 1.3, 0.15);
  EXPECT_NEAR(sampled.cal.base_rate_exponent, -0.7, 0.15);
  EXPECT_NEAR(sampled.cal.uniform_weight, 0.2, 0.08);
  EXPECT_EQ(sampled.questions, 4000);
}

TEST(Calibration, AModelThatKnowsNothingFitsToExponentZero) {
  // References independent of the model's answer: the fit must not trust it.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<CalibrationItem> items;
  for (int q = 0; q < 3000; ++q) {
    CalibrationItem it;
    for (int i = 0; i < 4; ++i) {
      it.model.push_back(std::exp(4.0 * u(rng)));
      it.base.push_back(1.0);
    }
    it.reference.assign(4, 0.0);
    it.reference[q % 4] = 1.0;
    items.push_back(std::move(it));
  }
  const LevelFit f = FitLevel(items, 0.0);
  EXPECT_LT(f.cal.model_exponent, 0.1);
  EXPECT_NEAR(f.ll, f.ll_uniform, 0.01);
  EXPECT_LT(f.ll_model, f.ll_uniform);  // taken at face value it would cost
}

TEST(Calibration, EvidenceThatAlreadyKnowsLeavesTheModelNothing) {
  // The answer is multiplied by evidence that is the truth itself: the best calibration of a
  // noise answer is uniform (a = 0), and the fit's likelihood is the evidence's.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<CalibrationItem> items;
  double ll_evidence = 0.0;
  for (int q = 0; q < 500; ++q) {
    CalibrationItem it;
    double sum = 0.0;
    for (int i = 0; i < 4; ++i) {
      it.model.push_back(std::exp(3.0 * u(rng)));
      it.base.push_back(1.0);
      it.evidence.push_back(std::exp(2.0 * u(rng)));
      sum += it.evidence.back();
    }
    for (double e : it.evidence) {
      it.reference.push_back(e / sum);
      ll_evidence += e / sum * std::log(e / sum);
    }
    items.push_back(std::move(it));
  }
  const LevelFit f = FitLevel(items, 0.0);
  EXPECT_LT(f.cal.model_exponent, 0.02);
  EXPECT_NEAR(f.ll, ll_evidence / 500.0, 1e-4);
}

TEST(Calibration, ShrinkMixesWithUniformAndOneIsExactlyUniform) {
  PriorCalibration c;  // identity levels
  c.shrink = 0.5;      // (0.7, 0.2, 0.1) -> 0.5 p + 0.5 / 3 = (0.51667, 0.26667, 0.21667)
  const auto p = c.Apply(true, {0.7, 0.2, 0.1}, {}, 0.0);
  EXPECT_NEAR(p[0], 0.516667, 1e-6);
  EXPECT_NEAR(p[2], 0.216667, 1e-6);
  c.shrink = 1.0;
  for (double v : c.Apply(false, {0.7, 0.2, 0.1}, {}, 0.0)) EXPECT_EQ(v, 1.0 / 3.0);
}

TEST(Calibration, FileRoundTripsAndBadFilesNameFileLineAndKey) {
  PriorCalibration c;
  c.room = {0.25, -0.5, 0.1};
  c.surface = {1.0, -1.2, 0.05};
  c.fit.world = "benchmark";
  c.fit.split = "val";
  c.fit.model = "m \"q\"";
  c.fit.room_questions = 12;
  c.shrink = 0.25;
  const PriorCalibration back = ParsePriorCalibration(PriorCalibrationToYaml(c), "x.yaml");
  EXPECT_EQ(back.shrink, 0.25);
  EXPECT_EQ(back.room, c.room);
  EXPECT_EQ(back.surface, c.surface);
  EXPECT_EQ(back.fit.model, c.fit.model);
  EXPECT_EQ(back.fit.room_questions, 12);

  const std::string good_surface =
      "surface: {model_exponent: 1, base_rate_exponent: 0, uniform_weight: 0}\n";
  try {
    ParsePriorCalibration(
        "room:\n  model_exponent: high\n  base_rate_exponent: 0\n"
        "  uniform_weight: 0\n" +
            good_surface,
        "priors/bad.yaml");
    FAIL() << "a word for a number was accepted";
  } catch (const core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("priors/bad.yaml:2:"), std::string::npos) << m;
    EXPECT_NE(m.find("room.model_exponent"), std::string::npos) << m;
  }
  try {
    ParsePriorCalibration(
        "room:\n  model_exponent: 1\n  base_rate_exponent: 0\n"
        "  uniform_weight: 0\n  temperature: 3\n" +
            good_surface,
        "priors/bad.yaml");
    FAIL() << "an unknown key was accepted";
  } catch (const core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("priors/bad.yaml:5:"), std::string::npos) << m;
    EXPECT_NE(m.find("room.temperature"), std::string::npos) << m;
  }
  EXPECT_THROW(ParsePriorCalibration("room: {model_exponent: 1, base_rate_exponent: 0, "
                                     "uniform_weight: 1.5}\n" +
                                         good_surface,
                                     "b.yaml"),
               core::ConfigError);
  EXPECT_THROW(ParsePriorCalibration(good_surface, "b.yaml"), core::ConfigError);  // no room
}

// Loading a calibration checks what it was fitted on against the config that uses it: a
// file fitted on test (or all, which holds test) or for another model is an error naming the
// file and the key; the committed files pass for their own models.
TEST(Calibration, LoadingChecksTheSplitAndTheModel) {
  const std::string dir = ::testing::TempDir();
  auto write = [&](const std::string& name, const std::string& split, const std::string& model) {
    const std::string path = dir + "/" + name;
    std::ofstream(path)
        << "room: {model_exponent: 1, base_rate_exponent: 0, uniform_weight: 0}\n"
           "surface: {model_exponent: 1, base_rate_exponent: 0, uniform_weight: 0}\n"
           "fit:\n  world: benchmark\n  split: \""
        << split << "\"\n  model: \"" << model << "\"\n";
    return path;
  };
  const std::string tag = CalibrationModelTag("gemma-3-270m-q4_k_m", "cloze", 4);
  EXPECT_EQ(tag, "gemma-3-270m-q4_k_m (cloze, examples 4)");
  EXPECT_NO_THROW(LoadPriorCalibration(write("ok.yaml", "val", tag), tag));
  EXPECT_NO_THROW(LoadPriorCalibration(write("train.yaml", "train", tag), tag));
  for (const std::string split : {"test", "all"}) {
    const std::string path = write(split + ".yaml", split, tag);
    try {
      LoadPriorCalibration(path, tag);
      FAIL() << "a calibration fitted on " << split << " was accepted";
    } catch (const core::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path + ":"), std::string::npos) << m;
      EXPECT_NE(m.find("key 'fit.split'"), std::string::npos) << m;
    }
    EXPECT_NO_THROW(LoadPriorCalibration(path));  // reading it as a file is fine
  }
  const std::string other = write("other.yaml", "val", tag);
  try {
    LoadPriorCalibration(other, CalibrationModelTag("annotator-standin-q1.00", "mcqa", 0));
    FAIL() << "a calibration of another model was accepted";
  } catch (const core::ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("key 'fit.model'"), std::string::npos) << m;
    EXPECT_NE(m.find("annotator-standin-q1.00 (mcqa, examples 0)"), std::string::npos) << m;
  }
  // The repository's files, each for the model of the config that names it.
  EXPECT_NO_THROW(LoadPriorCalibration("config/priors/gemma_bench.yaml", tag));
  EXPECT_NO_THROW(LoadPriorCalibration("config/priors/gemma_housekeep.yaml", tag));
  const std::string standin = CalibrationModelTag("annotator-standin-q1.00", "mcqa", 0);
  EXPECT_NO_THROW(LoadPriorCalibration("config/priors/standin_q1_bench.yaml", standin));
  EXPECT_NO_THROW(LoadPriorCalibration("config/priors/standin_q1_housekeep.yaml", standin));
  EXPECT_THROW(LoadPriorCalibration("config/priors/gemma_bench.yaml", standin), core::ConfigError);
}

}  // namespace
}  // namespace coco::llm
