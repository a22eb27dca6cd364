// The gateway against a misbehaving HTTP server on 127.0.0.1 run by the test itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>

#include "coco/llm/cache.h"
#include "coco/llm/gateway.h"
#include "coco/llm/http_client.h"
#include "fake_server.h"

namespace coco::llm {
namespace {

using test::ContentFormReply;
using test::DictFormReply;
using test::FakeRequest;
using test::FakeResponse;
using test::FakeServer;

const std::vector<std::string> kRooms = {"kitchen", "bathroom", "garage"};

LlmConfig TestConfig(const std::string& url) {
  LlmConfig c;
  c.completions_base_url = url;
  c.embeddings_base_url = url;
  c.cache_path = "";          // no cache unless a test wants one
  c.cloze_temperature = 1.0;  // the hand-worked numbers use raw scores
  c.prior.source = "model";   // ... of the model's answer alone, zero-shot, calibrated
  c.prior_examples = 0;
  c.cloze_calibrate = true;
  c.connect_timeout_s = 1.0;
  c.request_timeout_s = 5.0;
  c.max_retries = 2;
  c.backoff_initial_s = 0.01;
  c.backoff_max_s = 1.0;
  return c;
}

// A valid cloze reply for any prompt: the object prefers " kitchen".
FakeResponse GoodCloze(const FakeRequest& r) {
  if (r.body.find("toaster") != std::string::npos)
    return {200, ContentFormReply({{" kitchen", -1.0}, {" bath", -3.0}, {" garage", -5.0}}), "", 0};
  return {200, ContentFormReply({{" kitchen", -2.0}, {" bath", -2.5}, {" garage", -4.0}}), "", 0};
}

void ExpectUniformFallback(const Reply& r, const std::string& reason_part) {
  EXPECT_EQ(r.status, ReplyStatus::kFallback) << r.reason;
  EXPECT_NE(r.reason.find(reason_part), std::string::npos) << r.reason;
  ASSERT_EQ(r.distribution.size(), 3u);
  for (double p : r.distribution) EXPECT_NEAR(p, 1.0 / 3, 1e-12);
  EXPECT_EQ(r.options, kRooms);
}

TEST(Failure, ServerDown) {
  Gateway gw(TestConfig("http://127.0.0.1:" + std::to_string(test::UnusedPort()) + "/v1"));
  ExpectUniformFallback(gw.Prior(PriorKind::kRoom, "toaster", kRooms), "cannot connect");
  Reply s = gw.Similarity("toaster", "kettle");
  EXPECT_EQ(s.status, ReplyStatus::kFallback);
  EXPECT_EQ(s.value, 0.0);
  Reply e = gw.Embedding("toaster");
  EXPECT_EQ(e.status, ReplyStatus::kFallback);
  EXPECT_TRUE(e.vector.empty());
}

TEST(Failure, SlowBeyondTimeout) {
  FakeServer srv([](const FakeRequest& r) {
    FakeResponse f = GoodCloze(r);
    f.delay_s = 3.0;
    return f;
  });
  LlmConfig c = TestConfig(srv.base_url());
  c.request_timeout_s = 0.3;
  Gateway gw(c);
  ExpectUniformFallback(gw.Prior(PriorKind::kRoom, "toaster", kRooms), "timeout");
  EXPECT_EQ(srv.requests(), 1);  // timeouts are not retried
}

TEST(Failure, Http500ThenOkIsRetried) {
  std::atomic<int> n{0};
  FakeServer srv([&](const FakeRequest& r) {
    if (n++ == 0) return FakeResponse{500, R"({"error":{"message":"boom"}})", "", 0};
    return GoodCloze(r);
  });
  Gateway gw(TestConfig(srv.base_url()));
  Reply r = gw.Prior(PriorKind::kRoom, "toaster", kRooms);
  EXPECT_EQ(r.status, ReplyStatus::kOk) << r.reason;
  EXPECT_EQ(gw.stats().http_attempts, gw.stats().http_calls + 1);  // one retry
  // Worked by hand in scoring_test: scores 1, -0.5, -1 -> 0.736125, 0.164252, 0.099624.
  EXPECT_NEAR(r.distribution[0], 0.736125, 1e-6);
  EXPECT_NEAR(r.distribution[1], 0.164252, 1e-6);
  EXPECT_NEAR(r.distribution[2], 0.099624, 1e-6);
}

TEST(Failure, Http429HonoursRetryAfter) {
  std::atomic<int> n{0};
  FakeServer srv([&](const FakeRequest& r) {
    if (n++ == 0)
      return FakeResponse{429, R"({"error":{"message":"slow down"}})", "Retry-After: 1\r\n", 0};
    return GoodCloze(r);
  });
  HttpConfig hc;
  hc.backoff_initial_s = 0.01;
  hc.backoff_max_s = 5.0;
  HttpClient http(hc);
  HttpResponse r = http.PostJson(srv.base_url() + "/completions", R"({"prompt":"a toaster"})");
  EXPECT_EQ(r.status, HttpStatus::kOk) << r.reason;
  EXPECT_EQ(r.attempts, 2);
  EXPECT_DOUBLE_EQ(r.waited_s, 1.0);  // the server's Retry-After, not our 0.01 s backoff
}

TEST(Failure, PersistentServerErrorGivesUpNamingTheCode) {
  FakeServer srv([](const FakeRequest&) { return FakeResponse{503, "overloaded", "", 0}; });
  Gateway gw(TestConfig(srv.base_url()));
  ExpectUniformFallback(gw.Prior(PriorKind::kRoom, "toaster", kRooms), "HTTP 503");
  EXPECT_EQ(srv.requests(), 3);  // 1 + max_retries
}

TEST(Failure, MalformedJson) {
  FakeServer srv([](const FakeRequest&) { return FakeResponse{200, "{\"choices\": [", "", 0}; });
  LlmConfig c = TestConfig(srv.base_url());
  c.cache_path = testing::TempDir() + "/llm_malformed_" + std::to_string(getpid()) + ".sqlite";
  std::remove(c.cache_path.c_str());
  Gateway gw(c);
  ExpectUniformFallback(gw.Prior(PriorKind::kRoom, "toaster", kRooms), "malformed JSON");
  EXPECT_EQ(gw.cache()->Size(), 0);  // garbage is not cached
}

TEST(Failure, MissingLogprobs) {
  FakeServer srv([](const FakeRequest&) {
    return FakeResponse{200, R"({"choices":[{"text":" kitchen","index":0}]})", "", 0};
  });
  Gateway gw(TestConfig(srv.base_url()));
  ExpectUniformFallback(gw.Prior(PriorKind::kRoom, "toaster", kRooms), "no logprobs");
}

TEST(Failure, NoneOfTheOptionTokens) {
  FakeServer srv([](const FakeRequest&) {
    return FakeResponse{200, ContentFormReply({{" the", -0.1}, {" a", -1.0}}), "", 0};
  });
  Gateway gw(TestConfig(srv.base_url()));
  ExpectUniformFallback(gw.Prior(PriorKind::kRoom, "toaster", kRooms), "none of the option tokens");
  LlmConfig c = TestConfig(srv.base_url());
  c.prior_mode = "mcqa";
  Gateway mc(c);
  ExpectUniformFallback(mc.Prior(PriorKind::kRoom, "toaster", kRooms),
                        "none of the option letters");
}

TEST(Failure, ToggleFallsBackToTheConfigList) {
  FakeServer srv([](const FakeRequest&) {
    return FakeResponse{200, ContentFormReply({{"Maybe", -0.1}}), "", 0};
  });
  LlmConfig c = TestConfig(srv.base_url());
  c.toggle_mode = "llm";
  c.toggle_spread_classes = {"light_switch"};
  Gateway gw(c);
  Reply a = gw.Toggle("light switch");
  EXPECT_EQ(a.status, ReplyStatus::kFallback);
  EXPECT_EQ(a.value, 1.0);
  EXPECT_NE(a.reason.find("config list"), std::string::npos);
  EXPECT_EQ(gw.Toggle("toaster").value, 0.0);
}

TEST(Failure, ApiKeyIsSentButNeverInErrorsOrCache) {
  const std::string key = "sk-test-SECRET-0123456789";
  setenv("COCO_LLM_TEST_KEY", key.c_str(), 1);
  // The server echoes the request headers back in a 401 body, as a careless proxy might.
  FakeServer srv([](const FakeRequest& r) {
    return FakeResponse{401, "{\"error\":\"" + r.headers + "\"}", "", 0};
  });
  LlmConfig c = TestConfig(srv.base_url());
  c.api_key_env = "COCO_LLM_TEST_KEY";
  c.cache_path = testing::TempDir() + "/llm_key_" + std::to_string(getpid()) + ".sqlite";
  std::remove(c.cache_path.c_str());
  Gateway gw(c);
  Reply r = gw.Prior(PriorKind::kRoom, "toaster", kRooms);
  EXPECT_EQ(r.status, ReplyStatus::kFallback);
  EXPECT_NE(r.reason.find("HTTP 401"), std::string::npos) << r.reason;
  EXPECT_EQ(r.reason.find(key), std::string::npos) << r.reason;
  ASSERT_FALSE(srv.received().empty());
  EXPECT_NE(srv.received()[0].headers.find("Authorization: Bearer " + key), std::string::npos);
  std::ifstream db(c.cache_path, std::ios::binary);
  std::stringstream ss;
  ss << db.rdbuf();
  EXPECT_EQ(ss.str().find(key), std::string::npos);
  unsetenv("COCO_LLM_TEST_KEY");
}

TEST(Gateway, SecondIdenticalRunIsServedFromTheCache) {
  FakeServer srv(GoodCloze);
  LlmConfig c = TestConfig(srv.base_url());
  c.cache_path = testing::TempDir() + "/llm_cache_" + std::to_string(getpid()) + ".sqlite";
  std::remove(c.cache_path.c_str());
  Reply first;
  {
    Gateway gw(c);
    first = gw.Prior(PriorKind::kRoom, "toaster", kRooms);
    ASSERT_TRUE(first.ok()) << first.reason;
    EXPECT_FALSE(first.cached);
    EXPECT_GT(first.http_calls, 0);
  }
  const int before = srv.requests();
  Gateway again(c);  // a new process would do the same: the cache is on disk
  Reply second = again.Prior(PriorKind::kRoom, "toaster", kRooms);
  EXPECT_TRUE(second.cached);
  EXPECT_EQ(second.http_calls, 0);
  EXPECT_EQ(srv.requests(), before);
  EXPECT_EQ(second.distribution, first.distribution);
}

TEST(Gateway, IdenticalConcurrentRequestsAreAskedOnce) {
  // A model that answers differently every time it is asked (as llama.cpp's logprobs differ in
  // the last digits): two threads asking the same prior at once must get one answer, from one
  // HTTP request per distinct prompt (2: the object's and the content-free one).
  std::atomic<int> calls{0};
  FakeServer srv([&](const FakeRequest& r) {
    const double shift = 0.5 * calls++;
    FakeResponse f = GoodCloze(r);
    if (r.body.find("toaster") != std::string::npos)
      f.body = ContentFormReply({{" kitchen", -1.0 - shift}, {" bath", -3.0}, {" garage", -5.0}});
    f.delay_s = 0.2;
    return f;
  });
  LlmConfig c = TestConfig(srv.base_url());
  c.cache_path = testing::TempDir() + "/llm_flight_" + std::to_string(getpid()) + ".sqlite";
  std::remove(c.cache_path.c_str());
  Gateway gw(c);
  Reply a, b;
  std::thread t1([&] { a = gw.Prior(PriorKind::kRoom, "toaster", kRooms); });
  std::thread t2([&] { b = gw.Prior(PriorKind::kRoom, "toaster", kRooms); });
  t1.join();
  t2.join();
  ASSERT_TRUE(a.ok()) << a.reason;
  ASSERT_TRUE(b.ok()) << b.reason;
  EXPECT_EQ(a.distribution, b.distribution);
  EXPECT_EQ(srv.requests(), 2);
  std::remove(c.cache_path.c_str());
}

TEST(Gateway, McqaAveragesCyclicOrdersByHand) {
  // A letter-biased model: always A = -0.1, B = -2.4, whatever the prompt (dict form).
  FakeServer srv([](const FakeRequest&) {
    return FakeResponse{200, DictFormReply({{"A", -0.1}, {"B", -2.4}, {"Hello", -3.0}}), "", 0};
  });
  LlmConfig c = TestConfig(srv.base_url());
  c.prior_mode = "mcqa";
  c.mcqa_endpoint = "completions";
  c.mcqa_orders = 2;
  Gateway gw(c);
  Reply r = gw.Prior(PriorKind::kRoom, "toaster", kRooms);
  ASSERT_TRUE(r.ok()) << r.reason;
  // p = 1/(1+e^-2.3) = 0.908877. Order 0 shows [k,b,g]: k .908877, b .091123.
  // Order 1 (shift 1) shows [b,g,k]: b .908877, g .091123. Mean: k .454439, b .5, g .045561.
  EXPECT_NEAR(r.distribution[0], 0.454439, 1e-6);
  EXPECT_NEAR(r.distribution[1], 0.5, 1e-6);
  EXPECT_NEAR(r.distribution[2], 0.045561, 1e-6);
  EXPECT_EQ(srv.requests(), 2);
  // The first prompt is the paper's lettered prompt.
  EXPECT_NE(srv.received()[0].body.find("(A) Kitchen\\n(B) Bathroom\\n(C) Garage"),
            std::string::npos)
      << srv.received()[0].body;
}

TEST(Gateway, LgbuClozeByHand) {
  // lgbu_mode cloze: the Appendix C context ends "... the toaster is most likely in the" and
  // each room's first token is scored there (GoodCloze: kitchen -1, bath -3, garage -5),
  // minus the content-free prior template (kitchen -2, bath -2.5, garage -4): scores
  // (1, -0.5, -1), softmax at T = 1: e^1, e^-0.5, e^-1 over 3.692692 = .736125, .164252, .099624.
  FakeServer srv(GoodCloze);
  Gateway gw(TestConfig(srv.base_url()));
  const std::string ctx =
      R"({"belief": "kitchen: 0.500, bathroom: 0.250, garage: 0.250",
          "observation_location": "kitchen", "visibility": 0.9, "result": "not found",
          "co_detected": []})";
  Reply r = gw.Lgbu("toaster", kRooms, ctx);
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(r.distribution[0], 0.736125, 1e-6);
  EXPECT_NEAR(r.distribution[1], 0.164252, 1e-6);
  EXPECT_NEAR(r.distribution[2], 0.099624, 1e-6);
  EXPECT_EQ(srv.requests(), 2);                     // one context prompt, one content-free prompt
  const std::string body = srv.received()[0].body;  // a copy: received() returns by value
  EXPECT_NE(body.find("- result: not found\\n- co_detected: none\\nGiven this information, "
                      "the toaster is most likely in the\""),
            std::string::npos)
      << body;
  // More than 26 options is fine for cloze (the lettered mcqa form refuses them).
  std::vector<std::string> many;
  for (int i = 0; i < 30; ++i) many.push_back("kitchen");
  LlmConfig c = TestConfig(srv.base_url());
  c.lgbu_mode = "mcqa";
  Gateway letters(c);
  EXPECT_EQ(letters.Lgbu("toaster", many, ctx).status, ReplyStatus::kError);
}

