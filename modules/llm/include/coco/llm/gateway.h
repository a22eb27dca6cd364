// The LLM gateway: the paper's LLM services over an OpenAI-compatible HTTP API, with a
// persistent cache. Used in-process by the benchmark and by the coco_llm_gateway node alike.
//
// Every service returns a Reply and never throws for server-side trouble (server down,
// timeout, HTTP errors, malformed JSON, missing logprobs, no option token returned): the reply
// then has status kFallback, the configured fallback value and a reason naming the cause.
// Bad caller input (empty object, no options, > 26 MCQA options, bad LGBU context) gives
// status kError with a reason naming the field. Thread-safe.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "coco/core/llm_query.h"
#include "coco/llm/calibration.h"
#include "coco/llm/config.h"
#include "coco/llm/openai.h"
#include "coco/llm/prior_data.h"

namespace coco::llm {

class HttpClient;
class ResponseCache;

enum class PriorKind { kRoom, kSurface };
enum class ReplyStatus { kOk, kFallback, kError };
const char* ToString(ReplyStatus s);

struct Reply {
  ReplyStatus status = ReplyStatus::kOk;
  std::string reason;   ///< why kFallback / kError ("" when ok)
  bool cached = false;  ///< every HTTP response came from the cache (none was needed)
  int http_calls = 0;   ///< HTTP requests sent for this reply (0 when cached)
  std::string model;    ///< model (or "config list"/"fallback") that produced the answer
  std::vector<std::string> options;  ///< echoed options (Prior, Lgbu)
  std::vector<double> distribution;  ///< probabilities in option order, sum 1 (Prior, Lgbu)
  double value = 0;                  ///< Similarity: cosine [-1,1]; Toggle: P(spread through house)
  std::vector<float> vector;         ///< Embedding
  std::string text;                  ///< Description: the model's three sentences
  bool ok() const { return status == ReplyStatus::kOk; }
};

struct GatewayStats {
  int64_t http_calls = 0;  ///< HTTP requests sent (retries not counted; see http_attempts)
  int64_t http_attempts = 0;
  int64_t cache_hits = 0;
  int64_t fallbacks = 0;
  int64_t errors = 0;
  int64_t cache_write_errors = 0;  ///< answers that could not be cached (a full disk)
};

class Gateway {
 public:
  /// kRequired (tools, the benchmark): an unopenable cache throws. kOptional (the node): it
  /// is logged, reported by cache_problem(), retried every llm.cache_retry_s, and answers go
  /// on without it (a gateway restarted on a full disk must come up, not crash-loop).
  enum class CacheMode { kRequired, kOptional };
  /// Opens the cache (cfg.cache_path, "" = none). Throws on invalid config (and, with
  /// kRequired, on an unopenable cache).
  explicit Gateway(LlmConfig cfg, CacheMode mode = CacheMode::kRequired);
  ~Gateway();
  Gateway(const Gateway&) = delete;
  Gateway& operator=(const Gateway&) = delete;

  /// One question of any kind, dispatched to the service below (the one dispatch by kind,
  /// used by the LCM node and the in-process harness alike).
  Reply Ask(const core::LlmQuery& q);
  /// The estimator's view of a reply (distribution, options, value).
  static core::LlmAnswer ToAnswer(const Reply& r);

  /// Sec. III-A: distribution over `options` (rooms, or surfaces written "surface in room")
  /// for where `object` is: the model's answer by cfg.prior_mode (cloze | mcqa | embedding),
  /// combined with the train split's base rate as cfg.prior_source says. Fallback: the base
  /// rate if the source has one, else uniform. mcqa with more than 26 options (A-Z) asks one
  /// question per room (surfaces written "surface in room"), each room's block with mass
  /// 1 / rooms. Calibration (prior_source calibrated) applies over the whole list.
  Reply Prior(PriorKind kind, const std::string& object, const std::vector<std::string>& options);
  /// The model part of Prior() alone (what prior_source model gives), and the base rate alone
  /// (needs prior data; throws std::logic_error without). For evaluation and fitting.
  Reply ModelPrior(PriorKind kind, const std::string& object,
                   const std::vector<std::string>& options);
  std::vector<double> BaseRate(PriorKind kind, const std::vector<std::string>& options) const;
  /// The annotations of the prior (null unless cfg.NeedsPriorData()).
  const PriorData* prior_data() const { return prior_data_.get(); }
  /// The calibration in use (prior_source calibrated; null otherwise).
  const PriorCalibration* calibration() const { return calibration_.get(); }
  /// Sec. III-B / Appendix A: cosine similarity of the embeddings of the two classes'
  /// three-sentence descriptions (or names, cfg.similarity_source). Same class: 1. Fallback: 0.
  Reply Similarity(const std::string& a, const std::string& b);
  /// Appendix B: value = P(class is spread through a house). Fallback: the config list.
  Reply Toggle(const std::string& cls);
  /// Appendix C: distribution over options given the context JSON (see prompts.h).
  /// Fallback: uniform.
  Reply Lgbu(const std::string& object, const std::vector<std::string>& options,
             const std::string& context_json);
  /// Embedding of `text` (cfg.embedding_model). Fallback: empty vector.
  Reply Embedding(const std::string& text);
  /// Appendix A: the three-sentence description of a class.
  Reply Description(const std::string& object);

