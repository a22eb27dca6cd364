#include <gtest/gtest.h>

#include "coco/llm/openai.h"

namespace coco::llm {
namespace {

// llama-server's /v1/completions reply (content form), trimmed from a real reply.
const char* kContentForm = R"({"choices":[{"text":" kitchen","index":0,"logprobs":{"content":[
  {"id":15012,"token":" kitchen","bytes":[32,107],"logprob":-0.9,
   "top_logprobs":[{"id":15012,"token":" kitchen","bytes":[32],"logprob":-0.9},
                   {"id":8043,"token":" bathroom","bytes":[32],"logprob":-2.1}]}]},
  "finish_reason":"length"}],"model":"gemma","object":"text_completion"})";

// The old OpenAI completions form (also llama-cpp-python's).
const char* kDictForm = R"({"choices":[{"text":" kitchen","index":0,"logprobs":{
  "tokens":[" kitchen"],"token_logprobs":[-0.9],"top_logprobs":[{" bathroom":-2.1," kitchen":-0.9}],
  "text_offset":[0]},"finish_reason":"length"}]})";

// Chat form (OpenAI /v1/chat/completions with logprobs: true, top_logprobs: 2).
const char* kChatForm = R"({"choices":[{"index":0,"message":{"role":"assistant","content":"A"},
  "logprobs":{"content":[{"token":"A","logprob":-0.1,"bytes":[65],
   "top_logprobs":[{"token":"A","logprob":-0.1,"bytes":[65]},{"token":"B","logprob":-2.4,"bytes":[66]}]}]},
  "finish_reason":"length"}]})";

TEST(Parse, ContentForm) {
  std::vector<TopLogprobs> pos;
  ASSERT_TRUE(ParseTopLogprobs(kContentForm, &pos).ok());
  ASSERT_EQ(pos.size(), 1u);
  ASSERT_EQ(pos[0].size(), 2u);
  EXPECT_EQ(pos[0][0].token, " kitchen");
  EXPECT_DOUBLE_EQ(pos[0][0].logprob, -0.9);
  EXPECT_EQ(pos[0][1].token, " bathroom");
  EXPECT_DOUBLE_EQ(pos[0][1].logprob, -2.1);
}

TEST(Parse, DictFormIsSortedBestFirst) {
  std::vector<TopLogprobs> pos;
  ASSERT_TRUE(ParseTopLogprobs(kDictForm, &pos).ok());
  ASSERT_EQ(pos[0].size(), 2u);
  EXPECT_EQ(pos[0][0].token, " kitchen");
  EXPECT_DOUBLE_EQ(pos[0][0].logprob, -0.9);
  EXPECT_EQ(pos[0][1].token, " bathroom");
}

TEST(Parse, ChatFormAndText) {
  std::vector<TopLogprobs> pos;
  ASSERT_TRUE(ParseTopLogprobs(kChatForm, &pos).ok());
  EXPECT_EQ(pos[0][1].token, "B");
  EXPECT_DOUBLE_EQ(pos[0][1].logprob, -2.4);
  std::string text;
  ASSERT_TRUE(ParseText(kChatForm, &text).ok());
  EXPECT_EQ(text, "A");
  ASSERT_TRUE(ParseText(kDictForm, &text).ok());
  EXPECT_EQ(text, " kitchen");
}

TEST(Parse, FailuresSayWhy) {
  std::vector<TopLogprobs> pos;
  ParseResult r = ParseTopLogprobs("{not json", &pos);
  EXPECT_EQ(r.status, ParseStatus::kMalformedJson);
  EXPECT_NE(r.reason.find("malformed JSON"), std::string::npos);
  r = ParseTopLogprobs(R"({"choices":[{"text":"A"}]})", &pos);
  EXPECT_EQ(r.status, ParseStatus::kMissingField);
  EXPECT_NE(r.reason.find("no logprobs"), std::string::npos);
  r = ParseTopLogprobs(R"({"error":{"message":"model not loaded"}})", &pos);
  EXPECT_EQ(r.status, ParseStatus::kApiError);
  EXPECT_NE(r.reason.find("model not loaded"), std::string::npos);
  r = ParseTopLogprobs(R"({"choices":[]})", &pos);
  EXPECT_EQ(r.status, ParseStatus::kMissingField);
}

TEST(Parse, Embedding) {
  std::vector<float> v;
  ASSERT_TRUE(ParseEmbedding(R"({"data":[{"embedding":[0.5,-0.25,1]}]})", &v).ok());
  ASSERT_EQ(v.size(), 3u);
  EXPECT_FLOAT_EQ(v[1], -0.25f);
  EXPECT_FALSE(ParseEmbedding(R"({"data":[{"embedding":[]}]})", &v).ok());
  EXPECT_FALSE(ParseEmbedding(R"({"object":"list"})", &v).ok());
}

}  // namespace
}  // namespace coco::llm

#include <cstdlib>

#include "coco/llm/http_client.h"

namespace coco::llm {
namespace {

TEST(HttpClient, KeyIsScrubbedFromErrorText) {
  setenv("COCO_LLM_UNIT_KEY", "sk-unit-XYZ-987", 1);
  HttpConfig c;
  c.api_key_env = "COCO_LLM_UNIT_KEY";
  c.connect_timeout_s = 0.5;
  HttpClient http(c);
  EXPECT_TRUE(http.has_api_key());
  EXPECT_EQ(http.Scrub("bad key sk-unit-XYZ-987, again sk-unit-XYZ-987"), "bad key ***, again ***");
  // A URL that contains the key (a user mistake) is scrubbed from the transport error too.
  HttpResponse r = http.PostJson("http://127.0.0.1:9/v1/sk-unit-XYZ-987", "{}");
  EXPECT_NE(r.status, HttpStatus::kOk);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_EQ(r.reason.find("sk-unit-XYZ-987"), std::string::npos) << r.reason;
  unsetenv("COCO_LLM_UNIT_KEY");
  HttpClient none(HttpConfig{});
  EXPECT_FALSE(none.has_api_key());
}

}  // namespace
}  // namespace coco::llm
