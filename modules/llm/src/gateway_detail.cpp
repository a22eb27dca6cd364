#include "gateway_detail.h"

#include <cctype>

namespace coco::llm::detail {

std::string ClassKey(const std::string& s) {
  std::string k;
  for (char c : s)
    k += c == ' ' ? '_' : static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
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

}  // namespace coco::llm::detail
