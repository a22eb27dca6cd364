#include "coco/transport/bus.h"

#include <gtest/gtest.h>

#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/task_t.hpp"

namespace coco::transport {
namespace {

TEST(Bus, TypedPublishSubscribeOverMemq) {
  Bus bus("memq://");
  std::vector<std::string> got;
  bus.Subscribe<coco_lcm::task_t>("T", [&](const coco_lcm::task_t& t) { got.push_back(t.target_object); });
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

TEST(Bus, HandlerExceptionIsCountedAsInvalid) {
  Bus bus("memq://");
  bus.Subscribe<coco_lcm::task_t>("T", [&](const coco_lcm::task_t& t) {
    if (t.target_object.empty()) throw InvalidMessage("field target_object is empty");
  });
  coco_lcm::task_t t;
  bus.Publish("T", t);
  bus.Drain();
  EXPECT_EQ(bus.stats().invalid, 1);
  EXPECT_EQ(bus.stats().last_error,
            "channel T: rejected message: field target_object is empty");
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
