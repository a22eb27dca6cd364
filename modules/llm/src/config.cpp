#include "coco/llm/config.h"

#include <stdexcept>

#include "coco/core/config.h"

namespace coco::llm {

void LlmConfig::Read(core::ConfigReader& r) {
  using core::Range;
  r.Get("completions_base_url", &completions_base_url);
  r.Get("embeddings_base_url", &embeddings_base_url);
  r.Get("model", &model);
  r.Get("embedding_model", &embedding_model);
  r.Get("api_key_env", &api_key_env);
  r.Get("connect_timeout_s", &connect_timeout_s, Range::Positive());
  r.Get("request_timeout_s", &request_timeout_s, Range::Positive());
  r.Get("max_retries", &max_retries, Range::Between(0, 20));
  r.Get("backoff_initial_s", &backoff_initial_s, Range::NonNegative());
  r.Get("backoff_max_s", &backoff_max_s, Range::NonNegative());
  r.Get("max_concurrency", &max_concurrency, Range::Between(1, 64));
  r.Get("max_reply_bytes", &max_reply_bytes, Range::Between(1024, 1 << 30));
  r.Get("cache_retry_s", &cache_retry_s, Range::Positive());
  r.Get("seed", &seed, Range::NonNegative());
  r.GetChoice("prior_mode", &prior_mode, {"cloze", "mcqa", "embedding"});
  r.Get("embedding_temperature", &embedding_temperature, Range::Positive());
  r.Get("mcqa_orders", &mcqa_orders, Range::Between(1, 26));
  r.Get("mcqa_top_logprobs", &mcqa_top_logprobs, Range::Between(1, 1000));
  r.GetChoice("mcqa_endpoint", &mcqa_endpoint, {"chat", "completions"});
  r.Get("letter_token_ids", &letter_token_ids, 0, core::Presence::kOptional, Range::NonNegative());
  r.Get("logit_bias", &logit_bias, Range::Between(-100, 100));
  r.Get("prob_floor", &prob_floor, Range::Between(0, 0.5));
  r.Get("cloze_logprobs", &cloze_logprobs, Range::Between(1, 5000));
  r.Get("cloze_max_tokens", &cloze_max_tokens, Range::Between(1, 16));
  r.Get("cloze_room_template", &cloze_room_template);
  r.Get("cloze_surface_template", &cloze_surface_template);
  r.Get("cloze_null_object", &cloze_null_object);
  r.Get("cloze_temperature", &cloze_temperature, Range::Positive());
  r.Get("cloze_calibrate", &cloze_calibrate);
  r.Get("prior_examples", &prior_examples, Range::Between(0, 32));
  r.Get("prior_data_csv", &prior_data_csv);
  r.Get("prior_data_splits", &prior_data_splits);
  r.GetChoice("prior_data_split", &prior_data_split, {"train", "val", "test", "all"});
  r.GetChoice("prior_data_normalisation", &prior_data_normalisation,
              {"absolute", "room_minmax", "positive", "share"});
  r.Get("prior_data_file", &prior_data_file);
  r.GetChoice("similarity_source", &similarity_source, {"description", "name"});
  r.Get("description_max_tokens", &description_max_tokens, Range::Between(1, 4096));
  r.GetChoice("toggle_mode", &toggle_mode, {"llm", "list"});
  r.Get("toggle_top_logprobs", &toggle_top_logprobs, Range::Between(1, 5000));
  r.Get("toggle_spread_classes", &toggle_spread_classes);
  r.GetChoice("lgbu_mode", &lgbu_mode, {"cloze", "mcqa"});
  r.Get("lgbu_orders", &lgbu_orders, Range::Between(1, 26));
  r.Get("cache_path", &cache_path);
  r.Get("node_workers", &node_workers, Range::Between(1, 16));
  r.Get("heartbeat_period_s", &heartbeat_period_s, Range::Positive());
}

void LlmConfig::Validate() const {
  if (completions_base_url.rfind("http://", 0) != 0 &&
      completions_base_url.rfind("https://", 0) != 0)
    throw std::invalid_argument("llm.completions_base_url: expected http:// or https://, got '" +
                                completions_base_url + "'");
  if (embeddings_base_url.rfind("http://", 0) != 0 && embeddings_base_url.rfind("https://", 0) != 0)
    throw std::invalid_argument("llm.embeddings_base_url: expected http:// or https://, got '" +
                                embeddings_base_url + "'");
  if (model.empty()) throw std::invalid_argument("llm.model: empty");
  if (embedding_model.empty()) throw std::invalid_argument("llm.embedding_model: empty");
  if (cloze_room_template.find("{a_object}") == std::string::npos &&
      cloze_room_template.find("{object}") == std::string::npos)
    throw std::invalid_argument("llm.cloze_room_template: must contain {object} or {a_object}");
  if (cloze_surface_template.find("{a_object}") == std::string::npos &&
      cloze_surface_template.find("{object}") == std::string::npos)
    throw std::invalid_argument("llm.cloze_surface_template: must contain {object} or {a_object}");
  if (prior.room_weights.size() != 2 || prior.surface_weights.size() != 2)
    throw std::invalid_argument("prior.*_weights: expected [model, base_rate] exponents");
  if (prior.source == "calibrated" && prior.calibration().empty())
    throw std::invalid_argument("prior.calibration." + prior.world +
                                ": prior.source calibrated "
                                "needs a calibration file (config/priors/, docs/priors.md)");
  if (backoff_max_s < backoff_initial_s)
    throw std::invalid_argument("llm.backoff_max_s: must be >= llm.backoff_initial_s");
}

LlmConfig LoadLlmConfig(const std::vector<std::string>& files) {
  core::ConfigReader root = core::ConfigReader::FromFiles(files);
  LlmConfig cfg;
  core::ReadSection(root, "llm", &cfg);
  core::ReadSection(root, "prior", &cfg.prior);
  cfg.Validate();
  return cfg;
}

}  // namespace coco::llm
