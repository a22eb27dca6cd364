// The release schedule of coco_netem (a userspace netem on an NFQUEUE): when each queued
// packet is let through, and whether a copy of it is injected. No sockets here, so the
// arithmetic is unit-tested (modules/transport/test/netem_schedule_test.cpp).
//
// Model, per packet arriving at time t [s]:
//   delay d ~ uniform [delay - jitter, delay + jitter] (clipped at 0) [s]
//   reordered with probability `reorder`: released at once (t), ahead of the held packets of
//     its flow (netem's "reorder": sent immediately)
//   otherwise released at max(t + d, the last release of its flow): a flow (addresses,
//     protocol, ports) keeps its order, as one Wi-Fi link's queue does, so jitter alone does
//     not reorder; only `reorder` does
//   duplicated with probability `duplicate`: at its release a copy is injected again, and
//     the copy goes through the queue (loss, delay) like any packet
// Loss is not modelled here: the iptables `statistic` match drops before the queue.
#pragma once

#include <cstdint>
#include <map>
#include <random>
#include <string>

namespace coco::transport {

struct NetemParams {
  double delay_s = 0.0;    ///< mean one-way delay [s]
  double jitter_s = 0.0;   ///< half-width of the uniform delay distribution [s]
  double duplicate = 0.0;  ///< probability a packet is duplicated [0, 1]
  double reorder = 0.0;    ///< probability a packet skips ahead of its flow [0, 1]
};

/// Parses "key=value ..." (keys delay_ms, jitter_ms, duplicate_pct, reorder_pct) onto `p`.
/// Throws std::invalid_argument naming the key on a bad key or value.
void ParseNetemParams(const std::string& line, NetemParams* p);
std::string Describe(const NetemParams& p);

struct NetemDecision {
  double release_s = 0.0;  ///< when to let the packet through [s] (same clock as `now_s`)
  bool duplicate = false;  ///< inject a copy at release
  bool reordered = false;
};

class NetemSchedule {
 public:
  explicit NetemSchedule(uint64_t seed) : rng_(seed) {}
  void set_params(const NetemParams& p) { params_ = p; }
  const NetemParams& params() const { return params_; }

  /// The decision for a packet of `flow` (any stable key) arriving at `now_s`.
  NetemDecision Decide(uint64_t flow, double now_s);
  /// Forgets flows with nothing held at `now_s` (bounds the map).
  void Prune(double now_s);
  size_t flows() const { return last_release_.size(); }

 private:
  NetemParams params_;
  std::mt19937_64 rng_;
  std::map<uint64_t, double> last_release_;  ///< per flow [s]
};

}  // namespace coco::transport
