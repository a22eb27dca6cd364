// Gateway: the toggler (Sec. III-B), object descriptions, embeddings and similarity
// (the co-location model's inputs).
#include "coco/llm/gateway.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "coco/core/util.h"
#include "coco/llm/cache.h"
#include "coco/llm/http_client.h"
#include "coco/llm/openai.h"
#include "coco/llm/prompts.h"
#include "coco/llm/scoring.h"

#include "gateway_detail.h"

namespace coco::llm {

using detail::ClassKey;
using detail::Error;
using nlohmann::json;

// ---------------------------------------------------------------- toggler

Reply Gateway::Toggle(const std::string& cls) {
  Reply r;
  if (cls.find_first_not_of(" \t") == std::string::npos) {
    ++errors_;
    return Error(r, "field 'object' is empty");
  }
  const std::string key = ClassKey(cls);
  bool listed = false;
  for (const std::string& c : cfg_.toggle_spread_classes) listed = listed || ClassKey(c) == key;
  const double list_value = listed ? 1.0 : 0.0;
  if (cfg_.toggle_mode == "list") {
    r.model = "config list (llm.toggle_spread_classes)";
    r.value = list_value;
    return r;
  }
  r.model = cfg_.model;
  json msgs = json::array({{{"role", "system"}, {"content", ToggleSystemPrompt()}},
                           {{"role", "user"}, {"content", ToggleUserPrompt(cls)}}});
  json req = {{"model", cfg_.model}, {"messages", msgs}, {"max_tokens", 1},
              {"temperature", 0.0},  {"logprobs", true}, {"top_logprobs", cfg_.toggle_top_logprobs},
              {"seed", cfg_.seed}};
  Tally t;
  CallResult c = Call(cfg_.completions_base_url, "chat/completions", req.dump());
  t.Note(c);
  t.Apply(&r);
  r.value = list_value;
  if (!c.ok) return Fallback(r, "toggle request failed: " + c.reason + " (value from config list)");
  std::vector<TopLogprobs> pos;
  ParseResult pr = ParseTopLogprobs(c.body, &pos);
  if (!pr.ok()) return Fallback(r, pr.reason + " (value from config list)");
  const double p = TrueProbability(pos[0]);
  if (p < 0)
    return Fallback(r, "neither True nor False among the top logprobs (value from config list)");
  r.value = p;
  return r;
}

// ---------------------------------------------------------------- descriptions, embeddings

Reply Gateway::Description(const std::string& object) {
  Reply r;
  r.model = cfg_.model;
  if (object.find_first_not_of(" \t") == std::string::npos) {
    ++errors_;
    return Error(r, "field 'object' is empty");
  }
  json msgs = json::array({{{"role", "user"}, {"content", DescriptionPrompt(object)}}});
  json req = {{"model", cfg_.model},
              {"messages", msgs},
              {"max_tokens", cfg_.description_max_tokens},
              {"temperature", 0.0},
              {"seed", cfg_.seed}};
  Tally t;
  CallResult c = Call(cfg_.completions_base_url, "chat/completions", req.dump());
  t.Note(c);
  t.Apply(&r);
  if (!c.ok) return Fallback(r, "description request failed: " + c.reason);
  ParseResult pr = ParseText(c.body, &r.text);
  if (!pr.ok()) return Fallback(r, pr.reason);
  if (r.text.find_first_not_of(" \n\t") == std::string::npos)
    return Fallback(r, "the model returned an empty description");
  return r;
}

Reply Gateway::Embedding(const std::string& text) {
  Reply r;
  r.model = cfg_.embedding_model;
  if (text.empty()) {
    ++errors_;
    return Error(r, "field 'object' (text to embed) is empty");
  }
  json req = {{"model", cfg_.embedding_model}, {"input", text}};
  Tally t;
  CallResult c = Call(cfg_.embeddings_base_url, "embeddings", req.dump());
  t.Note(c);
  t.Apply(&r);
  if (!c.ok) return Fallback(r, "embedding request failed: " + c.reason);
  ParseResult pr = ParseEmbedding(c.body, &r.vector);
  if (!pr.ok()) return Fallback(r, pr.reason);
  return r;
}

Reply Gateway::Similarity(const std::string& a, const std::string& b) {
  Reply r;
  r.model = cfg_.embedding_model;
  if (a.find_first_not_of(" \t") == std::string::npos) {
    ++errors_;
    return Error(r, "field 'object' is empty");
  }
  if (b.find_first_not_of(" \t") == std::string::npos) {
    ++errors_;
    return Error(r, "field 'other_object' is empty");
  }
  if (ClassKey(a) == ClassKey(b)) {
    r.value = 1.0;  // identical classes: the co-location model is the Kronecker delta
    r.cached = true;
    return r;
  }
  int calls = 0;
  bool cached = true;
  std::vector<float> vec[2];
  const std::string* names[2] = {&a, &b};
  for (int k = 0; k < 2; ++k) {
    std::string text = Humanize(*names[k]);
    if (cfg_.similarity_source == "description") {
      Reply d = Description(*names[k]);
      calls += d.http_calls;
      cached = cached && d.cached;
      if (!d.ok()) {
        r.http_calls = calls;
        r.cached = false;
        r.value = 0.0;
        return Fallback(r, "description of '" + *names[k] + "': " + d.reason);
      }
      text = d.text;
    }
    Reply e = Embedding(text);
    calls += e.http_calls;
    cached = cached && e.cached;
    if (!e.ok()) {
      r.http_calls = calls;
      r.cached = false;
      r.value = 0.0;
      return Fallback(r, "embedding of '" + *names[k] + "': " + e.reason);
    }
    vec[k] = std::move(e.vector);
  }
  r.http_calls = calls;
  r.cached = cached;
  if (vec[0].size() != vec[1].size()) {
    r.value = 0.0;
    return Fallback(r, "embeddings differ in dimension");
  }
  double dot = 0, na = 0, nb = 0;
  for (size_t i = 0; i < vec[0].size(); ++i) {
    dot += double(vec[0][i]) * vec[1][i];
    na += double(vec[0][i]) * vec[0][i];
    nb += double(vec[1][i]) * vec[1][i];
  }
  if (na <= 0 || nb <= 0) {
    r.value = 0.0;
    return Fallback(r, "zero embedding vector");
  }
  r.value = std::clamp(dot / std::sqrt(na * nb), -1.0, 1.0);
  return r;
}

}  // namespace coco::llm
