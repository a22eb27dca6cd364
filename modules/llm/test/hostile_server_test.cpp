// Hostile and broken model servers on 127.0.0.1 (a raw socket server in the test): one that
// streams an endless chunked body as fast as it can, one that declares a huge Content-Length,
// and one that answers slowly byte by byte. The client must refuse a body above
// max_reply_bytes as it arrives (memory bounded, the reason naming the URL and the bound) and
// give up on a trickle at request_timeout_s (naming the URL); the gateway must fall back.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "coco/llm/gateway.h"
#include "coco/llm/http_client.h"

namespace coco::llm {
namespace {

enum class Mode { kEndless, kHugeLength, kTrickle, kEmptyOnce };

/// Accepts connections and answers each the hostile way, until destroyed.
class HostileServer {
 public:
  explicit HostileServer(Mode mode) : mode_(mode) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    socklen_t len = sizeof a;
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    ::listen(fd_, 4);
    thread_ = std::thread([this] { Run(); });
  }
  ~HostileServer() {
    stop_ = true;
    ::shutdown(fd_, SHUT_RDWR);
    ::close(fd_);
    thread_.join();
  }
  std::string url() const {
    return "http://127.0.0.1:" + std::to_string(port_) + "/v1/completions";
  }
  int64_t sent() const { return sent_; }

 private:
  bool Send(int c, const std::string& s) {
    if (::send(c, s.data(), s.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(s.size())) return false;
    sent_ += static_cast<int64_t>(s.size());
    return true;
  }
  void Run() {
    while (!stop_) {
      const int c = ::accept(fd_, nullptr, nullptr);
      if (c < 0) return;
      char buf[4096];
      ::recv(c, buf, sizeof buf, 0);  // the request (small); its content does not matter
      if (mode_ == Mode::kEmptyOnce) {
        if (connections_++ > 0)  // the first connection is closed without a reply
          Send(c,
               "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: 2\r\n\r\n{}");
      } else if (mode_ == Mode::kEndless) {
        Send(c,
             "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nTransfer-Encoding: "
             "chunked\r\n\r\n");
        const std::string chunk(64 << 10, ' ');
        char head[32];
        std::snprintf(head, sizeof head, "%zx\r\n", chunk.size());
        // Up to 256 MiB: without a bound the client would hold all of it.
        for (int i = 0; i < 4096 && !stop_; ++i)
          if (!Send(c, head + chunk + "\r\n")) break;
      } else if (mode_ == Mode::kHugeLength) {
        Send(c,
             "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: "
             "10000000000\r\n\r\n{");
      } else {
        const std::string body = "{\"choices\": [{\"text\": \"" + std::string(2000, 'a') + "\"}]}";
        Send(c, "HTTP/1.1 200 OK\r\nContent-Type: application/json\r\nContent-Length: " +
                    std::to_string(body.size()) + "\r\n\r\n");
        for (size_t i = 0; i < body.size() && !stop_; ++i) {
          if (!Send(c, body.substr(i, 1))) break;
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        }
      }
      ::close(c);
    }
  }
  Mode mode_;
  int fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int64_t> sent_{0};
  int connections_ = 0;
  std::thread thread_;
};

int64_t RssKb() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stoll(line.substr(6));
  return -1;
}

HttpConfig Config() {
  HttpConfig c;
  c.request_timeout_s = 5.0;
  c.max_retries = 0;
  c.max_reply_bytes = 1 << 20;
  return c;
}

TEST(HostileServer, EndlessBodyIsRefusedAtTheBoundAsItArrives) {
  HostileServer srv(Mode::kEndless);
  HttpClient http(Config());
  const int64_t rss0 = RssKb();
  const auto t0 = std::chrono::steady_clock::now();
  const HttpResponse r = http.PostJson(srv.url(), "{}");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, HttpStatus::kReplyTooLarge) << ToString(r.status) << ": " << r.reason;
  EXPECT_NE(r.reason.find(srv.url()), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("max_reply_bytes"), std::string::npos) << r.reason;
  EXPECT_TRUE(r.body.empty());
  EXPECT_LT(s, 2.0) << "refused as it arrives, not at the timeout";
  EXPECT_LT(RssKb() - rss0, 16 * 1024) << "kB of RSS for a 1 MiB bound";
  EXPECT_LT(srv.sent(), 64 << 20);
}

