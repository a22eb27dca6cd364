// Gateway: construction, the response cache, the HTTP call with its fallback, and the
// dispatch of an estimator query (Ask). Priors: gateway_priors.cpp; toggler, descriptions,
// embeddings and similarity: gateway_semantics.cpp.
#include "coco/llm/gateway.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "coco/core/util.h"
#include "coco/llm/cache.h"
#include "coco/llm/http_client.h"
#include "coco/llm/openai.h"
#include "coco/llm/prompts.h"
#include "coco/llm/scoring.h"

#include "gateway_detail.h"

namespace coco::llm {

using nlohmann::json;

const char* ToString(ReplyStatus s) {
  switch (s) {
    case ReplyStatus::kOk:
      return "ok";
    case ReplyStatus::kFallback:
      return "fallback";
    case ReplyStatus::kError:
      return "error";
  }
  return "?";
}

Gateway::Gateway(LlmConfig cfg, CacheMode mode) : cfg_(std::move(cfg)), cache_mode_(mode) {
  cfg_.Validate();
  HttpConfig h;
  h.connect_timeout_s = cfg_.connect_timeout_s;
  h.request_timeout_s = cfg_.request_timeout_s;
  h.max_retries = cfg_.max_retries;
  h.backoff_initial_s = cfg_.backoff_initial_s;
  h.backoff_max_s = cfg_.backoff_max_s;
  h.max_concurrency = cfg_.max_concurrency;
  h.max_reply_bytes = cfg_.max_reply_bytes;
  h.seed = static_cast<uint64_t>(cfg_.seed);
  h.api_key_env = cfg_.api_key_env;
  http_ = std::make_unique<HttpClient>(h);
  if (!cfg_.cache_path.empty()) {
    if (cache_mode_ == CacheMode::kRequired) {
      cache_ = std::make_shared<ResponseCache>(cfg_.cache_path);
    } else {
      std::lock_guard<std::mutex> lock(cache_mu_);
      OpenCache();
    }
  }
  if (cfg_.NeedsPriorData())
    prior_data_ = LoadPriorData(cfg_);  // llm.prior_data_file, or the annotations
  if (cfg_.prior.source == "calibrated")
    calibration_ = std::make_unique<const PriorCalibration>(LoadPriorCalibration(
        cfg_.prior.calibration(),
        CalibrationModelTag(cfg_.model, cfg_.prior_mode, cfg_.prior_examples)));
}

Gateway::~Gateway() = default;

void Gateway::OpenCache() {
  try {
    cache_ = std::make_shared<ResponseCache>(cfg_.cache_path);
    if (!cache_open_error_.empty()) spdlog::info("llm cache '{}' open again", cfg_.cache_path);
    cache_open_error_.clear();
  } catch (const std::exception& e) {
    if (cache_open_error_.empty())
      spdlog::error("{}; answering without the cache, retried every {:g} s", e.what(),
                    cfg_.cache_retry_s);
    cache_open_error_ = e.what();
    cache_retry_at_s_ = core::MonotonicSeconds() + cfg_.cache_retry_s;
  }
}

std::shared_ptr<ResponseCache> Gateway::Cache() {
  std::lock_guard<std::mutex> lock(cache_mu_);
  if (!cache_ && cache_mode_ == CacheMode::kOptional && !cfg_.cache_path.empty() &&
      core::MonotonicSeconds() >= cache_retry_at_s_)
    OpenCache();
  return cache_;
}

std::string Gateway::cache_problem() const {
  std::lock_guard<std::mutex> lock(cache_mu_);
  if (!cache_open_error_.empty()) return "cache unavailable: " + cache_open_error_;
  if (!cache_write_error_.empty())
    return "cache writes failing (" + std::to_string(cache_write_errors_.load()) +
           " in all): " + cache_write_error_;
  return "";
}

GatewayStats Gateway::stats() const {
  GatewayStats s;
  s.http_calls = http_calls_;
  s.http_attempts = http_->attempts();
  s.cache_hits = cache_hits_;
  s.fallbacks = fallbacks_;
  s.errors = errors_;
  s.cache_write_errors = cache_write_errors_;
  return s;
}

Gateway::CallResult Gateway::Call(const std::string& base_url, const std::string& endpoint,
                                  const std::string& body_json) {
  CallResult out;
  std::string base = base_url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  const std::string url = base + "/" + endpoint;
  const std::string key = ResponseCache::MakeKey(url, body_json);
  const std::shared_ptr<ResponseCache> cache = Cache();
  auto from_cache = [&]() {
    try {
      if (auto hit = cache->Get(key)) {
        ++cache_hits_;
        out.ok = out.cached = true;
        out.body = std::move(*hit);
        return true;
      }
    } catch (const std::exception&) {
      // An unreadable cache row is a miss: the answer is fetched again.
    }
    return false;
  };
  // Erases the key from inflight_ on every return path below.
  struct Flight {
    Gateway* gw = nullptr;
    const std::string* key = nullptr;
    ~Flight() {
      if (!gw) return;
      {
        std::lock_guard<std::mutex> lock(gw->inflight_mu_);
        gw->inflight_.erase(*key);
      }
      gw->inflight_cv_.notify_all();
    }
  } flight;
  if (cache) {
    if (from_cache()) return out;
    std::unique_lock<std::mutex> lock(inflight_mu_);
    while (inflight_.count(key)) {
      inflight_cv_.wait(lock);
      if (!inflight_.count(key)) {
        lock.unlock();
        if (from_cache()) return out;  // the other caller's answer
        lock.lock();                   // it failed: ask ourselves
      }
    }
    inflight_.insert(key);
    flight.gw = this;
    flight.key = &key;
  }
  ++http_calls_;
  HttpResponse r = http_->PostJson(url, body_json);
  if (r.status != HttpStatus::kOk) {
    out.reason = r.reason;
    return out;
  }
  // Only well-formed JSON is worth keeping; a garbled reply should be re-asked next time.
  json parsed = json::parse(r.body, nullptr, false);
  if (parsed.is_discarded() || !parsed.is_object()) {
    out.reason = "malformed JSON in reply from " + url + ": " + http_->Scrub(r.body.substr(0, 120));
    return out;
  }
  // llama-server sends a UTF-8 byte array with each of the (up to 500) top tokens; nothing
  // reads it, and dropping it makes the cache ~3x smaller.
  bool stripped = false;
  if (parsed.contains("choices") && parsed["choices"].is_array()) {
    for (json& ch : parsed["choices"]) {
      if (!ch.is_object() || !ch.contains("logprobs") || !ch["logprobs"].is_object()) continue;
      json& lp = ch["logprobs"];
      if (!lp.contains("content") || !lp["content"].is_array()) continue;
      for (json& pos : lp["content"]) {
        if (!pos.is_object()) continue;
        stripped = pos.erase("bytes") > 0 || stripped;
        if (pos.contains("top_logprobs") && pos["top_logprobs"].is_array())
          for (json& t : pos["top_logprobs"])
            if (t.is_object()) stripped = t.erase("bytes") > 0 || stripped;
      }
    }
  }
  if (stripped) r.body = parsed.dump();
  if (cache && !parsed.contains("error")) {
    std::string model;
    json req = json::parse(body_json, nullptr, false);
    if (req.is_object() && req.contains("model") && req["model"].is_string())
      model = req["model"].get<std::string>();
    try {
      cache->Put(key, endpoint, model, r.body);
      std::lock_guard<std::mutex> lock(cache_mu_);
      if (!cache_write_error_.empty()) spdlog::info("llm cache writes work again");
      cache_write_error_.clear();
    } catch (const std::exception& e) {
      // A full disk must not break answers (the next run asks again), but it is reported.
      ++cache_write_errors_;
      std::lock_guard<std::mutex> lock(cache_mu_);
      const double now = core::MonotonicSeconds();
      if (cache_write_error_.empty() || now - cache_write_logged_s_ >= 60.0) {
        spdlog::warn("{} (answer not cached; {} such in all)", e.what(),
                     cache_write_errors_.load());
        cache_write_logged_s_ = now;
      }
      cache_write_error_ = e.what();
    }
  }
  out.ok = true;
  out.body = std::move(r.body);
  return out;
}

Reply Gateway::Fallback(Reply r, const std::string& reason) {
  ++fallbacks_;
  r.status = ReplyStatus::kFallback;
  r.reason = http_->Scrub(reason);
  return r;
}

// ---------------------------------------------------------------- priors

std::vector<double> Gateway::BaseRate(PriorKind kind,
                                      const std::vector<std::string>& options) const {
  if (!prior_data_) throw std::logic_error("Gateway::BaseRate: no prior data (prior.source)");
  return kind == PriorKind::kRoom ? prior_data_->RoomBaseRate(options)
                                  : prior_data_->SurfaceBaseRate(options);
}

Reply Gateway::Ask(const core::LlmQuery& q) {
  using core::QueryKind;
  switch (q.kind) {
    case QueryKind::kPriorRoom:
      return Prior(PriorKind::kRoom, q.object, q.options);
    case QueryKind::kPriorSurface:
      return Prior(PriorKind::kSurface, q.object, q.options);
    case QueryKind::kSimilarity:
      return Similarity(q.object, q.other_object);
    case QueryKind::kToggle:
      return Toggle(q.object);
    case QueryKind::kLgbu:
      return Lgbu(q.object, q.options, q.context);
    case QueryKind::kEmbedding:
      return Embedding(q.object);
  }
  Reply r;
  r.status = ReplyStatus::kError;
  r.reason = "field 'kind' has unknown value " + std::to_string(static_cast<int>(q.kind));
  return r;
}

core::LlmAnswer Gateway::ToAnswer(const Reply& r) {
  core::LlmAnswer a;
  a.distribution = r.distribution;
  a.options = r.options;
  a.value = r.value;
  return a;
}

}  // namespace coco::llm
