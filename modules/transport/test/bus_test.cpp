#include "coco/transport/bus.h"

#include <gtest/gtest.h>
#include <spdlog/sinks/ringbuffer_sink.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/task_t.hpp"

namespace coco::transport {
namespace {

TEST(Bus, TypedPublishSubscribeOverMemq) {
  Bus bus("memq://");
  std::vector<std::string> got;
  bus.Subscribe<coco_lcm::task_t>(
      "T", [&](const coco_lcm::task_t& t) { got.push_back(t.target_object); });
  coco_lcm::task_t t;
  t.utime = 1;
  t.target_object = "apple";
  bus.Publish("T", t);
  t.target_object = "banana";
  bus.Publish("T", t);
  bus.Drain();
  EXPECT_EQ(got, (std::vector<std::string>{"apple", "banana"}));
  EXPECT_EQ(bus.stats().received, 2);
  EXPECT_EQ(bus.stats().decode_errors, 0);
}

TEST(Bus, GarbageIsCountedWithChannelNotThrown) {
  Bus bus("memq://");
  int handled = 0;
  bus.Subscribe<coco_lcm::task_t>("COCO_TASK", [&](const coco_lcm::task_t&) { ++handled; });
  const char junk[] = "not an lcm message at all";
  bus.PublishRaw("COCO_TASK", junk, sizeof(junk));
  // A valid message of the wrong type on the channel: fingerprint mismatch.
  coco_lcm::heartbeat_t hb;
  hb.process = "x";
  bus.Publish("COCO_TASK", hb);
  bus.Drain();
  EXPECT_EQ(handled, 0);
  EXPECT_EQ(bus.stats().decode_errors, 2);
  EXPECT_NE(bus.stats().last_error.find("channel COCO_TASK"), std::string::npos);
}

// A message above Bus::kMaxMessageBytes is refused before it is decoded, naming the channel
// and the bound, even a well-formed one: a broken or hostile peer cannot make a node decode
// (and hold) an arbitrarily large message. One at the bound is handled.
TEST(Bus, MessageAboveTheSizeBoundIsRefusedNamingTheChannel) {
  Bus bus("memq://");
  std::vector<size_t> got;
  bus.Subscribe<coco_lcm::task_t>(
      "COCO_TASK", [&](const coco_lcm::task_t& t) { got.push_back(t.target_object.size()); });
  coco_lcm::task_t t;
  t.utime = 1;
  t.goal_surface = "table";
  t.target_object = std::string(Bus::kMaxMessageBytes + 10, 'a');
  bus.Publish("COCO_TASK", t);
  t.target_object = std::string(Bus::kMaxMessageBytes - 1000, 'b');
  ASSERT_LE(t.getEncodedSize(), static_cast<int>(Bus::kMaxMessageBytes));
  bus.Publish("COCO_TASK", t);
  bus.Drain();
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], Bus::kMaxMessageBytes - 1000);
  EXPECT_EQ(bus.stats().decode_errors, 1);
  EXPECT_NE(bus.stats().last_error.find("channel COCO_TASK"), std::string::npos)
      << bus.stats().last_error;
  EXPECT_NE(bus.stats().last_error.find("kMaxMessageBytes"), std::string::npos)
      << bus.stats().last_error;
}

// A flood of bad messages (coco_flood) is counted one by one but logged at most once per
// kErrorLogPeriodS per channel, plus one summary line, so a faulty publisher cannot grow a
// node's log (or its CPU time spent logging) without bound.
TEST(Bus, FloodOfBadMessagesIsLoggedInBoundedLines) {
  auto sink = std::make_shared<spdlog::sinks::ringbuffer_sink_mt>(1000);
  auto previous = spdlog::default_logger();
  spdlog::set_default_logger(std::make_shared<spdlog::logger>("flood_test", sink));
  Bus bus("memq://");
  bus.Subscribe<coco_lcm::task_t>("COCO_TASK", [&](const coco_lcm::task_t&) {});
  const char junk[] = "junk";
  for (int i = 0; i < 500; ++i) {
    bus.PublishRaw("COCO_TASK", junk, sizeof(junk));
    bus.Drain();
  }
  EXPECT_EQ(bus.stats().decode_errors, 500);
  EXPECT_EQ(sink->last_formatted().size(), 1u);  // the first one, in full
  bus.FlushErrorLog();                           // within the period: nothing yet
  EXPECT_EQ(sink->last_formatted().size(), 1u);
  std::this_thread::sleep_for(std::chrono::duration<double>(Bus::kErrorLogPeriodS + 0.05));
  bus.FlushErrorLog();  // the heartbeat's call: one line sums up the rest
  const auto lines = sink->last_formatted();
  spdlog::set_default_logger(previous);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_NE(lines[0].find("channel COCO_TASK: cannot decode"), std::string::npos) << lines[0];
  EXPECT_NE(lines[1].find("COCO_TASK: flood of bad messages: 499 more"), std::string::npos)
      << lines[1];
}

TEST(Bus, HandlerExceptionIsCountedAsInvalid) {
  Bus bus("memq://");
  bus.Subscribe<coco_lcm::task_t>("T", [&](const coco_lcm::task_t& t) {
    if (t.target_object.empty()) throw InvalidMessage("field target_object is empty");
  });
  coco_lcm::task_t t;
  bus.Publish("T", t);
  bus.Drain();
  EXPECT_EQ(bus.stats().invalid, 1);
  EXPECT_EQ(bus.stats().last_error, "channel T: rejected message: field target_object is empty");
}

TEST(Bus, LoopRunsTimersAndStops) {
  Bus bus("memq://");
  Loop loop(&bus);
  int ticks = 0;
  loop.AddTimer(0.01, [&] {
    if (++ticks == 3) loop.Stop();
  });
  EXPECT_EQ(loop.Run(), 0);
  EXPECT_EQ(ticks, 3);
}

TEST(Bus, BadUrlThrowsWithUrl) {
  try {
    Bus bus("nosuchprovider://x");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("nosuchprovider://x"), std::string::npos);
  }
}

}  // namespace
}  // namespace coco::transport
