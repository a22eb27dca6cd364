// The ROS master watchdog: probes the master every bridge.master_retry_s without blocking the
// LCM loop, connects the ROS side once it answers, and re-registers after a master restart
// (roscpp does not re-register with a new master by itself). Reports through the heartbeat.
#pragma once

#include <functional>
#include <string>

#include "coco/transport/bus.h"

namespace coco::ros1_bridge {

class MasterWatchdog {
 public:
  /// Also bounds roscpp's own master calls by `retry_s` (roscpp retries forever by default).
  /// `heartbeat` may be null; it says "degraded" until the master answers.
  MasterWatchdog(double retry_s, transport::Heartbeat* heartbeat);

  /// Every retry_s (sooner calls return at once): probes the master. Unreachable: marks it
  /// down. Reachable: a master other than the one registered with (a new pid) while
  /// `connected` -> `disconnect()`; then, if not connected, `connect()`.
  void Check(bool connected, const std::function<void()>& disconnect,
             const std::function<void()>& connect);

  /// Whether the master answered the last probe.
  bool up() const { return up_; }
  const std::string& uri() const { return uri_; }

 private:
  double retry_s_;
  transport::Heartbeat* heartbeat_;
  std::string uri_;
  bool up_ = false;
  double next_check_s_ = 0.0;
  int failures_ = 0;
  int pid_ = -1;  ///< pid of the master we registered with
};

}  // namespace coco::ros1_bridge
