#include "coco/housekeep/splits.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "coco/core/config.h"

namespace coco::housekeep {

const std::vector<std::string>& SplitNames() {
  static const std::vector<std::string> kNames = {"train", "val", "test", "all"};
  return kNames;
}

std::vector<std::string> ObjectSplits::Get(const std::string& split) const {
  if (split == "train") return train;
  if (split == "val") return val;
  if (split == "test") return test;
  if (split == "all") {
    std::vector<std::string> out = train;
    out.insert(out.end(), val.begin(), val.end());
    out.insert(out.end(), test.begin(), test.end());
    return out;
  }
  throw std::invalid_argument("split '" + split + "': expected train, val, test or all");
}

std::string ObjectSplits::SplitOf(const std::string& object) const {
  auto in = [&](const std::vector<std::string>& l) {
    return std::find(l.begin(), l.end(), object) != l.end();
  };
  if (in(train)) return "train";
  if (in(val)) return "val";
  if (in(test)) return "test";
  return "";
}

namespace {

ObjectSplits Read(core::ConfigReader& root) {
  core::ConfigReader objects = root.Section("objects");
  ObjectSplits s;
  std::map<std::string, std::string> where;
  const std::pair<const char*, std::vector<std::string>*> lists[] = {
      {"train", &s.train}, {"val", &s.val}, {"test", &s.test}};
  for (const auto& [name, list] : lists) {
    objects.Get(name, list, core::Presence::kRequired);
    if (list->empty()) objects.Fail(name, "the split has no objects");
    for (const auto& o : *list) {
      const auto [it, fresh] = where.emplace(o, name);
      if (!fresh && it->second != name)
        objects.Fail(name, "object '" + o + "' is also in split '" + it->second + "'");
    }
  }
  return s;  // the file also lists scenes (unused here): no Finish()
}

}  // namespace

ObjectSplits LoadSplits(const std::string& path) {
  auto root = core::ConfigReader::FromFile(path);
  return Read(root);
}

ObjectSplits ParseSplits(const std::string& text, const std::string& source) {
  auto root = core::ConfigReader::FromString(text, source);
  return Read(root);
}

}  // namespace coco::housekeep
