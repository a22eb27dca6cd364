// The pairs coco_fit_colocation fits on: every pair of a household, right flags, and never a
// class outside the allowed split (a test object's annotations must not reach the fit).
#include "coco/colocation_fit/colocation_pairs.h"

#include <gtest/gtest.h>

#include <map>

namespace coco::colocation_fit {
namespace {

const generator::GeneratorData& Data() {
  static const generator::GeneratorData d = [] {
    generator::GeneratorConfig c;
    c.housekeep_csv = std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/housekeep_rankings.csv";
    c.splits_yaml = std::string(COCO_SOURCE_DIR) + "/../shared/housekeep/splits.yaml";
    return generator::LoadGeneratorData(c);
  }();
  return d;
}

TEST(ColocationPairs, TrainHouseholdsNeverShowATestOrValObject) {
  generator::GeneratorConfig cfg;
  cfg.object_split = "train";
  cfg.target_split = "train";
  PairOptions o;
  o.layouts = {"4r8s", "8r32s"};
  o.households = 5;
  for (const auto& c : Data().splits->train) o.allowed.insert(c);
  std::set<std::string> looked_up, seen;
  const auto pairs = CollectPairs(
      Data(), cfg, o,
      [&](const std::string& a, const std::string& b) {
        looked_up.insert(a);
        looked_up.insert(b);
        return 0.0;
      },
      &seen);
  EXPECT_GT(pairs.size(), 1000u);
  for (const auto& c : looked_up) EXPECT_EQ(Data().splits->SplitOf(c), "train") << c;
  // And the households themselves hold train objects only (the generator's object_split).
  for (int i = 0; i < 5; ++i) {
    const auto h = generator::Generate(Data().model, Data().Splits(), cfg,
                                       generator::LayoutSpec::Parse("6r24s"), 100 + i);
    for (const auto& obj : h.objects)
      EXPECT_EQ(Data().splits->SplitOf(obj.cls), "train") << obj.cls;
  }
}

TEST(ColocationPairs, EveryPairOfAHouseholdOnceWithItsFlags) {
  generator::GeneratorConfig cfg;
  PairOptions o;
  o.layouts = {"4r8s"};
  o.households = 1;
  o.seed = 7;
  int calls = 0;
  const auto pairs = CollectPairs(Data(), cfg, o, [&](const std::string& a, const std::string& b) {
    ++calls;
    return a < b ? 0.25 : -1.0;  // called with the classes in order
  });
  const auto h =
      generator::Generate(Data().model, Data().Splits(), cfg, generator::LayoutSpec::Parse("4r8s"),
                          core::DeriveSeed(7, "colocation/4r8s:0"));
  size_t expect = 0, same_surface = 0;
  std::set<std::pair<std::string, std::string>> classes;
  for (size_t a = 0; a < h.objects.size(); ++a)
    for (size_t b = a + 1; b < h.objects.size(); ++b) {
      if (h.objects[a].cls == h.objects[b].cls) continue;
      ++expect;
      same_surface += h.objects[a].surface == h.objects[b].surface;
      classes.insert(std::minmax(h.objects[a].cls, h.objects[b].cls));
    }
  ASSERT_EQ(pairs.size(), expect);
  size_t got_same = 0;
  for (const auto& p : pairs) {
    got_same += p.same_surface;
    EXPECT_DOUBLE_EQ(p.raw, 0.25);
    EXPECT_EQ(p.surfaces, 8);
    EXPECT_EQ(p.rooms, 4);
    if (p.same_surface) {
      EXPECT_TRUE(p.same_room);
    }
  }
  EXPECT_EQ(got_same, same_surface);
  EXPECT_EQ(same_surface, 8u * 3u);  // three distinct classes per surface: 3 pairs each
  EXPECT_EQ(calls, static_cast<int>(classes.size()));  // memoised per class pair
}

}  // namespace
}  // namespace coco::colocation_fit
