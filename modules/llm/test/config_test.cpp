#include <gtest/gtest.h>

#include "coco/core/config.h"
#include "coco/llm/config.h"

namespace coco::llm {
namespace {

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
