// A small JSON-over-HTTP POST client on libcurl: timeouts, retries with exponential backoff and
// seeded jitter on HTTP 429/5xx, on connections that could not be made (refused, or a
// handshake not done within connect_timeout_s: a lost SYN on a lossy link) and on connections
// that broke before a whole reply came (Retry-After honoured, capped), and a concurrency limit.
//
// Every reply is bounded: a body longer than `max_reply_bytes` is refused as it arrives
// (kReplyTooLarge, the reason names the URL and the bound), so a broken or hostile server that
// streams without end cannot exhaust the robot's memory; one that trickles byte by byte is
// bounded by `request_timeout_s` (kTimeout, with the bytes received).
//
// The API key is read from the environment variable named in the config once, sent only as
// an Authorization header, and scrubbed from every reason string this class produces.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <random>
#include <string>

namespace coco::llm {

struct HttpConfig {
  double connect_timeout_s = 2.0;   ///< [s]
  double request_timeout_s = 60.0;  ///< [s]
  int max_retries = 3;              ///< extra attempts on 429/5xx and on connect failures
  double backoff_initial_s = 0.25;  ///< [s]
  double backoff_max_s = 8.0;       ///< [s], also caps Retry-After
  int max_concurrency = 2;
  /// Largest reply body accepted [bytes]; llama-server's largest reply here is ~100 kB.
  int64_t max_reply_bytes = 4 << 20;
  uint64_t seed = 1;
  std::string api_key_env;  ///< env var NAME ("" = no Authorization header)
};

enum class HttpStatus {
  kOk,              ///< HTTP 2xx
  kHttpError,       ///< a non-2xx status after retries (code in `code`)
  kConnectFailed,   ///< refused / unreachable / DNS / no handshake within connect_timeout_s
  kTimeout,         ///< connect or request timeout
  kTransportError,  ///< any other libcurl error
  kReplyTooLarge,   ///< the body passed max_reply_bytes: refused, not retried
};
const char* ToString(HttpStatus s);

struct HttpResponse {
  HttpStatus status = HttpStatus::kTransportError;
  long code = 0;           ///< HTTP status code of the last attempt (0 if none)
  std::string body;        ///< body of the last attempt
  std::string reason;      ///< human-readable failure reason ("" on kOk); never holds the key
  int attempts = 0;        ///< HTTP attempts made
  bool transient = false;  ///< a transport error worth another attempt (empty reply, reset)
  double waited_s = 0;     ///< total backoff sleep [s]
};

class HttpClient {
 public:
  explicit HttpClient(HttpConfig cfg);
  ~HttpClient();
  HttpClient(const HttpClient&) = delete;
  HttpClient& operator=(const HttpClient&) = delete;

  /// POSTs `json_body` to `url` (Content-Type: application/json). Thread-safe; never throws
  /// for network or server failures (they are in the returned status).
  HttpResponse PostJson(const std::string& url, const std::string& json_body);

  /// HTTP attempts made so far (each retry counts).
  int64_t attempts() const { return attempts_.load(); }
  bool has_api_key() const { return !api_key_.empty(); }
  /// Replaces every occurrence of the API key in `text` by "***".
  std::string Scrub(std::string text) const;

 private:
  HttpResponse PostOnce(const std::string& url, const std::string& body, double* retry_after_s);
  double BackoffDelay(int retry_index, double retry_after_s);

  HttpConfig cfg_;
  std::string api_key_;
  std::atomic<int64_t> attempts_{0};
  std::mutex rng_mu_;
  std::mt19937_64 rng_;
  std::mutex slots_mu_;
  std::condition_variable slots_cv_;
  int in_flight_ = 0;
};

}  // namespace coco::llm
