#include "master_watchdog.h"

#include <ros/ros.h>
#include <spdlog/spdlog.h>

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>

#include "coco/core/util.h"

namespace coco::ros1_bridge {
namespace {

// Whether a TCP connection to host:port opens within timeout_ms. roscpp's own master calls
// block until the kernel's TCP timeout (minutes) when the robot is off the network; this
// probe keeps the LCM loop (world, heartbeat, rejections) responsive meanwhile.
bool TcpReachable(const std::string& host, uint32_t port, int timeout_ms) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res) != 0) return false;
  bool ok = false;
  for (addrinfo* ai = res; ai && !ok; ai = ai->ai_next) {
    const int fd = ::socket(ai->ai_family, ai->ai_socktype | SOCK_NONBLOCK, ai->ai_protocol);
    if (fd < 0) continue;
    if (::connect(fd, ai->ai_addr, ai->ai_addrlen) == 0) {
      ok = true;
    } else if (errno == EINPROGRESS) {
      pollfd p{fd, POLLOUT, 0};
      int err = 0;
      socklen_t len = sizeof(err);
      ok = ::poll(&p, 1, timeout_ms) == 1 &&
           ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len) == 0 && err == 0;
    }
    ::close(fd);
  }
  ::freeaddrinfo(res);
  return ok;
}

// The master's process id (getPid), or -1 if it does not answer. A changed pid means the
// master was restarted.
int MasterPid() {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  if (!ros::master::execute("getPid", args, result, payload, false)) return -1;
  return payload.getType() == XmlRpc::XmlRpcValue::TypeInt ? static_cast<int>(payload) : 0;
}

}  // namespace

MasterWatchdog::MasterWatchdog(double retry_s, transport::Heartbeat* heartbeat)
    : retry_s_(retry_s), heartbeat_(heartbeat), uri_(ros::master::getURI()) {
  ros::master::setRetryTimeout(ros::WallDuration(retry_s_));
  if (heartbeat_) heartbeat_->set_status("degraded", "ROS master not contacted yet");
}

void MasterWatchdog::Check(bool connected, const std::function<void()>& disconnect,
                           const std::function<void()>& connect) {
  const double now = core::MonotonicSeconds();
  if (now < next_check_s_) return;
  next_check_s_ = now + retry_s_;
  const int pid =
      TcpReachable(ros::master::getHost(), ros::master::getPort(), 500) ? MasterPid() : -1;
  if (pid < 0) {
    // First failure and then every ~30 s, so a long outage does not flood the log.
    const int every = std::max(1, static_cast<int>(30.0 / retry_s_));
    if (failures_ % every == 0) {
      spdlog::warn("ROS master at {} unreachable, retrying every {} s", uri_, retry_s_);
    }
    ++failures_;
    if (heartbeat_) heartbeat_->set_status("degraded", "ROS master at " + uri_ + " unreachable");
    up_ = false;
    return;
  }
  if (connected && pid != pid_) {
    // A new master: drop every ROS object, restart roscpp and register again.
    spdlog::warn("ROS master at {} was restarted (pid {} -> {}): re-registering", uri_, pid_, pid);
    disconnect();
    connected = false;
  }
  if (!connected) {
    connect();
    pid_ = pid;
  }
  if (!up_) {
    failures_ = 0;
    up_ = true;
    spdlog::info("connected to ROS master at {}", uri_);
    if (heartbeat_) heartbeat_->set_status("ok");
  }
}

}  // namespace coco::ros1_bridge
