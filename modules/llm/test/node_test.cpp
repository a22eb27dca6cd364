// The node's request handling over memq:// against a scripted model server.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "coco/transport/bus.h"
#include "fake_server.h"
#include "lcm/request_server.h"

namespace coco::llm {
namespace {

using coco_lcm::llm_reply_t;
using coco_lcm::llm_request_t;

llm_request_t Request(int64_t id, int8_t kind, std::string object,
                      std::vector<std::string> options) {
  llm_request_t r;
  r.utime = 0;
  r.request_id = id;
  r.requester = "test";
  r.kind = kind;
  r.object = std::move(object);
  r.num_options = static_cast<int32_t>(options.size());
  r.options = std::move(options);
  return r;
}

TEST(Node, AnswersPriorsAndRejectsMalformedRequests) {
  test::FakeServer srv([](const test::FakeRequest& r) {
    if (r.body.find("toaster") != std::string::npos)
      return test::FakeResponse{200, test::ContentFormReply({{" kitchen", -1.0}, {" bath", -3.0}}),
                                "", 0};
    return test::FakeResponse{200, test::ContentFormReply({{" kitchen", -2.0}, {" bath", -2.0}}),
                              "", 0};
  });
  LlmConfig c;
  c.completions_base_url = c.embeddings_base_url = srv.base_url();
  c.cache_path = "";
  c.cloze_temperature = 1.0;  // the hand-worked numbers use raw scores
  c.prior.source = "model";   // ... of the model's answer alone, zero-shot, calibrated
  c.prior_examples = 0;
  c.cloze_calibrate = true;
  Gateway gw(c);
  transport::Bus bus("memq://");
  RequestServer server(&gw, &bus, 1, "REQ", "REP");
  std::vector<llm_reply_t> replies;
  bus.Subscribe<llm_reply_t>("REP", [&](const llm_reply_t& m) { replies.push_back(m); });

  bus.Publish("REQ", Request(7, llm_request_t::PRIOR_ROOM, "toaster", {"kitchen", "bathroom"}));
  bus.Publish("REQ", Request(8, llm_request_t::PRIOR_ROOM, "", {"kitchen"}));
  bus.Publish("REQ", Request(9, llm_request_t::SIMILARITY, "toaster", {}));
  bus.Drain();
  // The worker answers off this thread; Pump publishes what is ready (bounded wait).
  for (int i = 0; i < 500 && replies.size() < 3; ++i) {
    server.Pump();
    bus.Drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(replies.size(), 3u);
  const llm_reply_t* ok = nullptr;
  for (const auto& r : replies)
    if (r.request_id == 7) ok = &r;
  ASSERT_NE(ok, nullptr);
  EXPECT_EQ(ok->status, llm_reply_t::OK) << ok->reason;
  EXPECT_EQ(ok->options, (std::vector<std::string>{"kitchen", "bathroom"}));
  ASSERT_EQ(ok->num_options, 2);
  // scores 1 and -1 -> softmax 1/(1+e^-2) = 0.880797, floor has no effect.
  EXPECT_NEAR(ok->distribution[0], 0.880797, 1e-6);
  EXPECT_NEAR(ok->distribution[1], 0.119203, 1e-6);
  for (const auto& r : replies) {
    if (r.request_id == 8) {
      EXPECT_EQ(r.status, llm_reply_t::ERROR);
      EXPECT_NE(r.reason.find("'object'"), std::string::npos);
    }
    if (r.request_id == 9) {
      EXPECT_EQ(r.status, llm_reply_t::ERROR);
      EXPECT_NE(r.reason.find("'other_object'"), std::string::npos);
    }
  }
  EXPECT_EQ(server.stats().malformed, 2);
  EXPECT_EQ(server.stats().received, 3);
}

// Found by the soak (scripts/soak.sh): the estimator re-asks every pending question each
// node_resend_period_s; with a slow model every re-send was queued again and the queue (and
// the gateway's memory) grew without bound. A re-send of a queued request is dropped now.
TEST(Node, ResentRequestIsQueuedOnce) {
  test::FakeServer srv([](const test::FakeRequest&) {
    return test::FakeResponse{200, test::ContentFormReply({{" kitchen", -1.0}, {" bath", -3.0}}),
                              "", 0.3};
  });
  LlmConfig c;
  c.completions_base_url = c.embeddings_base_url = srv.base_url();
  c.cache_path = "";
  c.prior.source = "model";
  c.prior_examples = 0;
  Gateway gw(c);
  transport::Bus bus("memq://");
  RequestServer server(&gw, &bus, 1, "REQ", "REP");
  std::vector<llm_reply_t> replies;
  bus.Subscribe<llm_reply_t>("REP", [&](const llm_reply_t& m) { replies.push_back(m); });
  for (int i = 0; i < 20; ++i) {
    bus.Publish("REQ", Request(7, llm_request_t::PRIOR_ROOM, "toaster", {"kitchen", "bathroom"}));
    bus.Drain();
  }
  for (int i = 0; i < 500 && replies.empty(); ++i) {
    server.Pump();
    bus.Drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  server.Pump();
  bus.Drain();
  EXPECT_EQ(replies.size(), 1u);
  EXPECT_EQ(server.stats().duplicates, 19);
  EXPECT_EQ(server.stats().queued, 0);
  // Answered: asking again is a new question (e.g. after a lost reply), not a duplicate.
  bus.Publish("REQ", Request(7, llm_request_t::PRIOR_ROOM, "toaster", {"kitchen", "bathroom"}));
  bus.Drain();
  for (int i = 0; i < 500 && replies.size() < 2; ++i) {
    server.Pump();
    bus.Drain();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(replies.size(), 2u);
  EXPECT_EQ(server.stats().duplicates, 19);
}

TEST(Node, ValidateNamesFields) {
  llm_request_t r = Request(1, llm_request_t::PRIOR_SURFACE, "cup", {"a in b"});
  EXPECT_EQ(ValidateRequest(r), "");
  r.num_options = 2;  // does not match options.size()
  EXPECT_NE(ValidateRequest(r).find("'num_options'"), std::string::npos);
  r = Request(0, llm_request_t::TOGGLE, "cup", {});
  EXPECT_NE(ValidateRequest(r).find("'request_id'"), std::string::npos);
  r = Request(1, 42, "cup", {});
  EXPECT_NE(ValidateRequest(r).find("'kind'"), std::string::npos);
  r = Request(1, llm_request_t::LGBU, "cup", {"kitchen"});
  EXPECT_NE(ValidateRequest(r).find("'context'"), std::string::npos);
}

}  // namespace
}  // namespace coco::llm
