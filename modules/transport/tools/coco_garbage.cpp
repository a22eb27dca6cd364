// coco_garbage: robustness probe. Publishes malformed messages on every coco channel
// (random bytes, truncated valid messages, valid messages of the wrong type, and
// well-formed messages with invalid content), then checks from the heartbeats that every
// listed process is still alive and counted what it rejected.
//
//   coco_garbage --expect coco_sim,coco_estimator,coco_planner,coco_executor --rounds 20
// Exit 0: every expected process kept publishing heartbeats and its decode_errors rose.
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <chrono>
#include <iostream>
#include <map>
#include <random>
#include <thread>

#include "coco/core/util.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/llm_request_t.hpp"
#include "coco_lcm/task_t.hpp"

namespace {

template <class Msg>
std::vector<uint8_t> Bytes(const Msg& m) {
  std::vector<uint8_t> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_garbage: malformed messages on every channel, then check the heartbeats"};
  std::string expect_list, url;
  int rounds = 20;
  double settle_s = 3.0;
  uint64_t seed = 1;
  app.add_option("--expect", expect_list, "comma list of process names that must survive")
      ->required();
  app.add_option("--rounds", rounds, "malformed messages per channel and kind");
  app.add_option("--settle-s", settle_s, "wait for heartbeats after sending [s]");
  app.add_option("--seed", seed, "seed for the random bytes");
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_garbage", "warn");
    namespace t = coco::transport;
    t::Bus bus(url);
    t::Loop loop(&bus);
    struct Seen {
      int64_t first_errors = -1, last_errors = 0, beats = 0;
      std::string detail;
    };
    std::map<std::string, Seen> seen;
    const auto expected = coco::core::SplitList(expect_list);
    bus.Subscribe<coco_lcm::heartbeat_t>(t::kHeartbeat, [&](const coco_lcm::heartbeat_t& hb) {
      Seen& s = seen[hb.process];
      if (s.first_errors < 0) s.first_errors = hb.decode_errors;
      s.last_errors = hb.decode_errors;
      ++s.beats;
      s.detail = hb.detail;
    });
    const std::vector<std::string> channels = {t::kWorld,        t::kRobotState,  t::kActionCommand,
                                               t::kActionStatus, t::kObservation, t::kBelief,
                                               t::kPlanRequest,  t::kPlan,        t::kLlmRequest,
                                               t::kLlmReply,     t::kTask};
    coco::core::Rng rng(seed);
    // A valid message of some type, used truncated and as the wrong type elsewhere.
    coco_lcm::llm_request_t rq;
    rq.object = "apple";
    rq.num_options = 2;
    rq.options = {"kitchen", "bathroom"};
    const std::vector<uint8_t> valid = Bytes(rq);
    coco_lcm::task_t bad_task;  // well-formed, invalid content: empty target
    bad_task.episode_id = "garbage";
    int64_t sent = 0;
    const double start = coco::core::MonotonicSeconds();
    // First collect a heartbeat from everyone, then send, then settle.
    int phase = 0;
    loop.AddTimer(0.05, [&] {
      const double now = coco::core::MonotonicSeconds() - start;
      if (phase == 0) {
        bool all = true;
        for (const auto& e : expected) all &= seen.count(e) && seen[e].beats > 0;
        if (all || now > 30) phase = 1;
      } else if (phase == 1) {
        for (const auto& ch : channels) {
          for (int i = 0; i < rounds; ++i) {
            std::vector<uint8_t> junk(1 + rng() % 200);
            for (auto& b : junk) b = static_cast<uint8_t>(rng());
            bus.PublishRaw(ch, junk.data(), static_cast<int>(junk.size()));
            bus.PublishRaw(ch, valid.data(), static_cast<int>(rng() % valid.size()));  // truncated
            if (ch != t::kLlmRequest)
              bus.PublishRaw(ch, valid.data(), static_cast<int>(valid.size()));
            sent += 3;
            // Paced: every process's socket receives every packet of the group, and a burst
            // of hundreds overflows the kernel's receive buffers (dropped, never seen).
            std::this_thread::sleep_for(std::chrono::milliseconds(3));
          }
        }
        bus.Publish(t::kTask, bad_task);
        phase = 2;
        for (auto& [name, s] : seen) s.beats = 0;  // beats after the storm prove liveness
      } else if (now > 30 + settle_s || (phase == 2 && now > settle_s && [&] {
                   bool all = true;
                   for (const auto& e : expected) all &= seen[e].beats >= 2;
                   return all;
                 }())) {
        loop.Stop();
      }
    });
    loop.Run();
    int failures = 0;
    std::cout << "sent " << sent << " malformed messages on " << channels.size() << " channels"
              << std::endl;
    for (const auto& e : expected) {
      const Seen& s = seen[e];
      const int64_t counted = s.last_errors - std::max<int64_t>(0, s.first_errors);
      const bool alive = s.beats >= 2;
      std::cout << e << ": " << (alive ? "alive" : "NO HEARTBEAT") << ", rejected " << counted
                << " messages (heartbeat decode_errors " << s.last_errors << ")"
                << (s.detail.empty() ? "" : "; last: " + s.detail) << std::endl;
      if (!alive || counted <= 0) ++failures;
    }
    return failures == 0 ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "coco_garbage: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
