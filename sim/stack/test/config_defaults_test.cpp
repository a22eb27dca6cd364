// The defaults are written down once: in the config structs. config/coco.yaml lists every key
// with the same value (its header says so), and this test proves it key by key from the
// readers themselves (a recording ConfigReader, core::ConfigRecord), so a key added to a struct
// and not to the file, or a default changed in one place only, fails here by name.
#include <gtest/gtest.h>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/generator/generator.h"
#include "coco/render/render.h"
#include "coco/stack/in_process.h"

namespace coco::stack {
namespace {

const std::string kRepoConfig = std::string(COCO_SOURCE_DIR) + "/config/coco.yaml";

std::string RepoText() {
  std::string text;
  if (!core::ReadFile(kRepoConfig, &text)) ADD_FAILURE() << "cannot read " << kRepoConfig;
  return text;
}

// Every reader of every section of config/coco.yaml, recording what it read.
std::shared_ptr<core::ConfigRecord> ReadEverything(core::ConfigReader root) {
  auto record = std::make_shared<core::ConfigRecord>();
  root.Record(record);
  StackConfig stack;
  stack.Read(root);
  generator::GeneratorConfig generator;
  core::ReadSection(root, "generator", &generator);
  render::RenderOptions render;
  core::ReadSection(root, "render", &render);
  root.FinishSections(core::KnownConfigSections());
  return record;
}

// Keys whose value differs between two records, or that only one has.
std::vector<std::string> Differences(const core::ConfigRecord& a, const core::ConfigRecord& b) {
  std::vector<std::string> out;
  for (const auto& e : a.entries) {
    const auto* o = b.Find(e.key);
    if (!o)
      out.push_back(e.key + " (only in the first)");
    else if (o->value != e.value)
      out.push_back(e.key + ": " + e.value + " vs " + o->value);
  }
  for (const auto& e : b.entries)
    if (!a.Find(e.key)) out.push_back(e.key + " (only in the second)");
  return out;
}

TEST(ConfigDefaults, RepositoryConfigWritesEveryKeyWithItsStructDefault) {
  const auto defaults = ReadEverything(core::ConfigReader::FromFiles({}));
  const auto repo = ReadEverything(core::ConfigReader::FromFile(kRepoConfig));
  ASSERT_GT(defaults->entries.size(), 150u) << "the readers read too few keys to be all of them";
  for (const auto& e : repo->entries) {
    EXPECT_FALSE(e.where.empty()) << e.key << " is read but not written in config/coco.yaml "
                                  << "(add it with its default " << e.value << ")";
    const auto* d = defaults->Find(e.key);
    ASSERT_NE(d, nullptr) << e.key;
    EXPECT_EQ(e.value, d->value) << e.key << ": config/coco.yaml (" << e.where << ") says "
                                 << e.value << ", the struct default is " << d->value;
  }
  EXPECT_EQ(Differences(*defaults, *repo), std::vector<std::string>{});
}

TEST(ConfigDefaults, OneChangedValueIsFoundByName) {
  // The comparison above can fail: an overlay changing one key shows that key and no other.
  const std::string base = RepoText();
  const auto repo = ReadEverything(core::ConfigReader::FromFile(kRepoConfig));
  const auto changed = ReadEverything(core::ConfigReader::FromStrings(
      {{"config/coco.yaml", base}, {"lab.yaml", "detect_cost:\n  c_a: 4.5\n"}}));
  EXPECT_EQ(Differences(*repo, *changed), std::vector<std::string>{"detect_cost.c_a: 8 vs 4.5"});
  const auto* e = changed->Find("detect_cost.c_a");
  ASSERT_NE(e, nullptr);
  EXPECT_EQ(e->where.rfind("lab.yaml:2:", 0), 0u) << e->where;
}

TEST(ConfigDefaults, DetectCostIsOneValueForPlannerAndEstimator) {
  // Changing c_a is one edit in one file: both modules see it.
  const auto cfg = StackConfig::Load(std::vector<std::string>{kRepoConfig});
  EXPECT_EQ(cfg.planner.detect_cost.c_a, cfg.detect_cost.c_a);
  EXPECT_EQ(cfg.estimator.detect_cost.c_a, cfg.detect_cost.c_a);
  auto root = core::ConfigReader::FromStrings(
      {{"config/coco.yaml", RepoText()}, {"lab.yaml", "detect_cost:\n  c_a: 3.0\n  max: 50\n"}});
  StackConfig lab;
  lab.Read(root);
  EXPECT_EQ(lab.planner.detect_cost.c_a, 3.0);
  EXPECT_EQ(lab.estimator.detect_cost.c_a, 3.0);
  EXPECT_EQ(lab.planner.detect_cost.max, 50.0);
  EXPECT_EQ(lab.estimator.detect_cost.max, 50.0);
}

}  // namespace
}  // namespace coco::stack
