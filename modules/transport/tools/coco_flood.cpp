// coco_flood: a misbehaving node for load tests. For --duration-s seconds it publishes on one
// channel as fast as it can, cycling through four kinds of message:
//   valid      the latest real message seen on the channel, re-sent (a stuck publisher)
//   junk       random bytes
//   truncated  the valid message cut short
//   wrong      a valid message of another type (heartbeat_t; llm_request_t on COCO_HEARTBEAT)
// A valid copy is sent only once one real message has been seen (never fabricated content: a
// node cannot be expected to survive made-up observations); the flood starts once one real
// message has been seen or --learn-s has passed (during the flood the flooder's own LCM queue
// is full of its own copies, so it rarely sees a newer real message). One line on stderr at the
// start and one at the end say what was flooded; stdout gets one summary line:
//   flood: channel=COCO_X seconds=S sent=N valid=V junk=J truncated=T wrong=W rate_hz=R
//
//   coco_flood --channel COCO_OBSERVATION --duration-s 10 --seed 3
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <functional>
#include <iostream>
#include <map>
#include <vector>

#include "coco/core/cli.h"
#include "coco/core/util.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"
#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/task_t.hpp"

namespace {

namespace t = coco::transport;

template <class Msg>
bool DecodesAs(const void* data, int size) {
  Msg m;
  try {
    return m.decode(data, 0, size) == size;
  } catch (const std::exception&) {
    return false;
  }
}

template <class Msg>
std::vector<uint8_t> Bytes(const Msg& m) {
  std::vector<uint8_t> b(m.getEncodedSize());
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

// The type of each channel, to tell a real message (decodes) from the flood's own copies
// of invalid kinds (the flooder receives its own packets).
const std::map<std::string, std::function<bool(const void*, int)>>& ChannelTypes() {
  static const std::map<std::string, std::function<bool(const void*, int)>> m = {
      {t::kWorld, DecodesAs<coco_lcm::world_layout_t>},
      {t::kRobotState, DecodesAs<coco_lcm::robot_state_t>},
      {t::kActionCommand, DecodesAs<coco_lcm::action_command_t>},
      {t::kActionStatus, DecodesAs<coco_lcm::action_status_t>},
      {t::kObservation, DecodesAs<coco_lcm::observation_t>},
      {t::kBelief, DecodesAs<coco_lcm::belief_t>},
      {t::kPlanRequest, DecodesAs<coco_lcm::plan_request_t>},
      {t::kPlan, DecodesAs<coco_lcm::plan_t>},
      {t::kLlmRequest, DecodesAs<coco_lcm::llm_request_t>},
      {t::kLlmReply, DecodesAs<coco_lcm::llm_reply_t>},
      {t::kTask, DecodesAs<coco_lcm::task_t>},
      {t::kEpisodeReport, DecodesAs<coco_lcm::episode_report_t>},
      {t::kHeartbeat, DecodesAs<coco_lcm::heartbeat_t>},
      {t::kSimScenario, DecodesAs<coco_lcm::sim_scenario_t>},
  };
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_flood: flood one channel with valid and invalid messages, bounded in time"};
  std::string channel, url, kinds_list = "valid,junk,truncated,wrong";
  double duration_s = 5.0, max_rate_hz = 0.0, learn_s = 20.0;
  uint64_t seed = 1;
  app.add_option("--channel", channel, "channel to flood (a COCO_* channel)")->required();
  app.add_option("--duration-s", duration_s, "how long to flood [s]")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--learn-s", learn_s, "wait at most this long for a real message to copy [s]")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--kinds", kinds_list, "comma list of: valid, junk, truncated, wrong");
  app.add_option("--max-rate-hz", max_rate_hz,
                 "messages per second at most (0 = as fast as possible)")
      ->check(CLI::Range(0.0, 1e9));
  app.add_option("--seed", seed, "seed for the random bytes and lengths");
  app.add_option("--lcm-url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  COCO_CLI_PARSE(app, argc, argv);
  const auto& types = ChannelTypes();
  if (!types.count(channel)) {
    std::cerr << "coco_flood: --channel: unknown channel '" << channel
              << "' (--help lists the options)" << std::endl;
    return 2;
  }
  bool use[4] = {false, false, false, false};
  for (const auto& k : coco::core::SplitList(kinds_list)) {
    const int i = k == "valid" ? 0 : k == "junk" ? 1 : k == "truncated" ? 2 : k == "wrong" ? 3 : -1;
    if (i < 0) {
      std::cerr << "coco_flood: --kinds: unknown kind '" << k
                << "' (valid, junk, truncated, wrong; --help lists the options)" << std::endl;
      return 2;
    }
    use[i] = true;
  }
  try {
    coco::core::InitLogging("coco_flood", "info");
    t::Bus bus(url);
    const auto& is_real = types.at(channel);
    std::vector<uint8_t> valid;  // the latest real message on the channel
    int64_t real_seen = 0;
    bus.SubscribeBytes(channel, [&](const void* data, int size) {
      if (!is_real(data, size)) return;  // our own invalid copies
      const auto* p = static_cast<const uint8_t*>(data);
      valid.assign(p, p + size);
      ++real_seen;
    });
    coco_lcm::heartbeat_t hb;
    hb.process = "coco_flood";
    coco_lcm::llm_request_t rq;
    rq.object = "apple";
    rq.num_options = 2;
    rq.options = {"kitchen", "bathroom"};
    const std::vector<uint8_t> wrong = channel == t::kHeartbeat ? Bytes(rq) : Bytes(hb);
    coco::core::Rng rng(seed);
    int64_t sent[4] = {0, 0, 0, 0};
    std::vector<uint8_t> junk;
    const double learn_start = coco::core::MonotonicSeconds();
    while (use[0] && valid.empty() && coco::core::MonotonicSeconds() - learn_start < learn_s)
      bus.Handle(100);
    if (use[0] && valid.empty())
      spdlog::warn("no real message on {} in {:.1f} s: flooding without valid copies", channel,
                   learn_s);
    spdlog::warn("FLOOD start: channel {} for {:.1f} s, kinds {}, {} (a misbehaving publisher)",
                 channel, duration_s, kinds_list,
                 max_rate_hz > 0 ? "at most " + std::to_string(max_rate_hz) + " msg/s"
                                 : "as fast as possible");
    const double start = coco::core::MonotonicSeconds();
    double now = start;
    int64_t total = 0;
    for (int k = 0; now - start < duration_s; k = (k + 1) % 4) {
      if (!use[k]) continue;
      if ((total & 63) == 0) {
        while (bus.Handle(0) > 0) {  // learn the latest real message; keep our queue empty
        }
        now = coco::core::MonotonicSeconds();
        if (max_rate_hz > 0 && total > (now - start) * max_rate_hz) {
          bus.Handle(1);
          continue;
        }
      }
      switch (k) {
        case 0:
          if (valid.empty()) continue;
          bus.PublishRaw(channel, valid.data(), static_cast<int>(valid.size()));
          break;
        case 1:
          junk.resize(1 + rng() % 512);
          for (auto& b : junk) b = static_cast<uint8_t>(rng());
          bus.PublishRaw(channel, junk.data(), static_cast<int>(junk.size()));
          break;
        case 2:
          if (valid.size() < 2) {
            bus.PublishRaw(channel, wrong.data(), static_cast<int>(rng() % wrong.size()));
          } else {
            bus.PublishRaw(channel, valid.data(), static_cast<int>(1 + rng() % (valid.size() - 1)));
          }
          break;
        default:
          bus.PublishRaw(channel, wrong.data(), static_cast<int>(wrong.size()));
      }
      ++sent[k];
      ++total;
    }
    const double took = coco::core::MonotonicSeconds() - start;
    spdlog::warn(
        "FLOOD end: channel {}: {} messages in {:.1f} s ({:.0f}/s; valid {}, junk {}, truncated "
        "{}, "
        "wrong type {}); {} real messages seen on it meanwhile",
        channel, total, took, total / std::max(took, 1e-9), sent[0], sent[1], sent[2], sent[3],
        real_seen);
    std::printf(
        "flood: channel=%s seconds=%.1f sent=%lld valid=%lld junk=%lld truncated=%lld wrong=%lld "
        "rate_hz=%.0f\n",
        channel.c_str(), took, static_cast<long long>(total), static_cast<long long>(sent[0]),
        static_cast<long long>(sent[1]), static_cast<long long>(sent[2]),
        static_cast<long long>(sent[3]), total / std::max(took, 1e-9));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_flood: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
