// One YAML config loader for every module and for layout files.
//
// A ConfigReader wraps one YAML mapping and remembers which keys were read, so Finish() can
// reject unknown keys. Every error names the file, line, column and the full dotted key:
//
//   config/x.yaml:12:3: key 'estimator.p_fn': expected a number in [0,1], got "high"
//
// Module config structs follow one pattern (see docs/adding-a-module.md):
//
//   struct FooConfig {
//     double speed_mps = 0.3;  ///< base speed [m/s]
//     void Read(core::ConfigReader& r) { r.Get("speed_mps", &speed_mps, core::Range::Positive()); }
//   };
//   FooConfig cfg;  core::ReadSection(root, "foo", &cfg);   // Read() + Finish()
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace coco::core {

/// Bad user input in a config or layout file. what() is the full, user-facing message.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Inclusive numeric bounds for Get().
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  ///< true: value must be > min
  static Range Any() { return {}; }
  static Range Unit() { return {0.0, 1.0, false}; }
  static Range Positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range NonNegative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range Between(double lo, double hi) { return {lo, hi, false}; }
  bool Contains(double v) const;
  std::string Describe() const;  ///< e.g. "in [0,1]", "> 0"
};

enum class Presence { kOptional, kRequired };

class ConfigReader {
 public:
  /// Parses a file. Throws ConfigError naming the file (and line:col on YAML syntax errors).
  static ConfigReader FromFile(const std::string& path);
  /// Parses text; `source_name` stands in for the file name in messages.
  static ConfigReader FromString(const std::string& text, const std::string& source_name);

  /// The file name used in messages.
  const std::string& source() const { return *source_; }
  /// Dotted key path of this mapping ("" for the root).
  const std::string& prefix() const { return prefix_; }

  bool Has(const std::string& key) const;

  /// Scalars. An absent optional key keeps *value; a present one must have the right type.
  void Get(const std::string& key, double* value, Range range = {},
           Presence presence = Presence::kOptional);
  void Get(const std::string& key, int* value, Range range = {},
           Presence presence = Presence::kOptional);
  void Get(const std::string& key, int64_t* value, Range range = {},
           Presence presence = Presence::kOptional);
  /// Exact unsigned 64-bit integer (seeds: every value of DeriveSeed, up to 2^64 - 1).
  void Get(const std::string& key, uint64_t* value, Presence presence = Presence::kOptional);
  void Get(const std::string& key, bool* value, Presence presence = Presence::kOptional);
  void Get(const std::string& key, std::string* value, Presence presence = Presence::kOptional);
  /// A string that must be one of `allowed`.
  void GetChoice(const std::string& key, std::string* value,
                 const std::vector<std::string>& allowed,
                 Presence presence = Presence::kOptional);
  /// A list of numbers; `size` > 0 requires exactly that many.
  void Get(const std::string& key, std::vector<double>* value, size_t size = 0,
           Presence presence = Presence::kOptional, Range range = {});
  void Get(const std::string& key, std::vector<std::string>* value,
           Presence presence = Presence::kOptional);

  /// A nested mapping. Required: throws if absent.
  ConfigReader Section(const std::string& key);
  std::optional<ConfigReader> OptionalSection(const std::string& key);
  /// A list of mappings (absent optional list gives an empty vector).
  std::vector<ConfigReader> List(const std::string& key, Presence presence = Presence::kOptional);
  /// Keys of this mapping, in file order (for maps keyed by name).
  std::vector<std::string> Keys() const;
  /// Marks a key as read without reading it (for keys handled elsewhere).
  void Ignore(const std::string& key);

  /// Throws ConfigError on the first key that was never read ("unknown key").
  void Finish() const;
  /// Like Finish() but for the root of a multi-module file: every top-level key must be one
  /// of `known_sections`; keys that were not read are fine (another module reads them).
  void FinishSections(const std::vector<std::string>& known_sections) const;

  /// "file:line:col: key 'a.b': " for `key` (or for this mapping if key is empty).
  std::string Where(const std::string& key = "") const;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;

 private:
  ConfigReader(std::shared_ptr<const std::string> source, YAML::Node node, std::string prefix);
  std::optional<YAML::Node> Lookup(const std::string& key, Presence presence);
  std::string FullKey(const std::string& key) const;
  double ReadNumber(const std::string& key, const YAML::Node& n, const Range& range,
                    bool integer) const;

  std::shared_ptr<const std::string> source_;
  YAML::Node node_;
  std::string prefix_;
  std::shared_ptr<std::set<std::string>> used_;
};

/// Reads section `key` of `root` into `cfg` (cfg.Read(reader)), then Finish(). An absent
/// section keeps the defaults.
template <class T>
void ReadSection(ConfigReader& root, const std::string& key, T* cfg) {
  if (auto section = root.OptionalSection(key)) {
    cfg->Read(*section);
    section->Finish();
  }
}

/// Top-level sections of config/coco.yaml (one per module config struct).
const std::vector<std::string>& KnownConfigSections();

}  // namespace coco::core
