#include "coco/llm/openai.h"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace coco::llm {
namespace {

using nlohmann::json;

ParseResult Fail(ParseStatus s, std::string why) { return {s, std::move(why)}; }

// Parses and checks the common envelope: valid JSON object, no "error" member, choices[0].
ParseResult Envelope(const std::string& body, json* j, const char* list = "choices") {
  try {
    *j = json::parse(body);
  } catch (const std::exception& e) {
    return Fail(ParseStatus::kMalformedJson, std::string("malformed JSON in reply: ") + e.what());
  }
  if (!j->is_object()) return Fail(ParseStatus::kMalformedJson, "reply is not a JSON object");
  if (j->contains("error")) {
    const json& e = (*j)["error"];
    std::string msg = e.is_object() && e.contains("message") && e["message"].is_string()
                          ? e["message"].get<std::string>()
                          : e.dump();
    return Fail(ParseStatus::kApiError, "server error: " + msg.substr(0, 200));
  }
  if (!j->contains(list) || !(*j)[list].is_array() || (*j)[list].empty())
    return Fail(ParseStatus::kMissingField, std::string("reply has no '") + list + "[0]'");
  return {};
}

bool ReadLp(const json& v, double* lp) {
  if (!v.is_number()) return false;
  *lp = v.get<double>();
  return true;
}

}  // namespace

ParseResult ParseTopLogprobs(const std::string& body, std::vector<TopLogprobs>* positions) {
  positions->clear();
  json j;
  if (auto r = Envelope(body, &j); !r.ok()) return r;
  const json& c0 = j["choices"][0];
  if (!c0.is_object() || !c0.contains("logprobs") || !c0["logprobs"].is_object())
    return Fail(ParseStatus::kMissingField, "no logprobs in reply (choices[0].logprobs)");
  const json& lp = c0["logprobs"];
  if (lp.contains("content") && lp["content"].is_array()) {
    for (const json& pos : lp["content"]) {
      if (!pos.is_object())
        return Fail(ParseStatus::kMissingField, "logprobs.content[] not objects");
      TopLogprobs top;
      if (pos.contains("top_logprobs") && pos["top_logprobs"].is_array()) {
        for (const json& t : pos["top_logprobs"]) {
          TokenLogprob tl;
          if (!t.is_object() || !t.contains("token") || !t["token"].is_string() ||
              !t.contains("logprob") || !ReadLp(t["logprob"], &tl.logprob))
            return Fail(ParseStatus::kMissingField,
                        "logprobs.content[].top_logprobs[] lacks token/logprob");
          tl.token = t["token"].get<std::string>();
          top.push_back(std::move(tl));
        }
      }
      if (top.empty() && pos.contains("token") && pos["token"].is_string()) {
        TokenLogprob tl;
        if (pos.contains("logprob") && ReadLp(pos["logprob"], &tl.logprob)) {
          tl.token = pos["token"].get<std::string>();
          top.push_back(std::move(tl));
        }
      }
      positions->push_back(std::move(top));
    }
  } else if (lp.contains("top_logprobs") && lp["top_logprobs"].is_array()) {
    for (const json& pos : lp["top_logprobs"]) {
      TopLogprobs top;
      if (pos.is_object()) {
        for (auto it = pos.begin(); it != pos.end(); ++it) {
          TokenLogprob tl;
          if (!ReadLp(it.value(), &tl.logprob))
            return Fail(ParseStatus::kMissingField, "logprobs.top_logprobs values not numbers");
          tl.token = it.key();
          top.push_back(std::move(tl));
        }
      }
      std::stable_sort(top.begin(), top.end(), [](const TokenLogprob& a, const TokenLogprob& b) {
        return a.logprob > b.logprob;
      });
      positions->push_back(std::move(top));
    }
  } else {
    return Fail(ParseStatus::kMissingField,
                "no logprobs in reply (neither logprobs.content nor logprobs.top_logprobs)");
  }
  if (positions->empty() || (*positions)[0].empty())
    return Fail(ParseStatus::kMissingField, "no logprobs in reply (empty list)");
  return {};
}

ParseResult ParseText(const std::string& body, std::string* text) {
  json j;
  if (auto r = Envelope(body, &j); !r.ok()) return r;
  const json& c0 = j["choices"][0];
  if (c0.contains("message") && c0["message"].is_object() && c0["message"].contains("content") &&
      c0["message"]["content"].is_string()) {
    *text = c0["message"]["content"].get<std::string>();
    return {};
  }
  if (c0.contains("text") && c0["text"].is_string()) {
    *text = c0["text"].get<std::string>();
    return {};
  }
  return Fail(ParseStatus::kMissingField, "reply has neither choices[0].message.content nor .text");
}

ParseResult ParseEmbedding(const std::string& body, std::vector<float>* vec) {
  vec->clear();
  json j;
  if (auto r = Envelope(body, &j, "data"); !r.ok()) return r;
  const json& d0 = j["data"][0];
  if (!d0.is_object() || !d0.contains("embedding") || !d0["embedding"].is_array() ||
      d0["embedding"].empty())
    return Fail(ParseStatus::kMissingField, "reply has no data[0].embedding");
  for (const json& v : d0["embedding"]) {
    if (!v.is_number())
      return Fail(ParseStatus::kMissingField, "data[0].embedding has non-numbers");
    vec->push_back(v.get<float>());
  }
  return {};
}

}  // namespace coco::llm
