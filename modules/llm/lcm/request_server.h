// The LCM side of coco_llm_gateway: validates llm_request_t, answers it through the Gateway on
// worker threads (a slow model must not block the LCM loop), and publishes llm_reply_t from
// the loop thread (Pump()). Kept out of coco_llm because it links LCM (via coco_transport).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <set>
#include <thread>
#include <utility>
#include <vector>

#include "coco/llm/gateway.h"
#include "coco/transport/bus.h"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/llm_request_t.hpp"

namespace coco::llm {

struct RequestServerStats {
  int64_t received = 0;
  int64_t malformed = 0;  ///< answered with ERROR without asking the model
  int64_t answered = 0;   ///< replies published
  int64_t fallbacks = 0;
  int64_t errors = 0;
  int64_t queued = 0;      ///< waiting for a worker now
  int64_t duplicates = 0;  ///< re-sent while already queued or being answered: dropped
  int64_t busy = 0;        ///< refused (ERROR "busy") because kMaxQueued were waiting
};

/// "" if the request is well formed, else a reason naming the field.
std::string ValidateRequest(const coco_lcm::llm_request_t& req);
/// Answers one (valid) request synchronously.
coco_lcm::llm_reply_t Answer(Gateway* gw, const coco_lcm::llm_request_t& req);

class RequestServer {
 public:
  /// Requests waiting for a worker at most; more are answered ERROR "busy" (re-asked later).
  static constexpr size_t kMaxQueued = 1024;
  /// Subscribes `request_channel`; replies go to `reply_channel`. A request is queued once:
  /// a re-send of one (same requester and id) still queued or being answered is dropped, so
  /// a requester that re-asks faster than the model answers cannot grow the queue.
  RequestServer(Gateway* gw, transport::Bus* bus, int workers, std::string request_channel,
                std::string reply_channel);
  ~RequestServer();
  RequestServer(const RequestServer&) = delete;
  RequestServer& operator=(const RequestServer&) = delete;

  /// Publishes every finished reply. Call from the loop thread (a Loop timer).
  int Pump();
  RequestServerStats stats() const;

 private:
  void OnRequest(const coco_lcm::llm_request_t& req);
  void Work();

  Gateway* gw_;
  transport::Bus* bus_;
  std::string reply_channel_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<coco_lcm::llm_request_t> in_;
  std::set<std::pair<std::string, int64_t>> active_;  // (requester, id) queued or in a worker
  std::deque<coco_lcm::llm_reply_t> out_;
  bool stop_ = false;
  std::vector<std::thread> workers_;
  RequestServerStats stats_;
};

}  // namespace coco::llm
