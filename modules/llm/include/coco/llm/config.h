// Configuration of the LLM gateway (section `llm:` of config/coco.yaml).
//
// Two OpenAI-compatible servers: one for completions/chat (llama-server by default, or a hosted
// model such as GPT-4o) and one for embeddings (modules/llm/model_servers/embed_server.py by
// default). The API key is never in config: `api_key_env` names the environment variable that holds
// it.
#pragma once

#include <string>
#include <vector>

#include "coco/core/shared_config.h"

namespace coco::llm {

struct LlmConfig {
  // --- servers ---
  std::string completions_base_url =
      "http://127.0.0.1:18081/v1";  ///< /completions, /chat/completions
  std::string embeddings_base_url = "http://127.0.0.1:18082/v1";  ///< /embeddings
  std::string model = "gemma-3-270m-q4_k_m";         ///< model name sent for completions/chat
  std::string embedding_model = "all-MiniLM-L6-v2";  ///< model name sent for embeddings
  std::string api_key_env = "";  ///< NAME of the env var holding the API key ("" = no key)

  // --- HTTP ---
  double connect_timeout_s = 2.0;   ///< TCP connect timeout [s]
  double request_timeout_s = 60.0;  ///< whole-request timeout [s]
  int max_retries = 3;              ///< extra attempts on HTTP 429/5xx and on connect failures
  double backoff_initial_s = 0.25;  ///< first retry delay [s], doubled per attempt
  double backoff_max_s = 8.0;       ///< cap on any retry delay, Retry-After included [s]
  int max_concurrency = 2;          ///< HTTP requests in flight at once (2 cores here)
  /// Largest reply body accepted [bytes]: a longer one is refused as it arrives, naming the
  /// URL (a server streaming without end must not exhaust memory). Replies here are <= ~100 kB.
  int64_t max_reply_bytes = 4 << 20;
  /// coco_llm_gateway: a cache that cannot be opened (a full disk) is tried again this often [s].
  double cache_retry_s = 30.0;
  int seed = 1;  ///< seeds backoff jitter and the model's sampler

  // --- priors (Sec. III-A) ---
  /// cloze | mcqa | embedding. mcqa needs a strong model (GPT-4o); embedding = softmax of the
  /// cosine between the object's and each option's name embeddings / embedding_temperature.
  std::string prior_mode = "cloze";
  double embedding_temperature = 0.05;   ///< softmax temperature on cosines (prior_mode embedding)
  int mcqa_orders = 4;                   ///< cyclic option orders averaged (1 = as given)
  int mcqa_top_logprobs = 20;            ///< top_logprobs asked for (OpenAI allows <= 20)
  std::string mcqa_endpoint = "chat";    ///< chat | completions
  std::vector<double> letter_token_ids;  ///< token ids of "A","B",... for logit_bias (empty = none)
  double logit_bias = 100.0;             ///< bias added to the letter tokens
  double prob_floor = 0.01;              ///< every option gets at least this before normalising
  int cloze_logprobs = 500;              ///< top-N first tokens asked for in one request
  int cloze_max_tokens = 1;              ///< option tokens scored (1 = first token only)
  std::string cloze_room_template = "In a house, {a_object} is usually found in the";
  std::string cloze_surface_template = "In {a_room}, {a_object} is usually found on the";
  std::string cloze_null_object = "thing";  ///< content-free subject for calibration
  /// Softmax temperature on the calibrated cloze scores (> 1 flattens). The raw scores of a
  /// 270M model are far too confident for the Housekeep placement distribution; the default
  /// is fitted on the Housekeep train objects (docs/priors.md).
  double cloze_temperature = 8.0;
  /// Content-free calibration: subtract each option's score after cloze_null_object (false:
  /// the raw scores).
  bool cloze_calibrate = false;  // with examples, calibration hurt (docs/priors.md)
  /// Few-shot prompts: this many train-split objects with their human-preferred receptacle
  /// (room) before the question (0 = zero-shot). Needs prior_data_*.
  int prior_examples = 4;

  /// How the prior is made from the answer (section prior:, shared with the estimator; read
  /// by LoadLlmConfig and the stack's loaders, not by Read).
  core::PriorConfig prior;
  /// The annotations the base rate and the examples are learned from: the CSV, the splits
  /// file and the split (train: a val or test object's own annotations never reach it).
  std::string prior_data_csv = "../shared/housekeep/housekeep_rankings.csv";
  std::string prior_data_splits = "../shared/housekeep/splits.yaml";
  std::string prior_data_split = "train";
  std::string prior_data_normalisation = "positive";  ///< as generator.normalisation
  /// The same data derived once into a small file (coco_prior_data; docs/llm.md "The derived
  /// prior data (deployments)"): when set, read instead of the annotations (prior_data_csv
  /// and _splits are not opened), and its split and normalisation must equal the two above.
  /// "" = the annotations.
  std::string prior_data_file = "";

  // --- co-location model (Sec. III-B, Appendix A) ---
  /// description (the paper: embed the model's three sentences) | name (embed the class name).
  /// name by default: the offline base model only repeats the prompt (docs/llm.md).
  std::string similarity_source = "name";
  int description_max_tokens = 120;

  // --- toggler (Appendix B) ---
  /// top_logprobs for the toggler: small models put True/False far down the list (OpenAI: <= 20).
  int toggle_top_logprobs = 500;
  std::string toggle_mode =
      "list";  ///< llm | list (list: the small model is at chance, docs/llm.md)
  /// Classes spread through a house (co-location model off for them). Used by toggle_mode
  /// list and as the fallback when the model fails.
  std::vector<std::string> toggle_spread_classes = {"light_switch",
                                                    "doorknob",
                                                    "door_handle",
                                                    "power_outlet",
                                                    "smoke_detector",
                                                    "light_bulb",
                                                    "lamp",
                                                    "trash_can",
                                                    "wastebasket",
                                                    "tissue_box",
                                                    "clock",
                                                    "picture_frame",
                                                    "cushion",
                                                    "candle",
                                                    "plant",
                                                    "houseplant",
                                                    "rug",
                                                    "curtain",
                                                    "towel",
                                                    "battery",
                                                    "remote_control",
                                                    "charger",
                                                    "phone",
                                                    "book",
                                                    "cup",
                                                    "mug",
                                                    "water_bottle",
                                                    "shoe",
                                                    "coat_hanger",
                                                    "mirror"};

  // --- LGBU (Appendix C) ---
  /// cloze | mcqa: how the LGBU answer is read (as prior_mode: cloze scores each option's
  /// first token continuing the Appendix C context; mcqa asks for a letter, GPT-4o).
  std::string lgbu_mode = "cloze";
  int lgbu_orders = 1;  ///< cyclic option orders averaged for LGBU (lgbu_mode mcqa)

  // --- cache ---
  std::string cache_path = "build/llm_cache.sqlite";  ///< SQLite file ("" = no cache)

  // --- node ---
  int node_workers = 1;             ///< worker threads answering LCM requests
  double heartbeat_period_s = 1.0;  ///< [s]

  void Read(core::ConfigReader& r);
  /// Throws std::invalid_argument naming the key if values are inconsistent.
  void Validate() const;
  /// prior.source or prior_examples need the annotations (prior_data_*, or prior_data_file).
  bool NeedsPriorData() const { return prior.source != "model" || prior_examples > 0; }
};

/// Loads sections `llm` and `prior` of stacked config files (absent sections = defaults).
LlmConfig LoadLlmConfig(const std::vector<std::string>& files);

}  // namespace coco::llm
