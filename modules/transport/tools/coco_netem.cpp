// coco_netem: delay with jitter, duplication and reordering of a network namespace's packets,
// in userspace, for kernels without the netem qdisc. It serves one NFQUEUE: the kernel hands
// it every packet an iptables rule sends there, it holds each until its release time
// (netem_schedule.h: the model) and then accepts it; a duplicate is a copy injected through a
// raw socket at the release, which goes through the rules (and the queue) again. Loss is the
// iptables `statistic` match's, before the queue. As root, inside a private namespace only
// (scripts/lib/coco_chaos.py sets up the rules):
//
//   iptables -A INPUT -i lo -m statistic --mode random --probability 0.1 -j DROP
//   iptables -A INPUT -i lo -j NFQUEUE --queue-num 0 --queue-bypass
//   coco_netem --queue 0 --delay-ms 50 --jitter-ms 20 --duplicate-pct 1 --reorder-pct 1
//
// stdin takes new parameters, one line each ("delay_ms=200 jitter_ms=0"); stdout gets a
// line every --stats-period-s and at the end:
//   netem: t_s=T packets=N held=H held_max=M delay_mean_ms=D delay_max_ms=X duplicated=U
//          reordered=R dup_errors=E params: delay_ms=... jitter_ms=... duplicate_pct=...
//          reorder_pct=...
// SIGINT/SIGTERM: every held packet is let through, the last line printed, exit 0.
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <netinet/ip.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include "coco/core/cli.h"
#include "coco/core/util.h"
#include "netem_schedule.h"

namespace {

using coco::transport::NetemSchedule;

volatile sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

struct Held {
  uint32_t id;
  double arrived_s;
  std::vector<uint8_t> copy;  ///< the packet, if it is to be duplicated
};

struct Netem {
  NetemSchedule schedule{1};
  nfq_q_handle* qh = nullptr;
  int raw = -1;
  std::multimap<double, Held> held;  ///< by release time [s]
  int64_t packets = 0, duplicated = 0, reordered = 0, dup_errors = 0;
  size_t held_max = 0;
  double delay_sum_s = 0, delay_max_s = 0;
  int64_t released = 0;

  /// Lets through every packet due by `now_s` (all of them with `all`).
  void Release(double now_s, bool all = false) {
    while (!held.empty() && (all || held.begin()->first <= now_s)) {
      Held h = std::move(held.begin()->second);
      held.erase(held.begin());
      nfq_set_verdict(qh, h.id, NF_ACCEPT, 0, nullptr);
      const double d = now_s - h.arrived_s;
      delay_sum_s += d;
      delay_max_s = std::max(delay_max_s, d);
      ++released;
      if (!h.copy.empty()) Inject(h.copy);
    }
  }

  void Inject(const std::vector<uint8_t>& pkt) {
    if (pkt.size() < sizeof(iphdr)) return;
    const auto* ip = reinterpret_cast<const iphdr*>(pkt.data());
    sockaddr_in dst{};
    dst.sin_family = AF_INET;
    dst.sin_addr.s_addr = ip->daddr;
    if (::sendto(raw, pkt.data(), pkt.size(), 0, reinterpret_cast<sockaddr*>(&dst), sizeof dst) < 0)
      ++dup_errors;
    else
      ++duplicated;
  }

  void Print(double t_s) const {
    std::printf(
        "netem: t_s=%.1f packets=%lld held=%zu held_max=%zu delay_mean_ms=%.2f "
        "delay_max_ms=%.2f duplicated=%lld reordered=%lld dup_errors=%lld params: %s\n",
        t_s, static_cast<long long>(packets), held.size(), held_max,
        released ? 1e3 * delay_sum_s / released : 0.0, 1e3 * delay_max_s,
        static_cast<long long>(duplicated), static_cast<long long>(reordered),
        static_cast<long long>(dup_errors), Describe(schedule.params()).c_str());
    std::fflush(stdout);
  }
};

uint64_t FlowKey(const unsigned char* p, int len) {
  if (len < static_cast<int>(sizeof(iphdr))) return 0;
  const auto* ip = reinterpret_cast<const iphdr*>(p);
  uint64_t k = (static_cast<uint64_t>(ip->saddr) * 1000003u) ^ ip->daddr ^
               (static_cast<uint64_t>(ip->protocol) << 56);
  const int hl = ip->ihl * 4;
  if ((ip->protocol == IPPROTO_UDP || ip->protocol == IPPROTO_TCP) && len >= hl + 4) {
    uint32_t ports;
    std::memcpy(&ports, p + hl, 4);
    k = k * 31 + ports;
  }
  return k;
}

int OnPacket(nfq_q_handle*, nfgenmsg*, nfq_data* nfa, void* data) {
  auto* n = static_cast<Netem*>(data);
  const nfqnl_msg_packet_hdr* ph = nfq_get_msg_packet_hdr(nfa);
  if (!ph) return 0;
  const uint32_t id = ntohl(ph->packet_id);
  unsigned char* payload = nullptr;
  const int len = nfq_get_payload(nfa, &payload);
  const double now = coco::core::MonotonicSeconds();
  const auto d = n->schedule.Decide(FlowKey(payload, len), now);
  ++n->packets;
  n->reordered += d.reordered;
  Held h{id, now, {}};
  if (d.duplicate && len > 0) h.copy.assign(payload, payload + len);
  n->held.emplace(d.release_s, std::move(h));
  n->held_max = std::max(n->held_max, n->held.size());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_netem: delay, jitter, duplication and reordering on an NFQUEUE (root)"};
  int queue = 0;
  double delay_ms = 0, jitter_ms = 0, dup_pct = 0, reorder_pct = 0, stats_s = 5;
  uint64_t seed = 1;
  app.add_option("--queue", queue, "NFQUEUE number")->check(CLI::Range(0, 65535));
  app.add_option("--delay-ms", delay_ms, "mean delay [ms]")->check(coco::core::AtLeast(0));
  app.add_option("--jitter-ms", jitter_ms, "uniform +- jitter [ms]")->check(coco::core::AtLeast(0));
  app.add_option("--duplicate-pct", dup_pct, "duplicated packets [%]")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--reorder-pct", reorder_pct, "packets sent ahead of their flow [%]")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--seed", seed, "random seed");
  app.add_option("--stats-period-s", stats_s, "stats line period [s]")->check(coco::core::Above(0));
  if (const int rc = coco::core::ParseCli(app, argc, argv); rc >= 0) return rc;

