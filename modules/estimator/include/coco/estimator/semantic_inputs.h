// What the estimator needs from the LLM gateway (or from the caller), independent of how
// it is delivered: in-process (the benchmark answers the queries itself) or over LCM (the
// node turns LlmQuery into llm_request_t and llm_reply_t back into LlmAnswer).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coco/core/household.h"
#include "coco/core/llm_query.h"
#include "coco/estimator/config.h"

namespace coco::estimator {

/// The question and answer types are core's (one type for the LCM node and the harness).
using core::LlmAnswer;
using core::LlmQuery;
using core::QueryKind;
using core::ToString;

/// The semantic inputs of one episode. Priors are over the household's rooms / surfaces in
/// household order (not normalised yet; the estimator floors and normalises).
struct SemanticInputs {
  std::map<std::string, std::vector<double>> room_prior;  ///< task object -> per room
  /// task object -> per surface (a distribution over all surfaces, e.g. the MCQA answer to
  /// "coffee table in living room", ...); bel(x_s | x_r) is it normalised within each room.
  std::map<std::string, std::vector<double>> surface_prior;
  std::map<std::pair<std::string, std::string>, double> similarity;  ///< (task, class) -> raw
  std::map<std::string, double> toggle;  ///< class -> P(spread through the house) [0,1]

  /// Raw similarity of (task object, class) in either order, if known.
  std::optional<double> Similarity(const std::string& task, const std::string& cls) const;
  /// Co-location toggler: true iff the class is known to be spread through the house.
  bool Spread(const std::string& cls, double threshold) const;
};

/// "living_room" -> "living room" (what the LLM reads).
std::string DisplayName(const std::string& name);
/// Room option text: the room's display name.
std::string RoomOption(const core::Room& room);
/// Surface option text: "coffee table in living room".
std::string SurfaceOption(const core::Household& h, int surface);

/// The queries method `m` needs before Initialize: PRIOR_ROOM / PRIOR_SURFACE per task object
/// (llm prior only), SIMILARITY (task object, class) and TOGGLE (class) for every class of
/// known.object_classes plus `extra_classes` (co-location methods only). Classes equal to the
/// task object are skipped (a detection of the task object is not a co-detection).
std::vector<LlmQuery> RequiredQueries(const core::Household& known,
                                      const std::vector<std::string>& task_objects,
                                      const MethodSpec& m,
                                      const std::vector<std::string>& extra_classes = {});

/// True iff `in` already holds the answer to `q`.
bool Answered(const SemanticInputs& in, const LlmQuery& q);
/// Queries of `required` not answered in `in`.
std::vector<LlmQuery> Missing(const std::vector<LlmQuery>& required, const SemanticInputs& in);
/// Stores an answer. Throws std::invalid_argument if the answer does not fit the query
/// (wrong number of options, non-finite or out-of-range values, unknown kind).
void StoreAnswer(const LlmQuery& q, const LlmAnswer& a, SemanticInputs* in);

}  // namespace coco::estimator
