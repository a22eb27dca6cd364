// One question to the LLM and its answer, as the estimator asks it and the gateway answers
// it, whether over LCM (llm_request_t / llm_reply_t, transport/codec.h) or in one process
// (the benchmark's harness). One type for both, so no dispatch is written twice.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace coco::core {

/// Numeric values equal the llm_request_t kind constants.
enum class QueryKind : int8_t {
  kPriorRoom = 1,
  kPriorSurface = 2,
  kSimilarity = 3,
  kToggle = 4,
  kLgbu = 5,
  kEmbedding = 6,  ///< the gateway answers it; the estimator never asks it
};
const char* ToString(QueryKind k);
/// kind constants in range (1..6).
bool ValidQueryKind(int kind);

struct LlmQuery {
  QueryKind kind = QueryKind::kPriorRoom;
  std::string object;                ///< the class the question is about (task object for priors)
  std::string other_object;          ///< kSimilarity: the second class
  std::vector<std::string> options;  ///< kPrior*/kLgbu: options in order
  std::string context;               ///< kLgbu: JSON (see LgbuContext in estimator.h)
  /// Identity of the question (kind|object|other|options...), for de-duplication.
  std::string Key() const;
};

struct LlmAnswer {
  std::vector<double> distribution;  ///< kPrior*/kLgbu: one per option
  /// If non-empty, the options `distribution` refers to (any order; matched to the query's
  /// options by text). Empty: the query's order.
  std::vector<std::string> options;
  double value = 0.0;  ///< kSimilarity: raw cosine [-1,1]; kToggle: P(spread) [0,1]
};

}  // namespace coco::core