TEST(HostileServer, DeclaredHugeLengthIsRefusedBeforeTheBody) {
  HostileServer srv(Mode::kHugeLength);
  HttpClient http(Config());
  const HttpResponse r = http.PostJson(srv.url(), "{}");
  EXPECT_EQ(r.status, HttpStatus::kReplyTooLarge) << ToString(r.status) << ": " << r.reason;
  EXPECT_NE(r.reason.find(srv.url()), std::string::npos) << r.reason;
}

TEST(HostileServer, TrickleIsCutAtTheRequestTimeout) {
  HostileServer srv(Mode::kTrickle);
  HttpConfig c = Config();
  c.request_timeout_s = 1.0;
  HttpClient http(c);
  const auto t0 = std::chrono::steady_clock::now();
  const HttpResponse r = http.PostJson(srv.url(), "{}");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, HttpStatus::kTimeout) << ToString(r.status) << ": " << r.reason;
  EXPECT_NE(r.reason.find(srv.url()), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("bytes received"), std::string::npos) << r.reason;
  EXPECT_GT(s, 0.9);
  EXPECT_LT(s, 2.0);
}

// A TCP handshake that does not finish (a lost SYN on a lossy link; here a listener whose
// accept queue is full, so the kernel drops the SYNs): the chaos soak's gateway reported it as
// "timeout after 60 s" (the request timeout) after 2 s and never tried again, so one lost
// packet cost the estimator a fallback prior. It is a connect failure, named as such, and
// retried like a refused connection.
TEST(HostileServer, AHandshakeThatDoesNotFinishIsAConnectFailureAndRetried) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  ::listen(fd, 0);
  std::vector<int> fill;  // never accepted: the queue is full, further SYNs are dropped
  for (int i = 0; i < 4; ++i) {
    const int c = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    ::connect(c, reinterpret_cast<sockaddr*>(&a), sizeof a);
    fill.push_back(c);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  HttpConfig c = Config();
  c.connect_timeout_s = 0.3;
  c.max_retries = 2;
  c.backoff_initial_s = 0.01;
  HttpClient http(c);
  const std::string url =
      "http://127.0.0.1:" + std::to_string(ntohs(a.sin_port)) + "/v1/completions";
  const HttpResponse r = http.PostJson(url, "{}");
  EXPECT_EQ(r.status, HttpStatus::kConnectFailed) << ToString(r.status) << ": " << r.reason;
  EXPECT_NE(r.reason.find("within connect_timeout_s"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find(url), std::string::npos) << r.reason;
  EXPECT_EQ(r.attempts, 3);
  for (int f : fill) ::close(f);
  ::close(fd);
}

TEST(HostileServer, AConnectionClosedWithoutAReplyIsTriedAgain) {
  HostileServer srv(Mode::kEmptyOnce);
  HttpConfig c = Config();
  c.max_retries = 1;
  c.backoff_initial_s = 0.01;
  HttpClient http(c);
  const HttpResponse r = http.PostJson(srv.url(), "{}");
  EXPECT_EQ(r.status, HttpStatus::kOk) << ToString(r.status) << ": " << r.reason;
  EXPECT_EQ(r.attempts, 2);
  EXPECT_EQ(r.body, "{}");
}

TEST(HostileServer, GatewayFallsBackNamingTheUrl) {
  HostileServer srv(Mode::kEndless);
  LlmConfig cfg;
  const std::string base = srv.url().substr(0, srv.url().rfind('/'));  // .../v1
  cfg.completions_base_url = base;
  cfg.embeddings_base_url = base;
  cfg.cache_path = "";
  cfg.prior.source = "model";
  cfg.prior_examples = 0;
  cfg.max_retries = 0;
  cfg.request_timeout_s = 5.0;
  cfg.max_reply_bytes = 1 << 20;
  Gateway gw(cfg);
  const Reply r = gw.Prior(PriorKind::kRoom, "toaster", {"kitchen", "bathroom", "garage"});
  EXPECT_EQ(r.status, ReplyStatus::kFallback) << r.reason;
  EXPECT_NE(r.reason.find("max_reply_bytes"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find(srv.url()), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace coco::llm
