// libFuzzer target: parsing of OpenAI-API replies (both logprob forms, text, embeddings).
// Any body yields a ParseResult; nothing may throw or crash.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "coco/llm/openai.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string body(reinterpret_cast<const char*>(data), size);
  std::vector<coco::llm::TopLogprobs> positions;
  (void)coco::llm::ParseTopLogprobs(body, &positions);
  std::string text;
  (void)coco::llm::ParseText(body, &text);
  std::vector<float> vec;
  (void)coco::llm::ParseEmbedding(body, &vec);
  return 0;
}
