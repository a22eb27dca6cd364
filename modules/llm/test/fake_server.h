// A scripted HTTP/1.1 server on 127.0.0.1 (ephemeral port) for tests: each request is passed
// to a handler that returns the status, extra headers, body and an optional delay. One
// connection at a time; "Connection: close" after each reply.
#pragma once

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace coco::llm::test {

struct FakeRequest {
  std::string method, path, headers, body;
};
struct FakeResponse {
  int code = 200;
  std::string body;
  std::string extra_headers;  ///< "Name: value\r\n" lines
  double delay_s = 0;         ///< sleep before answering [s]
};

class FakeServer {
 public:
  using Handler = std::function<FakeResponse(const FakeRequest&)>;
  explicit FakeServer(Handler h);
  ~FakeServer();
  int port() const { return port_; }
  /// "http://127.0.0.1:<port>/v1"
  std::string base_url() const;
  int requests() const { return requests_.load(); }
  std::vector<FakeRequest> received();

 private:
  void Run();
  Handler handler_;
  int listen_fd_ = -1;
  int port_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<int> requests_{0};
  std::mutex mu_;
  std::vector<FakeRequest> received_;
  std::thread thread_;
};

/// A loopback port with nothing listening on it (connection refused).
int UnusedPort();

/// A /v1/completions-style reply in llama-server's content form with the given top tokens.
std::string ContentFormReply(const std::vector<std::pair<std::string, double>>& top);
/// The same in the old completions dict form.
std::string DictFormReply(const std::vector<std::pair<std::string, double>>& top);

}  // namespace coco::llm::test
