// The config reader's typed getters (coco/core/config.h): numbers with their ranges, integers,
// booleans, strings, lists of them, each value noted in the record with its source.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

#include "coco/core/config.h"
#include "config_detail.h"

namespace coco::core {

using detail::MarkText;
using detail::ShowValue;
using detail::Suggest;

namespace {
std::string FormatValue(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back as v
  return std::string(buf, r.ptr);
}
std::string FormatValue(int v) { return std::to_string(v); }
std::string FormatValue(int64_t v) { return std::to_string(v); }
std::string FormatValue(uint64_t v) { return std::to_string(v); }
std::string FormatValue(bool v) { return v ? "true" : "false"; }
std::string FormatValue(const std::string& v) {
  YAML::Emitter e;
  e << v;  // quoted only where YAML needs it ("" for empty, "a: b", ...)
  return e.c_str();
}
template <class T>
std::string FormatValue(const std::vector<T>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + FormatValue(v[i]);
  return out + "]";
}
}  // namespace

// Records the value in effect when a Get returns (read from the file or left at its default).
template <class T>
struct ConfigReader::Noted {
  const ConfigReader* reader;
  const std::string& key;
  const std::optional<YAML::Node>& node;
  const T* value;
  Noted(const ConfigReader* r, const std::string& k, const std::optional<YAML::Node>& n, const T* v)
      : reader(r), key(k), node(n), value(v) {}
  ~Noted() {
    if (reader->record_ && std::uncaught_exceptions() == 0)
      reader->Note(key, node, FormatValue(*value));
  }
};

ConfigReader ConfigReader::Child(YAML::Node node, std::string prefix) const {
  ConfigReader c(sources_, std::move(node), std::move(prefix));
  c.record_ = record_;
  return c;
}

void ConfigReader::Note(const std::string& key, const std::optional<YAML::Node>& n,
                        std::string value) const {
  if (!record_) return;
  record_->Add({FullKey(key), std::move(value), n ? MarkText(SourceOf(key), n->Mark()) : ""});
}

void ConfigReader::Get(const std::string& key, double* value, Range range, Presence presence) {
  const auto n = Lookup(key, presence);
  if (n) *value = ReadNumber(key, *n, range, false);
  Note(key, n, FormatValue(*value));
}

void ConfigReader::Get(const std::string& key, int* value, Range range, Presence presence) {
  const auto n = Lookup(key, presence);
  Noted note(this, key, n, value);
  if (n) {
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
  const auto n = Lookup(key, presence);
  Noted note(this, key, n, value);
  if (n) {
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
  const auto n = Lookup(key, presence);
  Noted note(this, key, n, value);
  if (n) {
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
  const auto n = Lookup(key, presence);
  Noted note(this, key, n, value);
  if (n) {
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
  const auto n = Lookup(key, presence);
  Noted note(this, key, n, value);
  if (n) {
    if (!n->IsScalar()) Fail(key, "expected a string, got " + ShowValue(*n));
    *value = n->Scalar();
  }
}

void ConfigReader::GetChoice(const std::string& key, std::string* value,
                             const std::vector<std::string>& allowed, Presence presence) {
  const auto n = Lookup(key, presence);
  Noted note(this, key, n, value);
  if (n) {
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
  const auto n = Lookup(key, presence);
  Noted note(this, key, n, value);
  if (n) {
    const std::string expected = size ? "expected a list of " + std::to_string(size) + " numbers"
                                      : "expected a list of numbers";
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

void ConfigReader::Get(const std::string& key, std::vector<std::string>* value, Presence presence) {
  const auto n = Lookup(key, presence);
  Noted note(this, key, n, value);
  if (n) {
    if (!n->IsSequence()) Fail(key, "expected a list of strings, got " + ShowValue(*n));
    std::vector<std::string> out;
    for (size_t i = 0; i < n->size(); ++i) {
      if (!(*n)[i].IsScalar())
        Fail(key, "expected a list of strings, got an element " + ShowValue((*n)[i]));
      out.push_back((*n)[i].Scalar());
    }
    *value = std::move(out);
  }
}

}  // namespace coco::core
