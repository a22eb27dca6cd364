// Typed LCM publish/subscribe and the one poll loop of a process.
//
// Nodes use this; libraries never do. A message that fails to decode, or whose handler
// throws (e.g. a validation error), is logged with its channel and counted; nothing is
// thrown into LCM's C code. Under a flood of bad messages the log stays bounded: per
// channel at most one line per kErrorLogPeriodS, the rest summed up in one line.
//
// Queues: LCM 1.3.1 keeps at most 30 received messages per subscription (its default
// capacity); when a subscription is full a new message of that channel is dropped by LCM's
// receive thread before it is decoded. Bus sets no other capacity and queues nothing itself.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace coco::transport {

/// A handler may throw this (or any std::exception) for a well-formed but invalid message;
/// it is logged with the channel and counted as a bad message.
class InvalidMessage : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BusStats {
  int64_t received = 0;       ///< messages decoded and handled
  int64_t decode_errors = 0;  ///< undecodable (truncated, wrong type/fingerprint)
  int64_t invalid = 0;        ///< decoded but rejected by the handler
  int64_t published = 0;
  std::string last_error;  ///< text of the most recent error, with channel
};

class Bus {
 public:
  /// `url`: LCM provider URL; "" uses $LCM_DEFAULT_URL or LCM's default. Throws if LCM
  /// cannot be initialised (the message says which URL).
  explicit Bus(const std::string& url = "");
  ~Bus();
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;

  template <class Msg>
  void Publish(const std::string& channel, const Msg& msg) {
    if (lcm_.publish(channel, &msg) != 0) NoteError(channel, "publish failed");
    ++stats_.published;
  }

  /// Publishes raw bytes (fault-injection tests and tools only).
  void PublishRaw(const std::string& channel, const void* data, int size) {
    lcm_.publish(channel, data, static_cast<unsigned int>(size));
  }

  /// Subscribes to raw bytes (fault-injection tools only; nodes use typed Subscribe).
  void SubscribeBytes(const std::string& channel, std::function<void(const void*, int)> fn) {
    SubscribeRaw(channel, std::move(fn));
  }

  /// Largest message a typed subscription decodes [bytes]; a bigger one is counted as a
  /// decode error naming the channel. The stack's largest is a belief, whose encoder caps it at
  /// 1 MiB (about 17 kB in the soak's households).
  static constexpr size_t kMaxMessageBytes = 4u << 20;

  /// Subscribes a typed handler. Decoding is done here; the handler gets a valid Msg. A
  /// message above kMaxMessageBytes is refused before decoding.
  template <class Msg>
  void Subscribe(const std::string& channel, std::function<void(const Msg&)> handler) {
    SubscribeRaw(channel, [this, channel, handler](const void* data, int size) {
      if (size > static_cast<int>(kMaxMessageBytes)) {
        ++stats_.decode_errors;
        NoteError(channel, std::to_string(size) + " bytes exceed the bound of " +
                               std::to_string(kMaxMessageBytes) +
                               " bytes (transport::Bus::kMaxMessageBytes): not decoded");
        return;
      }
      Msg msg;
      int decoded = -1;
      try {
        decoded = msg.decode(data, 0, size);
      } catch (const std::exception&) {  // e.g. std::bad_alloc from a hostile count
        decoded = -1;
      }
      if (decoded < 0) {
        ++stats_.decode_errors;
        NoteError(channel, "cannot decode " + std::to_string(size) + " bytes as " +
                               std::string(Msg::getTypeName()) + " (truncated or wrong type)");
        return;
      }
      handler(msg);
    });
  }

  /// Handles pending messages for up to `timeout_ms` (0 = do not wait). Returns the number
  /// of messages handled (0 or 1 per call, as LCM does), -1 on LCM error.
  int Handle(int timeout_ms);
  /// Handles every message already queued (memq tests).
  void Drain();
  int fileno();
  /// Logs the bad messages not yet logged one by one (the heartbeat calls this every period).
  void FlushErrorLog();
  static constexpr double kErrorLogPeriodS = 1.0;
  const std::string& url() const { return url_; }
  const BusStats& stats() const { return stats_; }

 private:
  struct RawSub;
  void SubscribeRaw(const std::string& channel, std::function<void(const void*, int)> fn);
  void NoteError(const std::string& channel, const std::string& what);

  std::string url_;
  lcm::LCM lcm_;
  std::vector<std::unique_ptr<RawSub>> subs_;
  BusStats stats_;
  struct ErrorLog {
    double last_log_s = -1e18;  // monotonic [s]
    int64_t suppressed = 0;     // errors since then, not logged one by one
  };
  std::map<std::string, ErrorLog> error_log_;  // per subscribed channel
};

/// One event loop per process: the LCM file descriptor, periodic timers and SIGINT/SIGTERM.
class Loop {
 public:
  explicit Loop(Bus* bus);
  ~Loop();
  /// Calls fn every `period_s` seconds (first call after one period). Returns an id.
  int AddTimer(double period_s, std::function<void()> fn);
  /// Runs until Stop() or SIGINT/SIGTERM. Returns 0 on a clean stop.
  int Run();
  void Stop() { stop_ = true; }
  bool stopping() const { return stop_; }

 private:
  struct Timer {
    double period_s;
    double next_s;
    std::function<void()> fn;
  };
  Bus* bus_;
  std::vector<Timer> timers_;
  std::atomic<bool> stop_{false};
};

/// Publishes heartbeat_t for this process every period with the bus statistics.
class Heartbeat {
 public:
  Heartbeat(Bus* bus, Loop* loop, std::string process, double period_s = 1.0);
  void set_status(std::string status, std::string detail = "");
  void Publish();

 private:
  Bus* bus_;
  std::string process_;
  std::string status_ = "ok";
  std::string detail_;
  int64_t seq_ = 0;
  double start_s_;
};

}  // namespace coco::transport
