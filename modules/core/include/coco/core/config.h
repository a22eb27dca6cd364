// One YAML config loader for every module and for layout files.
//
// A ConfigReader wraps one YAML mapping and remembers which keys were read, so Finish() can
// reject unknown keys. Every error names the file, line, column and the full dotted key:
//
//   config/x.yaml:12:3: key 'estimator.p_fn': expected a number in [0,1], got "high"
//
// Files stack (FromFiles: --config a.yaml --config b.yaml): later files override earlier ones
// key by key (a mapping merges, anything else replaces), unknown keys are still errors, and
// every error names the file that set the value; ConfigListing shows each value's source.
//
// Module config structs follow one pattern (README.md, "Adding a module"; docs/configuration.md):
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
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace coco::core {

/// Bad user input in a config or layout file. what() is the full, user-facing message.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which file of a stack set each key.
struct ConfigSources {
  std::vector<std::string> files;        ///< in stacking order; files[0] the base
  std::map<std::string, size_t> by_key;  ///< dotted key -> file index (set by an overlay)
  /// The file that set `full_key` (itself or its nearest enclosing key), else the base.
  const std::string& Of(const std::string& full_key) const;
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

/// What readers read: every key with the value in effect and the file:line that set it (none:
/// the struct's default). Filled by a recording reader (ConfigReader::Record); a recording
/// reader reads an absent optional section as an empty one, so its defaults are recorded too.
/// --print-config prints it; the defaults test compares the record of no file with that of
/// config/coco.yaml.
struct ConfigRecord {
  struct Entry {
    std::string key;    ///< dotted ("estimator.memory.enabled")
    std::string value;  ///< as YAML flow text ("0.05", "[0.2, 0.8]", "calibrated")
    std::string where;  ///< "file:line:col", or "" for the default
  };
  std::vector<Entry> entries;  ///< in reading order; a key read twice keeps its first place
  void Add(Entry e);
  const Entry* Find(const std::string& key) const;
  /// One line per key: "key: value  # file:line:col" or "# default".
  std::string Listing() const;
};

/// Every ConfigReader made by FromFiles/FromStrings from now on records into `record`
/// (nullptr: stop). --print-config turns it on before a binary reads its config.
void RecordConfigReads(std::shared_ptr<ConfigRecord> record);
std::shared_ptr<ConfigRecord> RecordedConfigReads();

class ConfigReader {
 public:
  /// Parses a file. Throws ConfigError naming the file (and line:col on YAML syntax errors).
  static ConfigReader FromFile(const std::string& path);
  /// Parses text; `source_name` stands in for the file name in messages.
  static ConfigReader FromString(const std::string& text, const std::string& source_name);
  /// Parses each file and stacks them: each later one overrides the earlier key by key.
  /// Throws ConfigError naming the file (and line:col) of a syntax error. No file: an empty
  /// mapping (every key at its default).
  static ConfigReader FromFiles(const std::vector<std::string>& paths);
  /// The same for texts (name, text) in stacking order (tests).
  static ConfigReader FromStrings(const std::vector<std::pair<std::string, std::string>>& texts);

  /// The file name used in messages (a stack: its files joined by " + ").
  const std::string& source() const { return source_name_; }
  /// The file that set `key` of this mapping (or this mapping itself when empty).
  const std::string& SourceOf(const std::string& key = "") const;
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
                 const std::vector<std::string>& allowed, Presence presence = Presence::kOptional);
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

  /// Records every key this reader and the readers made from it read (ConfigRecord).
  void Record(std::shared_ptr<ConfigRecord> record) { record_ = std::move(record); }

  /// Throws ConfigError on the first key that was never read ("unknown key").
  void Finish() const;
  /// Like Finish() but for the root of a multi-module file: every top-level key must be one
  /// of `known_sections`; keys that were not read are fine (another module reads them).
  void FinishSections(const std::vector<std::string>& known_sections) const;

  /// "file:line:col: key 'a.b': " for `key` (or for this mapping if key is empty).
  std::string Where(const std::string& key = "") const;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const;
  /// The YAML mapping (ConfigListing).
  const YAML::Node& node() const { return node_; }
  const ConfigSources& sources() const { return *sources_; }

 private:
  ConfigReader(std::shared_ptr<const ConfigSources> sources, YAML::Node node, std::string prefix);
  std::optional<YAML::Node> Lookup(const std::string& key, Presence presence);
  static ConfigReader Stack(const std::vector<std::pair<std::string, std::string>>& texts);
  ConfigReader Child(YAML::Node node, std::string prefix) const;
  template <class T>
  struct Noted;
  void Note(const std::string& key, const std::optional<YAML::Node>& n, std::string value) const;
  std::string FullKey(const std::string& key) const;
  double ReadNumber(const std::string& key, const YAML::Node& n, const Range& range,
                    bool integer) const;

  std::shared_ptr<const ConfigSources> sources_;
  std::string source_name_;
  YAML::Node node_;
  std::string prefix_;
  std::shared_ptr<std::set<std::string>> used_;
  std::shared_ptr<ConfigRecord> record_;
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

/// Every value of a (stacked) config, one line each, "key.path: value  # file:line" (the file
/// that set it): what --print-config prints.
std::string ConfigListing(const ConfigReader& root);

}  // namespace coco::core
