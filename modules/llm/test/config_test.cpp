#include <gtest/gtest.h>

#include "coco/core/config.h"
#include "coco/llm/config.h"

namespace coco::llm {
namespace {

TEST(LlmConfig, RepoConfigEqualsStructDefaults) {
  const LlmConfig file = LoadLlmConfig(std::string(COCO_SOURCE_DIR) + "/config/coco.yaml");
  const LlmConfig d;
  EXPECT_EQ(file.completions_base_url, d.completions_base_url);
  EXPECT_EQ(file.embeddings_base_url, d.embeddings_base_url);
  EXPECT_EQ(file.model, d.model);
  EXPECT_EQ(file.prior_mode, d.prior_mode);
  EXPECT_EQ(file.mcqa_orders, d.mcqa_orders);
  EXPECT_EQ(file.cloze_logprobs, d.cloze_logprobs);
  EXPECT_EQ(file.cloze_max_tokens, d.cloze_max_tokens);
  EXPECT_EQ(file.toggle_mode, d.toggle_mode);
  EXPECT_EQ(file.toggle_spread_classes, d.toggle_spread_classes);
  EXPECT_EQ(file.cache_path, d.cache_path);
  EXPECT_EQ(file.api_key_env, d.api_key_env);
  EXPECT_EQ(file.cloze_temperature, d.cloze_temperature);
  EXPECT_EQ(file.similarity_source, d.similarity_source);
  EXPECT_EQ(file.toggle_top_logprobs, d.toggle_top_logprobs);
  EXPECT_EQ(file.embedding_temperature, d.embedding_temperature);
  EXPECT_EQ(file.prior_source, d.prior_source);
  EXPECT_EQ(file.prior_examples, d.prior_examples);
  EXPECT_EQ(file.cloze_calibrate, d.cloze_calibrate);
  EXPECT_EQ(file.prior_room_weights, d.prior_room_weights);
  EXPECT_EQ(file.prior_surface_weights, d.prior_surface_weights);
  EXPECT_EQ(file.prior_data_csv, d.prior_data_csv);
  EXPECT_EQ(file.prior_data_splits, d.prior_data_splits);
  EXPECT_EQ(file.prior_data_split, d.prior_data_split);
  EXPECT_EQ(file.prior_data_normalisation, d.prior_data_normalisation);
}

TEST(LlmConfig, UnknownKeyAndBadValueAreNamed) {
  auto root = core::ConfigReader::FromString("llm:\n  modle: x\n", "t.yaml");
  LlmConfig c;
  try {
    core::ReadSection(root, "llm", &c);
    FAIL();
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("llm.modle"), std::string::npos) << e.what();
  }
  auto root2 = core::ConfigReader::FromString("llm:\n  prior_mode: guess\n", "t.yaml");
  EXPECT_THROW(core::ReadSection(root2, "llm", &c), core::ConfigError);
  LlmConfig bad;
  bad.completions_base_url = "127.0.0.1:8080";
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

}  // namespace
}  // namespace coco::llm
