// Gateway: room and surface priors (cloze, lettered MCQA, embedding), their calibration
// and base rates, and LGBU (the paper's Sec. III-A and the baselines).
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

using detail::CheckQuestion;
using detail::Error;
using detail::Uniform;
using nlohmann::json;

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
    const LevelCalibration& c =
        kind == PriorKind::kRoom ? calibration_->room : calibration_->surface;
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
  m.distribution = FloorNormalise(m.ok() ? ProductPrior(m.distribution, base, w[0], w[1]) : base,
                                  cfg_.prob_floor);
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
      json req = {{"model", cfg_.model},
                  {"prompt", prompt},
                  {"max_tokens", 1},
                  {"temperature", 0.0},
                  {"logprobs", cfg_.cloze_logprobs},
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
      req = {{"model", cfg_.model}, {"messages", msgs}, {"max_tokens", 1},
             {"temperature", 0.0},  {"logprobs", true}, {"top_logprobs", cfg_.mcqa_top_logprobs},
             {"seed", cfg_.seed}};
      endpoint = "chat/completions";
    } else {
      const std::string full = system_prompt.empty() ? prompt : system_prompt + "\n\n" + prompt;
      req = {{"model", cfg_.model},
             {"prompt", full + " "},
             {"max_tokens", 1},
             {"temperature", 0.0},
             {"logprobs", cfg_.mcqa_top_logprobs},
             {"seed", cfg_.seed}};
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
  return McqaOverOrders(
      LgbuSystemPrompt(), options, cfg_.lgbu_orders,
      [&](const std::vector<std::string>& shown) { return LgbuUserPrompt(object, ctx, shown); });
}

}  // namespace coco::llm
