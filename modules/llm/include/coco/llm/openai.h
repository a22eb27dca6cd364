// Reply parsing for the OpenAI HTTP API, pure functions (no network).
//
// Top logprobs come in two shapes, both accepted:
//  * the old completions form: choices[0].logprobs.top_logprobs = [ {"tok": lp, ...}, ... ]
//  * the content form (chat, and llama-server even on /v1/completions):
//    choices[0].logprobs.content = [ {token, logprob, top_logprobs: [{token, logprob}, ...]}, ...]
#pragma once

#include <string>
#include <vector>

namespace coco::llm {

struct TokenLogprob {
  std::string token;
  double logprob = 0;  ///< natural log
};
/// The candidates for one generated position, best first.
using TopLogprobs = std::vector<TokenLogprob>;

enum class ParseStatus { kOk, kMalformedJson, kApiError, kMissingField };

struct ParseResult {
  ParseStatus status = ParseStatus::kOk;
  std::string reason;  ///< "" when ok
  bool ok() const { return status == ParseStatus::kOk; }
};

/// Per generated position, the top logprobs (the sampled token is included if the server only
/// gives it). Fails with kMissingField "no logprobs in reply" if absent.
ParseResult ParseTopLogprobs(const std::string& body, std::vector<TopLogprobs>* positions);
/// choices[0].message.content (chat) or choices[0].text (completions).
ParseResult ParseText(const std::string& body, std::string* text);
/// data[0].embedding.
ParseResult ParseEmbedding(const std::string& body, std::vector<float>* vec);

}  // namespace coco::llm