  GatewayStats stats() const;
  const LlmConfig& config() const { return cfg_; }
  /// nullptr when the cache is off (or not open).
  ResponseCache* cache() { return cache_.get(); }
  /// "" when the cache works or is off; else what is wrong ("cache unavailable: ...", "cache
  /// writes failing: ..." until a write succeeds again). A failed write never fails an answer.
  std::string cache_problem() const;

  /// One API call through the cache: POST base_url + "/" + endpoint with `body_json`
  /// (canonical JSON text). On success *body is the response. Public for tools and tests.
  struct CallResult {
    bool ok = false;
    bool cached = false;
    std::string body;
    std::string reason;
  };
  CallResult Call(const std::string& base_url, const std::string& endpoint,
                  const std::string& body_json);

 private:
  struct Tally;
  Reply PriorCloze(PriorKind kind, const std::string& object,
                   const std::vector<std::string>& options);
  /// Cloze scores of `options` (rooms, or "surface in room" when kind is kSurface): each
  /// option's first token after object_prefix(room), minus the same after the content-free
  /// prior template, softmax at cloze_temperature, floored. Priors and LGBU share it.
  /// `prior_object`: the object of a prior question (its null prompt gets the same few-shot
  /// examples, and cfg.cloze_calibrate applies); null for LGBU (calibrated, no examples).
  Reply ClozeOverOptions(PriorKind kind, const std::vector<std::string>& options,
                         const std::function<std::string(const std::string& room)>& object_prefix,
                         const std::string* prior_object = nullptr);
  Reply PriorMcqa(const std::string& object, const std::vector<std::string>& options);
  Reply PriorEmbedding(const std::string& object, const std::vector<std::string>& options);
  Reply McqaOverOrders(const std::string& system_prompt, const std::vector<std::string>& options,
                       int orders,
                       const std::function<std::string(const std::vector<std::string>&)>& prompt);
  using ClozeMemo = std::map<std::string, TopLogprobs>;  // prompt -> first-position top list
  double ClozeOptionLogprob(const std::string& prefix, const std::string& option, ClozeMemo* memo,
                            Tally* t, std::string* fail, bool* found);
  Reply Fallback(Reply r, const std::string& reason);

  /// The few-shot lines before a cloze prompt for `room` (empty room: the room prior).
  std::string ExamplePrefix(const std::string& tmpl, const std::string& room,
                            const std::string& object) const;

  LlmConfig cfg_;
  std::shared_ptr<const PriorData> prior_data_;
  std::unique_ptr<const PriorCalibration> calibration_;
  std::unique_ptr<HttpClient> http_;
  /// The cache now (opened again if it was unavailable and cache_retry_s has passed).
  std::shared_ptr<ResponseCache> Cache();
  void OpenCache();  // with cache_mu_ held

  CacheMode cache_mode_;
  mutable std::mutex cache_mu_;  // guards the four below
  std::shared_ptr<ResponseCache> cache_;
  std::string cache_open_error_, cache_write_error_;
  double cache_retry_at_s_ = 0.0, cache_write_logged_s_ = -1e18;  // monotonic [s]
  std::atomic<int64_t> http_calls_{0}, cache_hits_{0}, fallbacks_{0}, errors_{0},
      cache_write_errors_{0};
  // Single flight: a request identical to one in flight waits for it and reads its answer from
  // the cache, so within one run the same prompt always gets the same answer (llama.cpp's
  // logprobs differ slightly between two evaluations) and a warm rerun replays a cold run.
  std::mutex inflight_mu_;
  std::condition_variable inflight_cv_;
  std::set<std::string> inflight_;
};

}  // namespace coco::llm
