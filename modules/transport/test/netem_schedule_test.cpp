// coco_netem's release schedule: delays within the jitter, a flow's order kept except for the
// reordered fraction, duplication at the configured rate, parameters parsed or refused by name.
#include "netem_schedule.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace coco::transport {
namespace {

TEST(NetemSchedule, DelaysStayWithinTheJitterAndAFlowKeepsItsOrder) {
  NetemSchedule s(7);
  NetemParams p;
  p.delay_s = 0.050;
  p.jitter_s = 0.020;
  s.set_params(p);
  double last = -1, sum = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double now = i * 0.1;  // far apart: no packet waits for another
    const NetemDecision d = s.Decide(1, now);
    EXPECT_GE(d.release_s - now, 0.030 - 1e-12);
    EXPECT_LE(d.release_s - now, 0.070 + 1e-12);
    EXPECT_GE(d.release_s, last);
    last = d.release_s;
    sum += d.release_s - now;
    EXPECT_FALSE(d.duplicate);
    EXPECT_FALSE(d.reordered);
  }
  EXPECT_NEAR(sum / n, 0.050, 0.001);
  // Back to back in one flow: never released before an earlier packet (jitter alone does not
  // reorder); in another flow it may be.
  last = -1;
  for (int i = 0; i < 1000; ++i) {
    const NetemDecision d = s.Decide(2, 100.0 + i * 1e-4);
    EXPECT_GE(d.release_s, last);
    last = d.release_s;
  }
}

TEST(NetemSchedule, DuplicatesAndReordersAtTheirRates) {
  NetemSchedule s(11);
  NetemParams p;
  p.delay_s = 0.050;
  p.jitter_s = 0.020;
  p.duplicate = 0.01;
  p.reorder = 0.01;
  s.set_params(p);
  int dup = 0, reord = 0, ahead = 0;
  const int n = 200000;
  double last = -1;
  for (int i = 0; i < n; ++i) {
    const double now = i * 1e-3;
    const NetemDecision d = s.Decide(3, now);
    dup += d.duplicate;
    if (d.reordered) {
      ++reord;
      EXPECT_EQ(d.release_s, now);  // at once
      if (d.release_s < last) ++ahead;
    } else {
      last = d.release_s;
    }
  }
  EXPECT_NEAR(dup / double(n), 0.01, 0.002);
  EXPECT_NEAR(reord / double(n), 0.01, 0.002);
  EXPECT_GT(ahead, reord * 9 / 10);  // 30-70 ms of packets held: it overtakes them
}

TEST(NetemSchedule, PruneForgetsIdleFlows) {
  NetemSchedule s(1);
  NetemParams p;
  p.delay_s = 0.01;
  s.set_params(p);
  for (int f = 0; f < 100; ++f) s.Decide(f, 0.0);
  EXPECT_EQ(s.flows(), 100u);
  s.Prune(0.005);
  EXPECT_EQ(s.flows(), 100u);
  s.Prune(1.0);
  EXPECT_EQ(s.flows(), 0u);
}

TEST(NetemSchedule, ParamsAreParsedOrRefusedByName) {
  NetemParams p;
  ParseNetemParams("delay_ms=200 jitter_ms=5 duplicate_pct=2 reorder_pct=0.5", &p);
  EXPECT_DOUBLE_EQ(p.delay_s, 0.2);
  EXPECT_DOUBLE_EQ(p.jitter_s, 0.005);
  EXPECT_DOUBLE_EQ(p.duplicate, 0.02);
  EXPECT_DOUBLE_EQ(p.reorder, 0.005);
  ParseNetemParams("delay_ms=0", &p);  // a subset changes only its keys
  EXPECT_DOUBLE_EQ(p.delay_s, 0.0);
  EXPECT_DOUBLE_EQ(p.jitter_s, 0.005);
  const NetemParams before = p;
  for (const char* bad : {"delay=3", "delay_ms=-1", "duplicate_pct=101", "jitter_ms=x", "loss"}) {
    try {
      ParseNetemParams(bad, &p);
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
    EXPECT_DOUBLE_EQ(p.delay_s, before.delay_s);  // a refused line changes nothing
  }
}

}  // namespace
}  // namespace coco::transport
