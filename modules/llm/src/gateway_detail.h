// Helpers shared by the gateway's source files (gateway.cpp, gateway_priors.cpp,
// gateway_semantics.cpp): option checks and reply shapes. Internal: not installed.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "coco/llm/gateway.h"

namespace coco::llm::detail {

/// "Wine Glass" -> "wine_glass": the key of a class in the labelled toggler list.
std::string ClassKey(const std::string& s);
std::vector<double> Uniform(size_t n);
/// `r` as an error reply with this reason.
Reply Error(Reply r, const std::string& reason);
/// Options must be non-empty, unique and non-blank (at most max_n): "" or what is wrong.
std::string CheckOptions(const std::vector<std::string>& options, size_t max_n);
/// A question needs a non-blank object and valid options (CheckOptions).
std::string CheckQuestion(const std::string& object, const std::vector<std::string>& options,
                          size_t max_n);

}  // namespace coco::llm::detail

namespace coco::llm {

/// The HTTP calls of one answer (several prompts may make one reply): counted into the reply.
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

}  // namespace coco::llm
