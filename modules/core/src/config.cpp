// The config reader (coco/core/config.h): loading and stacking files, the record of where each
// value came from, sections, lists and the unknown-key checks; the typed getters are in
// config_get.cpp.
#include "coco/core/config.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "config_detail.h"

namespace coco::core {
namespace detail {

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

}  // namespace detail

using detail::FormatNumber;
using detail::MarkText;
using detail::ShowValue;
using detail::Suggest;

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

const std::string& ConfigSources::Of(const std::string& full_key) const {
  std::string k = full_key;
  for (;;) {
    if (const auto it = by_key.find(k); it != by_key.end()) return files.at(it->second);
    // "a.b[2].c" -> "a.b[2]" -> "a.b" -> "a"
    const size_t dot = k.find_last_of(".[");
    if (dot == std::string::npos || dot == 0) break;
    k.resize(dot);
  }
  return files.at(0);
}

ConfigReader::ConfigReader(std::shared_ptr<const ConfigSources> sources, YAML::Node node,
                           std::string prefix)
    : sources_(std::move(sources)),
      node_(std::move(node)),
      prefix_(std::move(prefix)),
      used_(std::make_shared<std::set<std::string>>()) {
  for (const auto& f : sources_->files) source_name_ += (source_name_.empty() ? "" : " + ") + f;
}

namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot open file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

YAML::Node ParseMap(const std::string& text, const std::string& source_name) {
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
  return root;
}

// Overlays `top` (file `idx`) onto `base` key by key: mappings merge, anything else replaces
// (a list is a value: it is replaced whole, not appended to).
void Overlay(YAML::Node base, const YAML::Node& top, const std::string& prefix, size_t idx,
             std::map<std::string, size_t>* by_key) {
  for (auto it = top.begin(); it != top.end(); ++it) {
    const std::string k = it->first.Scalar();
    const std::string path = prefix.empty() ? k : prefix + "." + k;
    // A const lookup: yaml-cpp's non-const operator[] leaves a placeholder for a missing key,
    // and a key inserted after it was never found again (the overlay's value was dropped).
    const YAML::Node& cbase = base;
    YAML::Node b = cbase[k];
    if (b && b.IsMap() && it->second.IsMap()) {
      Overlay(b, it->second, path, idx, by_key);
      continue;
    }
    for (auto e = by_key->begin(); e != by_key->end();)  // the old value's keys are gone
      e = e->first.rfind(path + ".", 0) == 0 || e->first.rfind(path + "[", 0) == 0
              ? by_key->erase(e)
              : std::next(e);
    (*by_key)[path] = idx;
    if (b) {
      base[k] = it->second;
    } else {
      base.force_insert(it->first, it->second);  // keeps the overlay's key position
    }
  }
}

}  // namespace

namespace {
std::shared_ptr<ConfigRecord>& GlobalRecord() {
  static std::shared_ptr<ConfigRecord> record;
  return record;
}
}  // namespace

ConfigReader ConfigReader::FromFile(const std::string& path) {
  return Stack({{path, ReadText(path)}});
}

ConfigReader ConfigReader::FromString(const std::string& text, const std::string& source_name) {
  return Stack({{source_name, text}});
}

ConfigReader ConfigReader::FromFiles(const std::vector<std::string>& paths) {
  std::vector<std::pair<std::string, std::string>> texts;
  for (const auto& p : paths) texts.emplace_back(p, ReadText(p));
  ConfigReader r = Stack(texts);
  r.record_ = GlobalRecord();  // a config stack (--config): --print-config records it
  return r;
}

void RecordConfigReads(std::shared_ptr<ConfigRecord> record) { GlobalRecord() = std::move(record); }
std::shared_ptr<ConfigRecord> RecordedConfigReads() { return GlobalRecord(); }

void ConfigRecord::Add(Entry e) {
  for (auto& old : entries) {
    if (old.key == e.key) {
      old = std::move(e);
      return;
    }
  }
  entries.push_back(std::move(e));
}

const ConfigRecord::Entry* ConfigRecord::Find(const std::string& key) const {
  for (const auto& e : entries)
    if (e.key == key) return &e;
  return nullptr;
}

std::string ConfigRecord::Listing() const {
  std::ostringstream o;
  for (const auto& e : entries)
    o << e.key << ": " << e.value << "  # " << (e.where.empty() ? "default" : e.where) << "\n";
  return o.str();
}

ConfigReader ConfigReader::FromStrings(
    const std::vector<std::pair<std::string, std::string>>& texts) {
  return Stack(texts);
}

