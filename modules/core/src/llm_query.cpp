#include "coco/core/llm_query.h"

namespace coco::core {

const char* ToString(QueryKind k) {
  switch (k) {
    case QueryKind::kPriorRoom:
      return "PRIOR_ROOM";
    case QueryKind::kPriorSurface:
      return "PRIOR_SURFACE";
    case QueryKind::kSimilarity:
      return "SIMILARITY";
    case QueryKind::kToggle:
      return "TOGGLE";
    case QueryKind::kLgbu:
      return "LGBU";
    case QueryKind::kEmbedding:
      return "EMBEDDING";
  }
  return "?";
}

bool ValidQueryKind(int kind) { return kind >= 1 && kind <= 6; }

std::string LlmQuery::Key() const {
  std::string k = std::to_string(static_cast<int>(kind)) + "|" + object + "|" + other_object;
  for (const auto& o : options) k += "|" + o;
  if (kind == QueryKind::kLgbu) k += "|" + context;
  return k;
}

}  // namespace coco::core