  Netem n;
  n.schedule = NetemSchedule(seed);
  coco::transport::NetemParams p;
  p.delay_s = delay_ms * 1e-3;
  p.jitter_s = jitter_ms * 1e-3;
  p.duplicate = dup_pct / 100;
  p.reorder = reorder_pct / 100;
  n.schedule.set_params(p);

  nfq_handle* h = nfq_open();
  if (!h) {
    std::fprintf(stderr,
                 "coco_netem: nfq_open failed: %s (root? CONFIG_NETFILTER_NETLINK_QUEUE?)\n",
                 std::strerror(errno));
    return 1;
  }
  n.qh = nfq_create_queue(h, static_cast<uint16_t>(queue), &OnPacket, &n);
  if (!n.qh) {
    std::fprintf(stderr, "coco_netem: cannot bind NFQUEUE %d: %s (in use?)\n", queue,
                 std::strerror(errno));
    return 1;
  }
  nfq_set_mode(n.qh, NFQNL_COPY_PACKET, 0xffff);
  nfq_set_queue_maxlen(n.qh, 65536);
  // A full queue or netlink buffer lets packets through (undelayed) rather than dropping.
  nfq_set_queue_flags(n.qh, NFQA_CFG_F_FAIL_OPEN, NFQA_CFG_F_FAIL_OPEN);
  nfnl_rcvbufsiz(nfq_nfnlh(h), 32u << 20);
  const int fd = nfq_fd(h);
  int one = 1;
  ::setsockopt(fd, SOL_NETLINK, NETLINK_NO_ENOBUFS, &one, sizeof one);
  n.raw = ::socket(AF_INET, SOCK_RAW, IPPROTO_RAW);
  if (n.raw < 0) {
    std::fprintf(stderr, "coco_netem: raw socket: %s\n", std::strerror(errno));
    return 1;
  }
  ::signal(SIGINT, OnSignal);
  ::signal(SIGTERM, OnSignal);
  ::signal(SIGPIPE, SIG_IGN);
  std::fprintf(stderr, "coco_netem: queue %d, %s, seed %llu\n", queue, Describe(p).c_str(),
               static_cast<unsigned long long>(seed));
  const double t0 = coco::core::MonotonicSeconds();
  double next_stats = t0 + stats_s, next_prune = t0 + 1;
  std::vector<char> buf(1 << 20);
  std::string line;
  bool stdin_open = true;
  while (!g_stop) {
    const double now = coco::core::MonotonicSeconds();
    double wait = std::min(next_stats, next_prune) - now;
    if (!n.held.empty()) wait = std::min(wait, n.held.begin()->first - now);
    pollfd fds[2] = {{fd, POLLIN, 0}, {stdin_open ? 0 : -1, POLLIN, 0}};
    const int r = ::poll(fds, 2, static_cast<int>(std::ceil(std::max(0.0, wait) * 1e3)));
    if (r < 0 && errno != EINTR) break;
    if (r > 0 && (fds[0].revents & POLLIN)) {
      for (int k = 0; k < 64; ++k) {  // drain what is there, then release on time
        const ssize_t got = ::recv(fd, buf.data(), buf.size(), MSG_DONTWAIT);
        if (got <= 0) break;
        nfq_handle_packet(h, buf.data(), static_cast<int>(got));
      }
    }
    if (r > 0 && (fds[1].revents & (POLLIN | POLLHUP))) {
      char c[512];
      const ssize_t got = ::read(0, c, sizeof c);
      if (got <= 0) stdin_open = false;
      for (ssize_t i = 0; i < got; ++i) {
        if (c[i] != '\n') {
          line += c[i];
          continue;
        }
        try {
          coco::transport::NetemParams q = n.schedule.params();
          coco::transport::ParseNetemParams(line, &q);
          n.schedule.set_params(q);
          std::fprintf(stderr, "coco_netem: now %s\n", Describe(q).c_str());
        } catch (const std::exception& e) {
          std::fprintf(stderr, "coco_netem: %s (line '%s' ignored)\n", e.what(), line.c_str());
        }
        line.clear();
      }
    }
    const double after = coco::core::MonotonicSeconds();
    n.Release(after);
    if (after >= next_prune) {
      n.schedule.Prune(after);
      next_prune = after + 1;
    }
    if (after >= next_stats) {
      n.Print(after - t0);
      next_stats = after + stats_s;
    }
  }
  n.Release(coco::core::MonotonicSeconds(), true);  // let everything through
  n.Print(coco::core::MonotonicSeconds() - t0);
  nfq_destroy_queue(n.qh);
  nfq_close(h);
  return 0;
}
