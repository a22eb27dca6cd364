// The prior's data part (prior.source, docs/priors.md): the base rate and the few-shot
// examples come from the train objects' annotations only; the product prior's algebra.
#include "coco/llm/prior_data.h"

#include <gtest/gtest.h>

#include <cmath>

#include "coco/llm/gateway.h"

namespace coco::llm {
namespace {

// Three objects in a kitchen of three receptacles, one annotator: a and b (train) like the
// counter, c (not train) likes the sink.
std::string Csv(int c_sink_label) {
  return "object,room,receptacle,a0\n"
         "a,kitchen,counter,1\na,kitchen,sink,2\na,kitchen,fridge,-1\n"
         "a,bathroom,sink,1\na,bathroom,bathtub,-1\n"
         "b,kitchen,counter,1\nb,kitchen,sink,-1\nb,kitchen,fridge,2\n"
         "b,bathroom,sink,-1\nb,bathroom,bathtub,1\n"
         "c,kitchen,counter,-1\nc,kitchen,sink," +
         std::to_string(c_sink_label) +
         "\nc,kitchen,fridge,-1\nc,bathroom,sink,1\nc,bathroom,bathtub,-1\n";
}

TEST(PriorData, TheBaseRateReadsTrainObjectsOnly) {
  const auto m1 =
      housekeep::PlacementModel::Parse(Csv(1), "t.csv", housekeep::Normalisation::kPositive);
  const auto m2 =
      housekeep::PlacementModel::Parse(Csv(-1), "t.csv", housekeep::Normalisation::kPositive);
  const PriorData d1(m1, {"a", "b"}), d2(m2, {"a", "b"});
  const std::vector<std::string> opts = {"counter in kitchen", "sink in kitchen",
                                         "fridge in kitchen"};
  // Positive weights (N = 3, A = 1): a counter 1, sink 2/3, fridge 0; b counter 1, sink 0,
  // fridge 2/3. Means: counter 1, sink 1/3, fridge 1/3 -> 0.6, 0.2, 0.2.
  const auto p = d1.SurfaceBaseRate(opts);
  EXPECT_NEAR(p[0], 0.6, 1e-12);
  EXPECT_NEAR(p[1], 0.2, 1e-12);
  EXPECT_NEAR(p[2], 0.2, 1e-12);
  // c's own annotations changed; the base rate did not.
  EXPECT_EQ(d2.SurfaceBaseRate(opts), p);
  EXPECT_EQ(d2.RoomBaseRate({"kitchen", "bathroom"}), d1.RoomBaseRate({"kitchen", "bathroom"}));
  // Rooms: a kitchen mean (1 + 2/3 + 0) / 3 = 5/9, bathroom (1 + 0) / 2 = 1/2; b kitchen 5/9,
  // bathroom 1/2 -> 10/19, 9/19.
  const auto r = d1.RoomBaseRate({"kitchen", "bathroom"});
  EXPECT_NEAR(r[0], 10.0 / 19.0, 1e-12);
  // An option the data do not know gets the mean of the known ones.
  const auto u = d1.SurfaceBaseRate({"counter in kitchen", "trampoline in kitchen"});
  EXPECT_NEAR(u[0], 1.0 / (1.0 + 1.0), 1e-12);
  EXPECT_EQ(d1.objects(), (std::vector<std::string>{"a", "b"}));
}

TEST(PriorData, FewShotExamplesNeverContainTheAskedObject) {
  const auto m =
      housekeep::PlacementModel::Parse(Csv(1), "t.csv", housekeep::Normalisation::kPositive);
  const PriorData d(m, {"a", "b", "c"});
  for (uint64_t seed = 0; seed < 20; ++seed)
    for (const std::string asked : {"a", "b", "c"}) {
      const auto ex = d.Examples("kitchen", 2, seed, asked);
      EXPECT_EQ(ex.size(), 2u);
      for (const auto& e : ex) EXPECT_NE(e.object, asked) << "seed " << seed;
      for (const auto& e : d.Examples("", 3, seed, asked)) EXPECT_NE(e.object, asked);
    }
  // The answer is the object's human-preferred receptacle of that room.
  for (const auto& e : d.Examples("kitchen", 3, 1, "x"))
    EXPECT_EQ(e.answer, e.object == "c" ? "sink" : "counter") << e.object;
  // The same examples for every asked object of one room (the prompt prefix repeats).
  EXPECT_EQ(d.Examples("bathroom", 1, 5, "zzz")[0].object,
            d.Examples("bathroom", 1, 5, "yyy")[0].object);
}

TEST(ProductPrior, NormalisedAndTheModelWhenTheBaseRateIsUniform) {
  const std::vector<double> model = {0.7, 0.2, 0.1}, uniform(3, 1.0 / 3), base = {0.2, 0.5, 0.3};
  for (double beta : {0.0, 0.5, 2.0}) {
    const auto p = ProductPrior(model, uniform, 1.0, beta);
    for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(p[i], model[i], 1e-12);
  }
  // By hand: 0.7^0.5 0.2 : 0.2^0.5 0.5 : 0.1^0.5 0.3 = 0.16733 : 0.22361 : 0.09487.
  const auto p = ProductPrior(model, base, 0.5, 1.0);
  const double a = std::sqrt(0.7) * 0.2, b = std::sqrt(0.2) * 0.5, c = std::sqrt(0.1) * 0.3;
  EXPECT_NEAR(p[0], a / (a + b + c), 1e-12);
  EXPECT_NEAR(p[1], b / (a + b + c), 1e-12);
  EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-12);
  EXPECT_THROW(ProductPrior(model, {0.5, 0.5}, 1, 1), std::invalid_argument);
}

TEST(PriorData, TheGatewaysBaseRatePriorNeedsNoServer) {
  LlmConfig c;  // the repository's defaults: prior data from ../shared/housekeep
  c.prior.source = "base_rate";
  c.cache_path = "";
  c.completions_base_url = "http://127.0.0.1:9/v1";  // nothing listens: never asked
  Gateway gw(c);
  const Reply r = gw.Prior(PriorKind::kSurface, "apple",
                           {"toilet in bathroom", "counter in kitchen", "table in kitchen"});
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_EQ(r.http_calls, 0);
  EXPECT_LT(r.distribution[0], r.distribution[1]);  // things sit on counters, not on toilets
  EXPECT_NEAR(r.distribution[0] + r.distribution[1] + r.distribution[2], 1.0, 1e-12);
  // With the model down, model_x_base_rate falls back to the base rate (a fallback reply).
  c.prior.source = "model_x_base_rate";
  c.max_retries = 0;
  c.connect_timeout_s = 0.2;
  Gateway down(c);
  const Reply f = down.Prior(PriorKind::kSurface, "apple",
                             {"toilet in bathroom", "counter in kitchen", "table in kitchen"});
  EXPECT_FALSE(f.ok());
  for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(f.distribution[i], r.distribution[i], 1e-12);
}

}  // namespace
}  // namespace coco::llm