ConfigReader ConfigReader::Stack(const std::vector<std::pair<std::string, std::string>>& texts) {
  auto sources = std::make_shared<ConfigSources>();
  if (texts.empty()) {  // no file: every key at its default
    sources->files.push_back("(defaults)");
    return ConfigReader(sources, YAML::Node(YAML::NodeType::Map), "");
  }
  YAML::Node root;
  for (size_t i = 0; i < texts.size(); ++i) {
    sources->files.push_back(texts[i].first);
    YAML::Node top = ParseMap(texts[i].second, texts[i].first);
    if (i == 0) {
      root = top;
    } else {
      Overlay(root, top, "", i, &sources->by_key);
    }
  }
  return ConfigReader(sources, root, "");
}

const std::string& ConfigReader::SourceOf(const std::string& key) const {
  return sources_->Of(FullKey(key));
}

std::string ConfigReader::FullKey(const std::string& key) const {
  if (prefix_.empty()) return key;
  if (key.empty()) return prefix_;
  return prefix_ + "." + key;
}

std::string ConfigReader::Where(const std::string& key) const {
  YAML::Mark mark = node_.Mark();
  const std::string& file = SourceOf(key);
  if (!key.empty()) {
    // Point at the key itself when present; a value an overlay replaced is where the
    // overlay wrote it (the key's own position is the base file's).
    const bool overlaid = !sources_->by_key.empty() && &file != &sources_->files.at(0);
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      if (it->first.Scalar() == key) {
        mark = overlaid && !it->second.Mark().is_null() ? it->second.Mark() : it->first.Mark();
        break;
      }
    }
  }
  return MarkText(file, mark) + ": key '" + FullKey(key) + "': ";
}

void ConfigReader::Fail(const std::string& key, const std::string& what) const {
  throw ConfigError(Where(key) + what);
}

bool ConfigReader::Has(const std::string& key) const { return static_cast<bool>(node_[key]); }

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

ConfigReader ConfigReader::Section(const std::string& key) {
  auto n = Lookup(key, Presence::kRequired);
  if (!n->IsMap()) Fail(key, "expected a mapping, got " + ShowValue(*n));
  return Child(*n, FullKey(key));
}

std::optional<ConfigReader> ConfigReader::OptionalSection(const std::string& key) {
  auto n = Lookup(key, Presence::kOptional);
  // Recording: an absent section reads as an empty one, so its defaults are recorded.
  if (!n && !record_) return std::nullopt;
  if (!n || n->IsNull()) return Child(YAML::Node(YAML::NodeType::Map), FullKey(key));
  if (!n->IsMap()) Fail(key, "expected a mapping, got " + ShowValue(*n));
  return Child(*n, FullKey(key));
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
      throw ConfigError(MarkText(sources_->Of(child), item.Mark()) + ": key '" + child +
                        "': expected a mapping, got " + ShowValue(item));
    }
    out.push_back(Child(item, child));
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
      throw ConfigError(MarkText(SourceOf(k), it->first.Mark()) + ": key '" + FullKey(k) +
                        "': unknown key" + Suggest(k, known));
    }
  }
}

void ConfigReader::FinishSections(const std::vector<std::string>& known_sections) const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (std::find(known_sections.begin(), known_sections.end(), k) == known_sections.end()) {
      throw ConfigError(MarkText(SourceOf(k), it->first.Mark()) + ": key '" + FullKey(k) +
                        "': unknown section" + Suggest(k, known_sections));
    }
  }
}

namespace {
void List(const YAML::Node& n, const std::string& path, const ConfigSources& src,
          std::ostringstream* o) {
  if (n.IsMap() && n.size() > 0) {
    for (auto it = n.begin(); it != n.end(); ++it)
      List(it->second, path.empty() ? it->first.Scalar() : path + "." + it->first.Scalar(), src, o);
    return;
  }
  YAML::Emitter e;
  e << YAML::Flow << n;
  *o << path << ": " << (n.IsNull() ? "" : e.c_str()) << "  # " << MarkText(src.Of(path), n.Mark())
     << "\n";
}
}  // namespace

std::string ConfigListing(const ConfigReader& root) {
  std::ostringstream o;
  List(root.node(), "", root.sources(), &o);
  return o.str();
}

const std::vector<std::string>& KnownConfigSections() {
  static const std::vector<std::string> kSections = {
      "seed", "camera",   "robot",  "estimator", "llm",         "planner",
      "sim",  "executor", "render", "generator", "detect_cost", "prior"};
  return kSections;
}

}  // namespace coco::core
