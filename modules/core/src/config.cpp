#include "coco/core/config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace coco::core {
namespace {

std::string MarkText(const std::string& source, const YAML::Mark& m) {
  if (m.is_null()) return source;
  return source + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string FormatNumber(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// How a value is shown back to the user: numbers bare, anything else quoted.
std::string ShowValue(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  const std::string& s = n.Scalar();
  char* end = nullptr;
  std::strtod(s.c_str(), &end);
  if (!s.empty() && end && *end == '\0') return s;
  return "\"" + s + "\"";
}

size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string Suggest(const std::string& key, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = 3;  // suggest only close matches
  for (const auto& c : candidates) {
    size_t d = EditDistance(key, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best.empty() ? "" : " (did you mean '" + best + "'?)";
}

}  // namespace

bool Range::Contains(double v) const {
  if (std::isnan(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  return v <= max;
}

std::string Range::Describe() const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  if (has_min && has_max) return " in [" + FormatNumber(min) + "," + FormatNumber(max) + "]";
  if (has_min) return std::string(min_open ? " > " : " >= ") + FormatNumber(min);
  if (has_max) return " <= " + FormatNumber(max);
  return "";
}

ConfigReader::ConfigReader(std::shared_ptr<const std::string> source, YAML::Node node,
                           std::string prefix)
    : source_(std::move(source)),
      node_(std::move(node)),
      prefix_(std::move(prefix)),
      used_(std::make_shared<std::set<std::string>>()) {}

ConfigReader ConfigReader::FromFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return FromString(ss.str(), path);
}

ConfigReader ConfigReader::FromString(const std::string& text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(MarkText(source_name, e.mark) + ": YAML syntax error: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw ConfigError(MarkText(source_name, root.Mark()) + ": expected a mapping at top level");
  }
  return ConfigReader(std::make_shared<const std::string>(source_name), root, "");
}

std::string ConfigReader::FullKey(const std::string& key) const {
  if (prefix_.empty()) return key;
  if (key.empty()) return prefix_;
  return prefix_ + "." + key;
}

std::string ConfigReader::Where(const std::string& key) const {
  YAML::Mark mark = node_.Mark();
  if (!key.empty()) {
    // Point at the key itself when present.
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.Scalar() == key) {
        mark = it->first.Mark();
        break;
      }
    }
  }
  return MarkText(*source_, mark) + ": key '" + FullKey(key) + "': ";
}

void ConfigReader::Fail(const std::string& key, const std::string& what) const {
  throw ConfigError(Where(key) + what);
}

bool ConfigReader::Has(const std::string& key) const {
  return static_cast<bool>(node_[key]);
}

std::optional<YAML::Node> ConfigReader::Lookup(const std::string& key, Presence presence) {
  used_->insert(key);
  YAML::Node n = node_[key];
  if (!n) {
    if (presence == Presence::kRequired) Fail(key, "missing required key");
    return std::nullopt;
  }
  return n;
}

double ConfigReader::ReadNumber(const std::string& key, const YAML::Node& n, const Range& range,
                                bool integer) const {
  const std::string expected =
      std::string(integer ? "expected an integer" : "expected a number") + range.Describe();
  if (!n.IsScalar()) Fail(key, expected + ", got " + ShowValue(n));
  const std::string& s = n.Scalar();
  char* end = nullptr;
  double v = std::strtod(s.c_str(), &end);
  if (s.empty() || !end || *end != '\0' || std::isnan(v)) {
    Fail(key, expected + ", got " + ShowValue(n));
  }
  if (integer && std::floor(v) != v) Fail(key, expected + ", got " + ShowValue(n));
  if (!range.Contains(v)) Fail(key, expected + ", got " + ShowValue(n));
  return v;
}

void ConfigReader::Get(const std::string& key, double* value, Range range, Presence presence) {
  if (auto n = Lookup(key, presence)) *value = ReadNumber(key, *n, range, false);
}

void ConfigReader::Get(const std::string& key, int* value, Range range, Presence presence) {
  if (auto n = Lookup(key, presence)) {
    const double v = ReadNumber(key, *n, range, true);
    if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max()) {
      Fail(key, "integer out of range, got " + ShowValue(*n));
    }
    *value = static_cast<int>(v);
  }
}

namespace {
// The whole of `s` as a decimal integer: std::errc() on success, result_out_of_range, or
// invalid_argument (not digits, or trailing characters).
template <class T>
std::errc ParseWhole(const std::string& s, T* v) {
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
  if (ec == std::errc() && end != s.data() + s.size()) return std::errc::invalid_argument;
  return ec;
}
}  // namespace

// 64-bit integers are parsed exactly (a double holds only 53 bits: seeds copied from
// episodes.csv would be silently rounded); "1e3" style integers go through ReadNumber.
void ConfigReader::Get(const std::string& key, int64_t* value, Range range, Presence presence) {
  if (auto n = Lookup(key, presence)) {
    const std::string s = n->IsScalar() ? n->Scalar() : "";
    int64_t v = 0;
    const std::errc ec = ParseWhole(s, &v);
    if (ec == std::errc::result_out_of_range)
      Fail(key, "integer out of the 64-bit range, got " + ShowValue(*n));
    if (ec != std::errc()) {
      const double d = ReadNumber(key, *n, range, true);
      if (std::fabs(d) >= 9007199254740992.0)  // 2^53: not exact as a double
        Fail(key, "write large integers without exponent or fraction, got " + ShowValue(*n));
      v = static_cast<int64_t>(d);
    }
    if (!range.Contains(static_cast<double>(v)))
      Fail(key, "expected an integer" + range.Describe() + ", got " + ShowValue(*n));
    *value = v;
  }
}

void ConfigReader::Get(const std::string& key, uint64_t* value, Presence presence) {
  if (auto n = Lookup(key, presence)) {
    const std::string s = n->IsScalar() ? n->Scalar() : "";
    uint64_t v = 0;
    const std::errc ec = ParseWhole(s, &v);
    if (ec == std::errc::result_out_of_range)
      Fail(key, "integer above 18446744073709551615, got " + ShowValue(*n));
    if (ec != std::errc())
      Fail(key, "expected an integer >= 0 (decimal digits), got " + ShowValue(*n));
    *value = v;
  }
}

void ConfigReader::Get(const std::string& key, bool* value, Presence presence) {
  if (auto n = Lookup(key, presence)) {
    const std::string s = n->IsScalar() ? n->Scalar() : "";
    if (s == "true" || s == "True" || s == "yes") {
      *value = true;
    } else if (s == "false" || s == "False" || s == "no") {
      *value = false;
    } else {
      Fail(key, "expected true or false, got " + ShowValue(*n));
    }
  }
}

void ConfigReader::Get(const std::string& key, std::string* value, Presence presence) {
  if (auto n = Lookup(key, presence)) {
    if (!n->IsScalar()) Fail(key, "expected a string, got " + ShowValue(*n));
    *value = n->Scalar();
  }
}

void ConfigReader::GetChoice(const std::string& key, std::string* value,
                             const std::vector<std::string>& allowed, Presence presence) {
  if (auto n = Lookup(key, presence)) {
    std::string list;
    for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
    if (!n->IsScalar()) Fail(key, "expected one of " + list + ", got " + ShowValue(*n));
    const std::string s = n->Scalar();
    if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
      Fail(key, "expected one of " + list + ", got " + ShowValue(*n) + Suggest(s, allowed));
    }
    *value = s;
  }
}

