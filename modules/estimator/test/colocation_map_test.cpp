// The calibrated co-location map: the fit recovers sim' from pairs on toy worlds whose answer
// is known (no signal -> 0, perfect signal -> the cap, a known mixture -> its mixing weight), it
// is monotone, the file round-trips, bad files name the key; the estimator uses the two levels.
#include "coco/estimator/colocation_map.h"

#include <gtest/gtest.h>

#include <cmath>

#include "coco/core/util.h"
#include "coco/estimator/estimator.h"
#include "test_support.h"

namespace coco::estimator {
namespace {

double U(core::Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Pairs in households of n surfaces (and n / 2 rooms): with probability q(raw) the two objects
// share a surface; otherwise each is placed uniformly (and may still share one by chance).
std::vector<PairSample> Toy(int count, int n, const std::function<double(double)>& q,
                            uint64_t seed) {
  core::Rng rng(seed);
  std::vector<PairSample> out;
  const int rooms = n / 2;
  for (int i = 0; i < count; ++i) {
    PairSample p;
    p.raw = 2.0 * U(rng) - 1.0;
    p.surfaces = n;
    p.rooms = rooms;
    const int a = static_cast<int>(U(rng) * n);
    const int b = U(rng) < q(p.raw) ? a : static_cast<int>(U(rng) * n);
    p.same_surface = a == b;
    p.same_room = a / 2 == b / 2;  // surfaces 2r, 2r + 1 are in room r
    out.push_back(p);
  }
  return out;
}

bool NonDecreasing(const std::vector<double>& v) {
  for (size_t i = 1; i < v.size(); ++i)
    if (v[i] < v[i - 1]) return false;
  return true;
}

TEST(ColocationFit, NoSignalFitsZeroEverywhere) {
  for (int n : {8, 16, 32}) {
    const auto pairs = Toy(
        200000, n, [](double) { return 0.0; }, 11 + n);
    const ColocationMap m = FitColocation(pairs);
    for (size_t i = 0; i < m.raw.size(); ++i) {
      EXPECT_NEAR(m.surface[i], 0.0, 0.02) << "n=" << n << " knot " << i;
      EXPECT_NEAR(m.room[i], 0.0, 0.02) << "n=" << n << " knot " << i;
    }
    EXPECT_NEAR(SameSurfaceAuc(pairs), 0.5, 0.01);
  }
}

TEST(ColocationFit, APerfectPredictorFitsTheCap) {
  // raw > 0: always the same surface; raw <= 0: independent.
  const auto pairs = Toy(
      100000, 16, [](double r) { return r > 0 ? 1.0 : 0.0; }, 5);
  const ColocationMap m = FitColocation(pairs);
  EXPECT_NEAR(m.Surface(0.9), 0.9, 1e-12);  // capped at c = 0.9
  EXPECT_NEAR(m.Room(0.9), 0.9, 1e-12);
  EXPECT_NEAR(m.Surface(-0.9), 0.0, 0.02);
  EXPECT_TRUE(NonDecreasing(m.surface));
  EXPECT_TRUE(NonDecreasing(m.room));
  EXPECT_GT(SameSurfaceAuc(pairs), 0.9);
}

TEST(ColocationFit, AMixtureFitsItsWeightAtBothLevels) {
  // P(same surface) = q + (1 - q) / n exactly the model's form: the fit returns q, at the
  // room level too (same surface implies same room; P(same room) = q + (1 - q) / rooms).
  const auto q = [](double r) { return 0.3 * (r + 1.0) / 2.0; };  // 0 .. 0.3, increasing
  const auto pairs = Toy(400000, 8, q, 9);
  const ColocationMap m = FitColocation(pairs);
  for (double r : {-0.8, -0.3, 0.2, 0.7}) {
    EXPECT_NEAR(m.Surface(r), q(r), 0.02) << r;
    EXPECT_NEAR(m.Room(r), q(r), 0.03) << r;
  }
  EXPECT_TRUE(NonDecreasing(m.surface));
}

TEST(ColocationFit, NegativeOnlyWhereTheDataShowIt) {
  // Repulsion: pairs with raw < -0.5 are never on the same surface (sim' = -1/(n-1) for n = 8:
  // P(same) 0 instead of 1/8, estimate (0 - 1/8)/(7/8) = -1/7).
  core::Rng rng(3);
  std::vector<PairSample> pairs = Toy(
      200000, 8, [](double) { return 0.0; }, 4);
  for (auto& p : pairs)
    if (p.raw < -0.5) p.same_surface = false;
  const ColocationMap m = FitColocation(pairs);
  EXPECT_NEAR(m.Surface(-0.9), -1.0 / 7.0, 0.02);
  EXPECT_NEAR(m.Surface(0.5), 0.0, 0.02);
  // Few pairs: the same negative mean is not significant and becomes 0.
  std::vector<PairSample> few(pairs.begin(), pairs.begin() + 400);
  const ColocationMap f = FitColocation(few);
  for (double v : f.surface) EXPECT_GE(v, f.surface.front());
  EXPECT_TRUE(NonDecreasing(f.surface));
}

TEST(ColocationMap, YamlRoundTripAndErrorsNameTheKey) {
  const auto pairs = Toy(
      20000, 8, [](double r) { return r > 0.5 ? 0.5 : 0.0; }, 2);
  const ColocationMap m = FitColocation(pairs);
  const ColocationMap back = ColocationMap::Parse(m.ToYaml("fitted by a test"), "m.yaml");
  ASSERT_EQ(back.raw.size(), m.raw.size());
  for (size_t i = 0; i < m.raw.size(); ++i) {
    EXPECT_NEAR(back.raw[i], m.raw[i], 1e-5);
    EXPECT_NEAR(back.surface[i], m.surface[i], 1e-5);
  }
  try {
    ColocationMap::Parse("source: x\nraw: [0, 1]\nsurface: [0.5, 0.1]\nroom: [0, 0]\n", "m.yaml");
    FAIL();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml: sim' decreases at knot 1"), std::string::npos)
        << e.what();
  }
  try {
    ColocationMap::Parse("source: x\nraw: [0, 1]\nsurface: [0, 1.5]\nroom: [0, 0]\n", "m.yaml");
    FAIL();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'surface'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ColocationMap::Load("/nonexistent/map.yaml"), core::ConfigError);
}

TEST(ColocationMap, TheEstimatorUsesTheSurfaceAndRoomLevels) {
  // A map with sim' 0 at the surface level and 0.8 at the room level: a banana seen on the
  // kitchen table moves the room belief (as for sim 0.8 in hand_worked_test: 0.892) and
  // leaves the surfaces within the living room alone.
  const std::string path = std::string(COCO_BINARY_DIR) + "/test_colocation_map.yaml";
  ColocationMap m;
  m.source = "test";
  m.raw = {0.0, 1.0};
  m.surface = {0.0, 0.0};
  m.room = {0.8, 0.8};
  core::WriteFileAtomic(path, m.ToYaml());
  const core::Household h = test::TwoRoomHouse();
  core::CameraConfig cam;
  test::AnalyticVisibility vis(h, cam);
  EstimatorConfig cfg;
  cfg.method = "comodel";
  cfg.similarity_transform = "calibrated";
  cfg.colocation_map = path;
  Estimator est(h, cfg, cam, &vis, 1);
  SemanticInputs in;
  in.similarity[{"apple", "banana"}] = 0.5;
  in.toggle["banana"] = 0.0;
  est.Initialize({"apple"}, in);
  core::Observation obs;
  obs.command_id = 1;
  obs.camera.position = {-5, -5, 1.1};  // looking away: only the banana's evidence
  core::Detection banana;
  banana.object_class = "banana";
  banana.surface = "table";
  banana.position = {7.5, 2.5, 0.74};
  obs.detections.push_back(banana);
  est.Update(obs);
  const auto b = est.Export().objects[0];
  EXPECT_NEAR(b.room_prob[1], 0.892, 1e-9);
  EXPECT_NEAR(b.surface_given_room[0], 0.5, 1e-9);
  cfg.colocation_map = "/nonexistent/map.yaml";
  EXPECT_THROW(Estimator(h, cfg, cam, &vis, 1), core::ConfigError);
}

}  // namespace
}  // namespace coco::estimator
