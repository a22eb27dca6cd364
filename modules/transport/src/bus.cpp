#include "coco/transport/bus.h"

#include <poll.h>
#include <signal.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "coco/core/util.h"
#include "coco/transport/channels.h"
#include "coco_lcm/heartbeat_t.hpp"

namespace coco::transport {

struct Bus::RawSub {
  Bus* bus;
  std::string channel;
  std::function<void(const void*, int)> fn;
  void Handle(const lcm::ReceiveBuffer* rbuf, const std::string& /*chan*/) {
    // Never let an exception reach LCM's C code.
    try {
      const int64_t before = bus->stats_.decode_errors;
      fn(rbuf->data, static_cast<int>(rbuf->data_size));
      if (bus->stats_.decode_errors == before) ++bus->stats_.received;
    } catch (const std::exception& e) {
      ++bus->stats_.invalid;
      bus->NoteError(channel, std::string("rejected message: ") + e.what());
    } catch (...) {
      ++bus->stats_.invalid;
      bus->NoteError(channel, "rejected message: unknown exception");
    }
  }
};

Bus::Bus(const std::string& url) : url_(url), lcm_(url) {
  if (url_.empty()) {
    const char* env = std::getenv("LCM_DEFAULT_URL");
    url_ = env ? env : "udpm://239.255.76.67:7667?ttl=0";
  }
  if (!lcm_.good()) {
    throw std::runtime_error("cannot initialise LCM with URL '" + url_ +
                             "' (for udpm run inside scripts/coco-launch --isolated; "
                             "tests use memq://)");
  }
}

Bus::~Bus() = default;

void Bus::SubscribeRaw(const std::string& channel, std::function<void(const void*, int)> fn) {
  auto sub = std::make_unique<RawSub>();
  sub->bus = this;
  sub->channel = channel;
  sub->fn = std::move(fn);
  lcm_.subscribe(channel, &RawSub::Handle, sub.get());
  subs_.push_back(std::move(sub));
}

void Bus::NoteError(const std::string& channel, const std::string& what) {
  stats_.last_error = "channel " + channel + ": " + what;
  ErrorLog& e = error_log_[channel];
  const double now = core::MonotonicSeconds();
  if (now - e.last_log_s < kErrorLogPeriodS) {
    ++e.suppressed;  // a flood: counted, summed up once per period
    return;
  }
  if (e.suppressed > 0) {
    spdlog::warn(
        "channel {}: flood of bad messages: {} more in {:.1f} s not logged one by one; "
        "latest: {}",
        channel, e.suppressed, now - e.last_log_s, what);
  } else {
    spdlog::warn("{}", stats_.last_error);
  }
  e.last_log_s = now;
  e.suppressed = 0;
}

void Bus::FlushErrorLog() {
  const double now = core::MonotonicSeconds();
  for (auto& [channel, e] : error_log_) {
    if (e.suppressed == 0 || now - e.last_log_s < kErrorLogPeriodS) continue;
    spdlog::warn("channel {}: flood of bad messages: {} more in {:.1f} s not logged one by one",
                 channel, e.suppressed, now - e.last_log_s);
    e.last_log_s = now;
    e.suppressed = 0;
  }
}

int Bus::Handle(int timeout_ms) { return lcm_.handleTimeout(timeout_ms); }

void Bus::Drain() {
  while (lcm_.handleTimeout(0) > 0) {
  }
}

int Bus::fileno() { return lcm_.getFileno(); }

namespace {
int g_signal_pipe[2] = {-1, -1};
void OnSignal(int sig) {
  const char c = static_cast<char>(sig);
  if (g_signal_pipe[1] >= 0) {
    ssize_t r = ::write(g_signal_pipe[1], &c, 1);
    (void)r;
  }
}
}  // namespace

Loop::Loop(Bus* bus) : bus_(bus) {
  if (g_signal_pipe[0] < 0) {
    if (::pipe(g_signal_pipe) != 0) throw std::runtime_error("pipe() failed");
  }
  struct sigaction sa {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  ::signal(SIGPIPE, SIG_IGN);
}

Loop::~Loop() = default;

int Loop::AddTimer(double period_s, std::function<void()> fn) {
  timers_.push_back({period_s, core::MonotonicSeconds() + period_s, std::move(fn)});
  return static_cast<int>(timers_.size()) - 1;
}

int Loop::Run() {
  const int lcm_fd = bus_->fileno();
  while (!stop_) {
    const double now = core::MonotonicSeconds();
    double wait_s = 0.2;
    for (const auto& t : timers_) wait_s = std::min(wait_s, std::max(0.0, t.next_s - now));
    pollfd fds[2] = {{lcm_fd, POLLIN, 0}, {g_signal_pipe[0], POLLIN, 0}};
    const int n = ::poll(fds, 2, static_cast<int>(std::ceil(wait_s * 1000.0)));
    if (n < 0 && errno != EINTR) {
      spdlog::error("poll failed: errno {}", errno);
      return 1;
    }
    if (n > 0 && (fds[1].revents & POLLIN)) {
      char c;
      ssize_t r = ::read(g_signal_pipe[0], &c, 1);
      (void)r;
      spdlog::info("signal {} received, stopping", static_cast<int>(c));
      stop_ = true;
      break;
    }
    if (n > 0 && (fds[0].revents & POLLIN)) {
      if (bus_->Handle(0) < 0) spdlog::warn("LCM handle error on {}", bus_->url());
    }
    const double after = core::MonotonicSeconds();
    for (auto& t : timers_) {
      if (after >= t.next_s) {
        t.next_s = after + t.period_s;
        try {
          t.fn();
        } catch (const std::exception& e) {
          spdlog::error("timer callback failed: {}", e.what());
        }
      }
    }
  }
  return 0;
}

Heartbeat::Heartbeat(Bus* bus, Loop* loop, std::string process, double period_s)
    : bus_(bus), process_(std::move(process)), start_s_(core::MonotonicSeconds()) {
  if (loop) loop->AddTimer(period_s, [this] { Publish(); });
}

void Heartbeat::set_status(std::string status, std::string detail) {
  status_ = std::move(status);
  detail_ = std::move(detail);
}

void Heartbeat::Publish() {
  bus_->FlushErrorLog();
  coco_lcm::heartbeat_t hb;
  hb.utime = core::NowUtime();
  hb.process = process_;
  hb.pid = static_cast<int32_t>(::getpid());
  hb.seq = seq_++;
  hb.uptime_s = core::MonotonicSeconds() - start_s_;
  const BusStats& s = bus_->stats();
  hb.messages_received = s.received;
  hb.decode_errors = s.decode_errors + s.invalid;
  hb.status = status_;
  hb.detail = detail_.empty() ? s.last_error : detail_;
  bus_->Publish(kHeartbeat, hb);
}

}  // namespace coco::transport