TEST(Gateway, BadInputIsAnErrorNamingTheField) {
  Gateway gw(TestConfig("http://127.0.0.1:9/v1"));
  Reply r = gw.Prior(PriorKind::kRoom, "", kRooms);
  EXPECT_EQ(r.status, ReplyStatus::kError);
  EXPECT_NE(r.reason.find("'object'"), std::string::npos);
  r = gw.Prior(PriorKind::kRoom, "toaster", {});
  EXPECT_NE(r.reason.find("'options'"), std::string::npos);
  r = gw.Lgbu("toaster", kRooms, R"({"belief": "k"})");
  EXPECT_EQ(r.status, ReplyStatus::kError);
  EXPECT_NE(r.reason.find("context."), std::string::npos) << r.reason;
  r = gw.Similarity("toaster", " ");
  EXPECT_NE(r.reason.find("'other_object'"), std::string::npos);
}

TEST(Gateway, SimilarityFromDescriptionsAndEmbeddings) {
  // Descriptions are chat replies; embeddings are fixed vectors per description text.
  FakeServer srv([](const FakeRequest& r) {
    if (r.path == "/v1/chat/completions") {
      const bool toaster = r.body.find("toaster") != std::string::npos;
      return FakeResponse{200,
                          std::string(R"({"choices":[{"message":{"content":")") +
                              (toaster ? "Toasts bread." : "Boils water.") + "\"}}]}",
                          "", 0};
    }
    const bool toast = r.body.find("Toasts") != std::string::npos;
    return FakeResponse{
        200,
        toast ? R"({"data":[{"embedding":[1,0,0]}]})" : R"({"data":[{"embedding":[0.6,0.8,0]}]})",
        "", 0};
  });
  LlmConfig c = TestConfig(srv.base_url());
  c.similarity_source = "description";
  Gateway gw(c);
  Reply r = gw.Similarity("toaster", "kettle");
  ASSERT_TRUE(r.ok()) << r.reason;
  EXPECT_NEAR(r.value, 0.6, 1e-6);
  EXPECT_EQ(gw.Similarity("toaster", "toaster").value, 1.0);
}

}  // namespace
}  // namespace coco::llm

namespace coco::llm {
namespace {

TEST(Gateway, EmbeddingPriorByHand) {
  // Object "cup" -> [1,0]; "kitchen" -> [1,0] (cos 1); "garage" -> [0,1] (cos 0).
  test::FakeServer srv([](const test::FakeRequest& r) {
    const bool garage = r.body.find("garage") != std::string::npos;
    return test::FakeResponse{
        200, garage ? R"({"data":[{"embedding":[0,1]}]})" : R"({"data":[{"embedding":[1,0]}]})", "",
        0};
  });
  LlmConfig c = TestConfig(srv.base_url());
  c.prior_mode = "embedding";
  c.embedding_temperature = 0.5;
  Gateway gw(c);
  Reply r = gw.Prior(PriorKind::kRoom, "cup", {"kitchen", "garage"});
  ASSERT_TRUE(r.ok()) << r.reason;
  // softmax(1/0.5, 0/0.5) = 1/(1+e^-2) = 0.880797.
  EXPECT_NEAR(r.distribution[0], 0.880797, 1e-6);
  EXPECT_NEAR(r.distribution[1], 0.119203, 1e-6);
}

}  // namespace
}  // namespace coco::llm
