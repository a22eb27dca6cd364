#include "coco/llm/http_client.h"

#include <curl/curl.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <thread>

namespace coco::llm {
namespace {

// curl_global_init is not thread-safe: do it once, before any handle exists.
void GlobalInitOnce() {
  static const CURLcode rc = curl_global_init(CURL_GLOBAL_DEFAULT);
  if (rc != CURLE_OK) throw std::runtime_error("curl_global_init failed");
}

struct BodyState {
  std::string* body = nullptr;
  int64_t max_bytes = 0;
  bool too_large = false;
};

size_t WriteBody(char* data, size_t size, size_t n, void* user) {
  auto* st = static_cast<BodyState*>(user);
  if (static_cast<int64_t>(st->body->size() + size * n) > st->max_bytes) {
    st->too_large = true;
    return 0;  // curl aborts the transfer (CURLE_WRITE_ERROR)
  }
  st->body->append(data, size * n);
  return size * n;
}

struct HeaderState {
  double retry_after_s = -1;  ///< < 0: absent
};

size_t ReadHeader(char* data, size_t size, size_t n, void* user) {
  std::string line(data, size * n);
  auto* st = static_cast<HeaderState*>(user);
  const std::string name = "retry-after:";
  if (line.size() > name.size()) {
    std::string head = line.substr(0, name.size());
    std::transform(head.begin(), head.end(), head.begin(), ::tolower);
    if (head == name) {
      // Seconds form only; an HTTP-date falls back to our own backoff.
      char* end = nullptr;
      const double v = std::strtod(line.c_str() + name.size(), &end);
      if (end != line.c_str() + name.size() && v >= 0) st->retry_after_s = v;
    }
  }
  return size * n;
}

bool Connected(CURL* h) {
  curl_off_t t = 0;
  return curl_easy_getinfo(h, CURLINFO_CONNECT_TIME_T, &t) == CURLE_OK && t > 0;
}

}  // namespace

const char* ToString(HttpStatus s) {
  switch (s) {
    case HttpStatus::kOk:
      return "ok";
    case HttpStatus::kHttpError:
      return "http_error";
    case HttpStatus::kConnectFailed:
      return "connect_failed";
    case HttpStatus::kTimeout:
      return "timeout";
    case HttpStatus::kTransportError:
      return "transport_error";
    case HttpStatus::kReplyTooLarge:
      return "reply_too_large";
  }
  return "?";
}

HttpClient::HttpClient(HttpConfig cfg) : cfg_(std::move(cfg)), rng_(cfg_.seed) {
  GlobalInitOnce();
  if (cfg_.max_concurrency < 1) cfg_.max_concurrency = 1;
  if (!cfg_.api_key_env.empty()) {
    if (const char* k = std::getenv(cfg_.api_key_env.c_str())) api_key_ = k;
  }
}

HttpClient::~HttpClient() = default;

std::string HttpClient::Scrub(std::string text) const {
  if (api_key_.empty()) return text;
  for (size_t p = text.find(api_key_); p != std::string::npos; p = text.find(api_key_, p)) {
    text.replace(p, api_key_.size(), "***");
    p += 3;
  }
  return text;
}

double HttpClient::BackoffDelay(int retry_index, double retry_after_s) {
  if (retry_after_s >= 0) return std::min(retry_after_s, cfg_.backoff_max_s);
  const double base =
      std::min(cfg_.backoff_max_s, cfg_.backoff_initial_s * std::pow(2.0, retry_index));
  std::lock_guard<std::mutex> lock(rng_mu_);
  // "Equal jitter": half fixed, half random, so concurrent clients spread out.
  std::uniform_real_distribution<double> u(0.5, 1.0);
  return base * u(rng_);
}

HttpResponse HttpClient::PostOnce(const std::string& url, const std::string& body,
                                  double* retry_after_s) {
  HttpResponse r;
  CURL* h = curl_easy_init();
  if (!h) {
    r.reason = "curl_easy_init failed";
    return r;
  }
  HeaderState hs;
  BodyState bs{&r.body, cfg_.max_reply_bytes, false};
  curl_slist* headers = nullptr;
  headers = curl_slist_append(headers, "Content-Type: application/json");
  std::string auth;
  if (!api_key_.empty()) {
    auth = "Authorization: Bearer " + api_key_;
    headers = curl_slist_append(headers, auth.c_str());
  }
  curl_easy_setopt(h, CURLOPT_URL, url.c_str());
  curl_easy_setopt(h, CURLOPT_HTTPHEADER, headers);
  curl_easy_setopt(h, CURLOPT_POSTFIELDS, body.data());
  curl_easy_setopt(h, CURLOPT_POSTFIELDSIZE, static_cast<long>(body.size()));
  curl_easy_setopt(h, CURLOPT_WRITEFUNCTION, WriteBody);
  curl_easy_setopt(h, CURLOPT_WRITEDATA, &bs);
  // A declared Content-Length above the bound is refused before the body comes.
  curl_easy_setopt(h, CURLOPT_MAXFILESIZE_LARGE, static_cast<curl_off_t>(cfg_.max_reply_bytes));
  curl_easy_setopt(h, CURLOPT_HEADERFUNCTION, ReadHeader);
  curl_easy_setopt(h, CURLOPT_HEADERDATA, &hs);
  curl_easy_setopt(h, CURLOPT_NOSIGNAL, 1L);  // required with threads
  curl_easy_setopt(h, CURLOPT_CONNECTTIMEOUT_MS, static_cast<long>(cfg_.connect_timeout_s * 1e3));
  curl_easy_setopt(h, CURLOPT_TIMEOUT_MS, static_cast<long>(cfg_.request_timeout_s * 1e3));
  curl_easy_setopt(h, CURLOPT_NOPROXY, "127.0.0.1,localhost,::1");
  char errbuf[CURL_ERROR_SIZE] = {0};
  curl_easy_setopt(h, CURLOPT_ERRORBUFFER, errbuf);

  const CURLcode rc = curl_easy_perform(h);
  bool transient = false;
  ++attempts_;
  r.attempts = 1;
  if (rc == CURLE_OK) {
    curl_easy_getinfo(h, CURLINFO_RESPONSE_CODE, &r.code);
    if (r.code >= 200 && r.code < 300) {
      r.status = HttpStatus::kOk;
    } else {
      r.status = HttpStatus::kHttpError;
      r.reason = "HTTP " + std::to_string(r.code) + " from " + url + ": " + r.body.substr(0, 200);
    }
  } else {
    const std::string detail = errbuf[0] ? errbuf : curl_easy_strerror(rc);
    if (bs.too_large || rc == CURLE_FILESIZE_EXCEEDED) {
      r.status = HttpStatus::kReplyTooLarge;
      r.reason = "reply from " + url + " exceeds llm.max_reply_bytes (" +
                 std::to_string(cfg_.max_reply_bytes) + " bytes): refused after " +
                 std::to_string(r.body.size()) + " bytes";
      r.body.clear();
      r.body.shrink_to_fit();
    } else if (rc == CURLE_OPERATION_TIMEDOUT && !Connected(h)) {
      // The TCP handshake did not finish in connect_timeout_s (a lost SYN on a lossy link):
      // a connect failure (retried), not the request's timeout.
      r.status = HttpStatus::kConnectFailed;
      r.reason = "cannot connect to " + url + " within connect_timeout_s " +
                 std::to_string(cfg_.connect_timeout_s) + " s: " + detail;
    } else if (rc == CURLE_OPERATION_TIMEDOUT) {
      r.status = HttpStatus::kTimeout;
      r.reason = "timeout after " + std::to_string(cfg_.request_timeout_s) + " s on " + url + " (" +
                 detail + ")";
    } else if (rc == CURLE_COULDNT_CONNECT || rc == CURLE_COULDNT_RESOLVE_HOST) {
      r.status = HttpStatus::kConnectFailed;
      r.reason = "cannot connect to " + url + " (server down?): " + detail;
    } else {
      r.status = HttpStatus::kTransportError;
      r.reason = "transport error on " + url + ": " + detail;
      // The connection broke before a whole reply came (seen once in the chaos soak at 10 %
      // loss: "Empty reply from server"): as transient as a failed connect.
      transient = rc == CURLE_GOT_NOTHING || rc == CURLE_RECV_ERROR || rc == CURLE_SEND_ERROR ||
                  rc == CURLE_PARTIAL_FILE;
    }
  }
  *retry_after_s = hs.retry_after_s;
  r.transient = transient;
  curl_slist_free_all(headers);
  curl_easy_cleanup(h);
  r.reason = Scrub(r.reason);
  return r;
}

HttpResponse HttpClient::PostJson(const std::string& url, const std::string& json_body) {
  // Concurrency limit: a counting semaphore over the whole request, retries included.
  {
    std::unique_lock<std::mutex> lock(slots_mu_);
    slots_cv_.wait(lock, [&] { return in_flight_ < cfg_.max_concurrency; });
    ++in_flight_;
  }
  HttpResponse last;
  int attempts = 0;
  double waited = 0;
  for (int i = 0;; ++i) {
    double retry_after = -1;
    last = PostOnce(url, json_body, &retry_after);
    ++attempts;
    // 429/5xx, and a connection that could not be made (refused, or a lost handshake on a
    // lossy link): the next attempt may well work. A timeout after connecting is not retried
    // (the model is slow: asking again doubles the wait).
    const bool retryable = (last.status == HttpStatus::kHttpError &&
                            (last.code == 429 || (last.code >= 500 && last.code < 600))) ||
                           last.status == HttpStatus::kConnectFailed || last.transient;
    if (!retryable || i >= cfg_.max_retries) break;
    const double d = BackoffDelay(i, retry_after);
    waited += d;
    std::this_thread::sleep_for(std::chrono::duration<double>(d));
  }
  {
    std::lock_guard<std::mutex> lock(slots_mu_);
    --in_flight_;
  }
  slots_cv_.notify_one();
  last.attempts = attempts;
  last.waited_s = waited;
  if (last.status != HttpStatus::kOk && attempts > 1)
    last.reason += " (after " + std::to_string(attempts) + " attempts)";
  return last;
}

}  // namespace coco::llm
