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

namespace coco::llm {
namespace {

using nlohmann::json;

std::string ClassKey(const std::string& s) {
  std::string k;
  for (char c : s) k += c == ' ' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return k;
}

std::vector<double> Uniform(size_t n) { return std::vector<double>(n, n ? 1.0 / n : 0.0); }

Reply Error(Reply r, const std::string& reason) {
  r.status = ReplyStatus::kError;
  r.reason = reason;
  return r;
}

// Options must be non-empty, unique and non-blank: otherwise the distribution is meaningless.
std::string CheckOptions(const std::vector<std::string>& options, size_t max_n) {
  if (options.empty()) return "field 'options' is empty";
  if (options.size() > max_n)
    return "field 'options' has " + std::to_string(options.size()) + " entries; at most " +
           std::to_string(max_n) + " (A-Z) in this mode";
  for (size_t i = 0; i < options.size(); ++i) {
    if (options[i].find_first_not_of(" \t") == std::string::npos)
      return "field 'options[" + std::to_string(i) + "]' is empty";
    for (size_t j = 0; j < i; ++j)
      if (options[i] == options[j])
        return "field 'options[" + std::to_string(i) + "]' repeats '" + options[i] + "'";
  }
  return "";
}

// A question needs a non-blank object and valid options (CheckOptions).
std::string CheckQuestion(const std::string& object, const std::vector<std::string>& options,
                          size_t max_n) {
  if (object.find_first_not_of(" \t") == std::string::npos) return "field 'object' is empty";
  return CheckOptions(options, max_n);
}

}  // namespace

const char* ToString(ReplyStatus s) {
  switch (s) {
    case ReplyStatus::kOk: return "ok";
    case ReplyStatus::kFallback: return "fallback";
    case ReplyStatus::kError: return "error";
  }
  return "?";
}

struct Gateway::Tally {
  int calls = 0;
  bool all_cached = true;
  void Note(const CallResult& r) {
    if (!r.cached) {
      all_cached = false;
      ++calls;
    }
  }
  void Apply(Reply* r) const {
    r->http_calls = calls;
    r->cached = all_cached;
  }
};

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
    calibration_ = std::make_unique<const PriorCalibration>(
        LoadPriorCalibration(cfg_.prior.calibration(),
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
        spdlog::warn("{} (answer not cached; {} such in all)", e.what(), cache_write_errors_.load());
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

Reply Gateway::Prior(PriorKind kind, const std::string& object,
                     const std::vector<std::string>& options) {
  if (cfg_.prior.source == "model") return ModelPrior(kind, object, options);
  Reply r;
  r.options = options;
  r.model = "base rate";
  if (std::string bad = CheckQuestion(object, options, 100000); !bad.empty()) {
    ++errors_;
    return Error(r, bad);
  }
  const std::vector<double> base = BaseRate(kind, options);
  if (cfg_.prior.source == "base_rate") {
    r.model = "base rate (" + cfg_.prior_data_split + " split)";
    r.cached = true;
    r.distribution = FloorNormalise(base, cfg_.prob_floor);
    return r;
  }
  if (calibration_) {
    const LevelCalibration& c = kind == PriorKind::kRoom ? calibration_->room : calibration_->surface;
    Reply m;
    if (c.model_exponent != 0.0) {  // a = 0: the fit says the model carries no evidence
      m = ModelPrior(kind, object, options);
      if (m.status == ReplyStatus::kError) return m;
      m.model += " (calibrated)";
    } else {
      m = r;
      m.model = "base rate (calibrated; model exponent 0)";
      m.cached = true;
    }
    // A model fallback (server down): uniform model answer, i.e. the calibrated base rate.
    const std::vector<double> model =
        m.ok() && c.model_exponent != 0.0 ? m.distribution : Uniform(options.size());
    m.distribution = calibration_->Apply(kind == PriorKind::kRoom, model, base, cfg_.prob_floor);
    return m;
  }
  Reply m = ModelPrior(kind, object, options);
  if (m.status == ReplyStatus::kError) return m;
  const auto& w = kind == PriorKind::kRoom ? cfg_.prior.room_weights : cfg_.prior.surface_weights;
  m.model += " x base rate";
  // A model fallback (server down): the base rate alone is still a prior.
  m.distribution = FloorNormalise(
      m.ok() ? ProductPrior(m.distribution, base, w[0], w[1]) : base, cfg_.prob_floor);
  return m;
}

std::string Gateway::ExamplePrefix(const std::string& tmpl, const std::string& room,
                                   const std::string& object) const {
  if (cfg_.prior_examples <= 0 || !prior_data_) return "";
  std::string out;
  for (const auto& e :
       prior_data_->Examples(room, cfg_.prior_examples, static_cast<uint64_t>(cfg_.seed), object))
    out += FillTemplate(tmpl, e.object, room.empty() ? "house" : room) + " " + e.answer + ".\n";
  return out;
}

Reply Gateway::ModelPrior(PriorKind kind, const std::string& object,
                          const std::vector<std::string>& options) {
  Reply r;
  r.model = cfg_.model;
  r.options = options;
  const bool mcqa = cfg_.prior_mode == "mcqa";
  if (std::string bad = CheckQuestion(object, options, 100000); !bad.empty()) {
    ++errors_;
    return Error(r, bad);
  }
  if (mcqa && options.size() > 26)  // then one lettered question per room (PriorMcqa)
    for (const auto& g : OptionGroups(options, true))
      if (g.size() > 26) {
        ++errors_;
        return Error(r, "field 'options' has " + std::to_string(g.size()) +
                            " entries in one room; at most 26 (A-Z) in mcqa mode");
      }
  if (cfg_.prior_mode == "embedding") return PriorEmbedding(object, options);
  return mcqa ? PriorMcqa(object, options) : PriorCloze(kind, object, options);
}

Reply Gateway::PriorEmbedding(const std::string& object, const std::vector<std::string>& options) {
  Reply r;
  r.model = cfg_.embedding_model;
  r.options = options;
  const size_t n = options.size();
  int calls = 0;
  bool cached = true;
  auto embed = [&](const std::string& text, std::vector<float>* v, std::string* why) {
    Reply e = Embedding(text);
    calls += e.http_calls;
    cached = cached && e.cached;
    if (!e.ok()) *why = e.reason;
    *v = std::move(e.vector);
    return e.ok();
  };
  std::vector<float> o;
  std::string why;
  std::vector<double> logits(n);
  bool ok = embed(Humanize(object), &o, &why);
  for (size_t i = 0; ok && i < n; ++i) {
    std::vector<float> v;
    ok = embed(Humanize(options[i]), &v, &why);
    if (!ok || v.size() != o.size()) break;
    double dot = 0, na = 0, nb = 0;
    for (size_t k = 0; k < v.size(); ++k) {
      dot += double(o[k]) * v[k];
      na += double(o[k]) * o[k];
      nb += double(v[k]) * v[k];
    }
    logits[i] = dot / std::sqrt(std::max(na * nb, 1e-30)) / cfg_.embedding_temperature;
  }
  r.http_calls = calls;
  r.cached = cached;
  if (!ok) {
    r.distribution = Uniform(n);
    return Fallback(r, "embedding prior: " + why);
  }
  r.distribution = FloorNormalise(Softmax(logits), cfg_.prob_floor);
  return r;
}

double Gateway::ClozeOptionLogprob(const std::string& prefix, const std::string& option,
                                   ClozeMemo* memo, Tally* t, std::string* fail, bool* found) {
  double total = 0;
  std::string prompt = prefix;
  std::string remaining = option;
  *found = false;
  for (int step = 0; step < cfg_.cloze_max_tokens; ++step) {
    // One request per distinct prompt: all options of a prior share the first one.
    auto hit = memo->find(prompt);
    if (hit == memo->end()) {
      json req = {{"model", cfg_.model},     {"prompt", prompt},     {"max_tokens", 1},
                  {"temperature", 0.0},       {"logprobs", cfg_.cloze_logprobs},
                  {"seed", cfg_.seed}};
      CallResult c = Call(cfg_.completions_base_url, "completions", req.dump());
      t->Note(c);
      if (!c.ok) {
        *fail = c.reason;
        return 0;
      }
      std::vector<TopLogprobs> pos;
      ParseResult pr = ParseTopLogprobs(c.body, &pos);
      if (!pr.ok()) {
        *fail = pr.reason;
        return 0;
      }
      hit = memo->emplace(prompt, std::move(pos[0])).first;
    }
    std::string matched;
    const double lp = FirstTokenLogprob(hit->second, remaining, &matched);
    total += lp;
    if (matched.empty()) break;  // this token is not among the top N: lp is an upper bound
    if (step == 0) *found = true;
    prompt += remaining.substr(0, matched.size());
    remaining = remaining.substr(matched.size());
    if (remaining.find_first_not_of(' ') == std::string::npos) break;
  }
  return total;
}

Reply Gateway::PriorCloze(PriorKind kind, const std::string& object,
                          const std::vector<std::string>& options) {
  const std::string tmpl =
      kind == PriorKind::kSurface ? cfg_.cloze_surface_template : cfg_.cloze_room_template;
  return ClozeOverOptions(
      kind, options,
      [&](const std::string& room) {
        return ExamplePrefix(tmpl, kind == PriorKind::kSurface ? room : "", object) +
               FillTemplate(tmpl, object, room);
      },
      &object);
}

Reply Gateway::ClozeOverOptions(
    PriorKind kind, const std::vector<std::string>& options,
    const std::function<std::string(const std::string& room)>& object_prefix,
    const std::string* prior_object) {
  Reply r;
  r.model = cfg_.model;
  r.options = options;
  Tally t;
  const size_t n = options.size();
  std::vector<double> lp_obj(n), lp_null(n);
  int found_obj = 0;
  ClozeMemo memo;
  for (size_t i = 0; i < n; ++i) {
    std::string tmpl = cfg_.cloze_room_template, room, surface = options[i];
    if (kind == PriorKind::kSurface) {
      tmpl = cfg_.cloze_surface_template;
      if (!SplitSurfaceOption(options[i], &surface, &room)) room = "house";
    }
    const std::string cont = " " + Humanize(surface);
    std::string fail;
    bool found = false;
    lp_obj[i] = ClozeOptionLogprob(object_prefix(room), cont, &memo, &t, &fail, &found);
    if (!fail.empty()) {
      t.Apply(&r);
      r.distribution = Uniform(n);
      return Fallback(r, "cloze request failed: " + fail);
    }
    found_obj += found ? 1 : 0;
    if (prior_object && !cfg_.cloze_calibrate) continue;  // raw scores: lp_null stays 0
    // The same examples as the object's prompt (they exclude the object itself).
    const std::string null_prefix =
        (prior_object ? ExamplePrefix(tmpl, kind == PriorKind::kSurface ? room : "", *prior_object)
                      : "") +
        FillTemplate(tmpl, cfg_.cloze_null_object, room);
    lp_null[i] = ClozeOptionLogprob(null_prefix, cont, &memo, &t, &fail, &found);
    if (!fail.empty()) {
      t.Apply(&r);
      r.distribution = Uniform(n);
      return Fallback(r, "cloze request failed: " + fail);
    }
  }
  t.Apply(&r);
  if (found_obj == 0) {
    r.distribution = Uniform(n);
    return Fallback(r, "none of the option tokens among the top " +
                           std::to_string(cfg_.cloze_logprobs) + " logprobs");
  }
  r.distribution =
      FloorNormalise(ClozeDistribution(lp_obj, lp_null, cfg_.cloze_temperature), cfg_.prob_floor);
  return r;
}

Reply Gateway::McqaOverOrders(
    const std::string& system_prompt, const std::vector<std::string>& options, int orders,
    const std::function<std::string(const std::vector<std::string>&)>& make_prompt) {
  Reply r;
  r.model = cfg_.model;
  r.options = options;
  Tally t;
  const size_t n = options.size();
  orders = std::max(1, std::min<int>(orders, static_cast<int>(n)));
  std::vector<double> acc(n, 0.0);
  int used = 0;
  for (int k = 0; k < orders; ++k) {
    const std::vector<size_t> order = CyclicOrder(n, k, orders);
    std::vector<std::string> shown(n);
    for (size_t j = 0; j < n; ++j) shown[j] = options[order[j]];
    const std::string prompt = make_prompt(shown);
    json req;
    std::string endpoint;
    if (cfg_.mcqa_endpoint == "chat") {
      json msgs = json::array();
      if (!system_prompt.empty()) msgs.push_back({{"role", "system"}, {"content", system_prompt}});
      msgs.push_back({{"role", "user"}, {"content", prompt}});
      req = {{"model", cfg_.model}, {"messages", msgs},  {"max_tokens", 1},
             {"temperature", 0.0},  {"logprobs", true}, {"top_logprobs", cfg_.mcqa_top_logprobs},
             {"seed", cfg_.seed}};
      endpoint = "chat/completions";
    } else {
      const std::string full = system_prompt.empty() ? prompt : system_prompt + "\n\n" + prompt;
      req = {{"model", cfg_.model},  {"prompt", full + " "}, {"max_tokens", 1},
             {"temperature", 0.0},   {"logprobs", cfg_.mcqa_top_logprobs}, {"seed", cfg_.seed}};
      endpoint = "completions";
    }
    if (!cfg_.letter_token_ids.empty()) {
      json bias = json::object();
      for (size_t j = 0; j < n && j < cfg_.letter_token_ids.size(); ++j)
        bias[std::to_string(static_cast<long long>(cfg_.letter_token_ids[j]))] = cfg_.logit_bias;
      req["logit_bias"] = bias;
    }
    CallResult c = Call(cfg_.completions_base_url, endpoint, req.dump());
    t.Note(c);
    if (!c.ok) {
      t.Apply(&r);
      r.distribution = Uniform(n);
      return Fallback(r, "MCQA request failed: " + c.reason);
    }
    std::vector<TopLogprobs> pos;
    ParseResult pr = ParseTopLogprobs(c.body, &pos);
    if (!pr.ok()) {
      t.Apply(&r);
      r.distribution = Uniform(n);
      return Fallback(r, pr.reason);
    }
    const std::vector<double> p = Softmax(LetterLogprobs(pos[0], n));
    double mass = 0;
    for (double v : p) mass += v;
    if (mass <= 0) continue;  // this order gave no letter at all
    for (size_t j = 0; j < n; ++j) acc[order[j]] += p[j];
    ++used;
  }
  t.Apply(&r);
  if (used == 0) {
    r.distribution = Uniform(n);
    return Fallback(r, "none of the option letters among the top " +
                           std::to_string(cfg_.mcqa_top_logprobs) + " logprobs");
  }
  for (double& v : acc) v /= used;
  r.distribution = FloorNormalise(acc, cfg_.prob_floor);
  return r;
}

Reply Gateway::PriorMcqa(const std::string& object, const std::vector<std::string>& options) {
  auto ask = [&](const std::vector<std::string>& opts) {
    return McqaOverOrders("", opts, cfg_.mcqa_orders, [&](const std::vector<std::string>& shown) {
      return McqaPrompt(object, shown);
    });
  };
  // One lettered list when the letters suffice (A-Z); more surface options than that: one
  // question per room, each room's answer with mass 1 / rooms.
  const auto groups = OptionGroups(options, true);
  if (options.size() <= 26 || groups.size() <= 1) return ask(options);
  Reply r;
  r.model = cfg_.model;
  r.options = options;
  r.distribution.assign(options.size(), 0.0);
  r.cached = true;
  for (const auto& g : groups) {
    std::vector<std::string> opts;
    for (size_t i : g) opts.push_back(options[i]);
    const Reply part = ask(opts);
    r.http_calls += part.http_calls;
    r.cached = r.cached && part.cached;
    if (part.status == ReplyStatus::kError) return Error(r, part.reason);
    for (size_t k = 0; k < g.size(); ++k)
      r.distribution[g[k]] = part.distribution[k] / static_cast<double>(groups.size());
    if (!part.ok() && r.ok()) {  // counted once by the part already
      r.status = ReplyStatus::kFallback;
      r.reason = part.reason;
    }
  }
  return r;
}

// ---------------------------------------------------------------- LGBU

Reply Gateway::Lgbu(const std::string& object, const std::vector<std::string>& options,
                    const std::string& context_json) {
  Reply r;
  r.model = cfg_.model;
  r.options = options;
  const bool mcqa = cfg_.lgbu_mode == "mcqa";
  if (std::string bad = CheckQuestion(object, options, mcqa ? 26 : 100000); !bad.empty()) {
    ++errors_;
    return Error(r, bad);
  }
  LgbuContext ctx;
  try {
    ctx = ParseLgbuContext(context_json);
  } catch (const std::invalid_argument& e) {
    ++errors_;
    return Error(r, e.what());
  }
  if (!mcqa) {
    // Surface options are written "surface in room" (estimator SurfaceOption).
    std::string surface, room;
    const bool surfaces = SplitSurfaceOption(options[0], &surface, &room);
    const std::string prefix = LgbuClozePrefix(object, ctx, surfaces);
    return ClozeOverOptions(surfaces ? PriorKind::kSurface : PriorKind::kRoom, options,
                            [&](const std::string&) { return prefix; });
  }
  return McqaOverOrders(LgbuSystemPrompt(), options, cfg_.lgbu_orders,
                        [&](const std::vector<std::string>& shown) {
                          return LgbuUserPrompt(object, ctx, shown);
                        });
}

// ---------------------------------------------------------------- toggler

Reply Gateway::Toggle(const std::string& cls) {
  Reply r;
  if (cls.find_first_not_of(" \t") == std::string::npos) {
    ++errors_;
    return Error(r, "field 'object' is empty");
  }
  const std::string key = ClassKey(cls);
  bool listed = false;
  for (const std::string& c : cfg_.toggle_spread_classes) listed = listed || ClassKey(c) == key;
  const double list_value = listed ? 1.0 : 0.0;
  if (cfg_.toggle_mode == "list") {
    r.model = "config list (llm.toggle_spread_classes)";
    r.value = list_value;
    return r;
  }
  r.model = cfg_.model;
  json msgs = json::array({{{"role", "system"}, {"content", ToggleSystemPrompt()}},
                           {{"role", "user"}, {"content", ToggleUserPrompt(cls)}}});
  json req = {{"model", cfg_.model}, {"messages", msgs},  {"max_tokens", 1},
              {"temperature", 0.0},  {"logprobs", true}, {"top_logprobs", cfg_.toggle_top_logprobs},
              {"seed", cfg_.seed}};
  Tally t;
  CallResult c = Call(cfg_.completions_base_url, "chat/completions", req.dump());
  t.Note(c);
  t.Apply(&r);
  r.value = list_value;
  if (!c.ok) return Fallback(r, "toggle request failed: " + c.reason + " (value from config list)");
  std::vector<TopLogprobs> pos;
  ParseResult pr = ParseTopLogprobs(c.body, &pos);
  if (!pr.ok()) return Fallback(r, pr.reason + " (value from config list)");
  const double p = TrueProbability(pos[0]);
  if (p < 0)
    return Fallback(r, "neither True nor False among the top logprobs (value from config list)");
  r.value = p;
  return r;
}

// ---------------------------------------------------------------- descriptions, embeddings

Reply Gateway::Description(const std::string& object) {
  Reply r;
  r.model = cfg_.model;
  if (object.find_first_not_of(" \t") == std::string::npos) {
    ++errors_;
    return Error(r, "field 'object' is empty");
  }
  json msgs = json::array({{{"role", "user"}, {"content", DescriptionPrompt(object)}}});
  json req = {{"model", cfg_.model},  {"messages", msgs}, {"max_tokens", cfg_.description_max_tokens},
              {"temperature", 0.0},   {"seed", cfg_.seed}};
  Tally t;
  CallResult c = Call(cfg_.completions_base_url, "chat/completions", req.dump());
  t.Note(c);
  t.Apply(&r);
  if (!c.ok) return Fallback(r, "description request failed: " + c.reason);
  ParseResult pr = ParseText(c.body, &r.text);
  if (!pr.ok()) return Fallback(r, pr.reason);
  if (r.text.find_first_not_of(" \n\t") == std::string::npos)
    return Fallback(r, "the model returned an empty description");
  return r;
}

Reply Gateway::Embedding(const std::string& text) {
  Reply r;
  r.model = cfg_.embedding_model;
  if (text.empty()) {
    ++errors_;
    return Error(r, "field 'object' (text to embed) is empty");
  }
  json req = {{"model", cfg_.embedding_model}, {"input", text}};
  Tally t;
  CallResult c = Call(cfg_.embeddings_base_url, "embeddings", req.dump());
  t.Note(c);
  t.Apply(&r);
  if (!c.ok) return Fallback(r, "embedding request failed: " + c.reason);
  ParseResult pr = ParseEmbedding(c.body, &r.vector);
  if (!pr.ok()) return Fallback(r, pr.reason);
  return r;
}

Reply Gateway::Similarity(const std::string& a, const std::string& b) {
  Reply r;
  r.model = cfg_.embedding_model;
  if (a.find_first_not_of(" \t") == std::string::npos) {
    ++errors_;
    return Error(r, "field 'object' is empty");
  }
  if (b.find_first_not_of(" \t") == std::string::npos) {
    ++errors_;
    return Error(r, "field 'other_object' is empty");
  }
  if (ClassKey(a) == ClassKey(b)) {
    r.value = 1.0;  // identical classes: the co-location model is the Kronecker delta
    r.cached = true;
    return r;
  }
  int calls = 0;
  bool cached = true;
  std::vector<float> vec[2];
  const std::string* names[2] = {&a, &b};
  for (int k = 0; k < 2; ++k) {
    std::string text = Humanize(*names[k]);
    if (cfg_.similarity_source == "description") {
      Reply d = Description(*names[k]);
      calls += d.http_calls;
      cached = cached && d.cached;
      if (!d.ok()) {
        r.http_calls = calls;
        r.cached = false;
        r.value = 0.0;
        return Fallback(r, "description of '" + *names[k] + "': " + d.reason);
      }
      text = d.text;
    }
    Reply e = Embedding(text);
    calls += e.http_calls;
    cached = cached && e.cached;
    if (!e.ok()) {
      r.http_calls = calls;
      r.cached = false;
      r.value = 0.0;
      return Fallback(r, "embedding of '" + *names[k] + "': " + e.reason);
    }
    vec[k] = std::move(e.vector);
  }
  r.http_calls = calls;
  r.cached = cached;
  if (vec[0].size() != vec[1].size()) {
    r.value = 0.0;
    return Fallback(r, "embeddings differ in dimension");
  }
  double dot = 0, na = 0, nb = 0;
  for (size_t i = 0; i < vec[0].size(); ++i) {
    dot += double(vec[0][i]) * vec[1][i];
    na += double(vec[0][i]) * vec[0][i];
    nb += double(vec[1][i]) * vec[1][i];
  }
  if (na <= 0 || nb <= 0) {
    r.value = 0.0;
    return Fallback(r, "zero embedding vector");
  }
  r.value = std::clamp(dot / std::sqrt(na * nb), -1.0, 1.0);
  return r;
}

Reply Gateway::Ask(const core::LlmQuery& q) {
  using core::QueryKind;
  switch (q.kind) {
    case QueryKind::kPriorRoom: return Prior(PriorKind::kRoom, q.object, q.options);
    case QueryKind::kPriorSurface: return Prior(PriorKind::kSurface, q.object, q.options);
    case QueryKind::kSimilarity: return Similarity(q.object, q.other_object);
    case QueryKind::kToggle: return Toggle(q.object);
    case QueryKind::kLgbu: return Lgbu(q.object, q.options, q.context);
    case QueryKind::kEmbedding: return Embedding(q.object);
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