void ConfigReader::Get(const std::string& key, std::vector<double>* value, size_t size,
                       Presence presence, Range range) {
  if (auto n = Lookup(key, presence)) {
    const std::string expected =
        size ? "expected a list of " + std::to_string(size) + " numbers" : "expected a list of numbers";
    if (!n->IsSequence()) Fail(key, expected + ", got " + ShowValue(*n));
    if (size && n->size() != size) {
      Fail(key, expected + ", got " + std::to_string(n->size()) + " elements");
    }
    std::vector<double> out;
    for (size_t i = 0; i < n->size(); ++i) {
      out.push_back(ReadNumber(key, (*n)[i], range, false));
    }
    *value = std::move(out);
  }
}

void ConfigReader::Get(const std::string& key, std::vector<std::string>* value,
                       Presence presence) {
  if (auto n = Lookup(key, presence)) {
    if (!n->IsSequence()) Fail(key, "expected a list of strings, got " + ShowValue(*n));
    std::vector<std::string> out;
    for (size_t i = 0; i < n->size(); ++i) {
      if (!(*n)[i].IsScalar()) Fail(key, "expected a list of strings, got an element " + ShowValue((*n)[i]));
      out.push_back((*n)[i].Scalar());
    }
    *value = std::move(out);
  }
}

ConfigReader ConfigReader::Section(const std::string& key) {
  auto n = Lookup(key, Presence::kRequired);
  if (!n->IsMap()) Fail(key, "expected a mapping, got " + ShowValue(*n));
  return ConfigReader(source_, *n, FullKey(key));
}

std::optional<ConfigReader> ConfigReader::OptionalSection(const std::string& key) {
  auto n = Lookup(key, Presence::kOptional);
  if (!n) return std::nullopt;
  if (n->IsNull()) return ConfigReader(source_, YAML::Node(YAML::NodeType::Map), FullKey(key));
  if (!n->IsMap()) Fail(key, "expected a mapping, got " + ShowValue(*n));
  return ConfigReader(source_, *n, FullKey(key));
}

std::vector<ConfigReader> ConfigReader::List(const std::string& key, Presence presence) {
  std::vector<ConfigReader> out;
  auto n = Lookup(key, presence);
  if (!n || n->IsNull()) return out;
  if (!n->IsSequence()) Fail(key, "expected a list, got " + ShowValue(*n));
  for (size_t i = 0; i < n->size(); ++i) {
    const YAML::Node item = (*n)[i];
    const std::string child = FullKey(key) + "[" + std::to_string(i) + "]";
    if (!item.IsMap()) {
      throw ConfigError(MarkText(*source_, item.Mark()) + ": key '" + child +
                        "': expected a mapping, got " + ShowValue(item));
    }
    out.push_back(ConfigReader(source_, item, child));
  }
  return out;
}

std::vector<std::string> ConfigReader::Keys() const {
  std::vector<std::string> keys;
  for (auto it = node_.begin(); it != node_.end(); ++it) keys.push_back(it->first.Scalar());
  return keys;
}

void ConfigReader::Ignore(const std::string& key) { used_->insert(key); }

void ConfigReader::Finish() const {
  std::vector<std::string> known(used_->begin(), used_->end());
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (!used_->count(k)) {
      throw ConfigError(MarkText(*source_, it->first.Mark()) + ": key '" + FullKey(k) +
                        "': unknown key" + Suggest(k, known));
    }
  }
}

void ConfigReader::FinishSections(const std::vector<std::string>& known_sections) const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (std::find(known_sections.begin(), known_sections.end(), k) == known_sections.end()) {
      throw ConfigError(MarkText(*source_, it->first.Mark()) + ": key '" + FullKey(k) +
                        "': unknown section" + Suggest(k, known_sections));
    }
  }
}

const std::vector<std::string>& KnownConfigSections() {
  static const std::vector<std::string> kSections = {
      "seed", "camera",   "robot",  "estimator", "llm",  "planner",
      "sim",  "executor", "render", "generator", "bench"};
  return kSections;
}

}  // namespace coco::core
