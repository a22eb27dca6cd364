// Helpers shared by the config reader's files (config.cpp: loading, stacking, sections;
// config_get.cpp: the typed getters). Internal to coco_core.
#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace coco::core::detail {

/// "file:line:column" of a YAML mark in `source`.
std::string MarkText(const std::string& source, const YAML::Mark& m);
std::string FormatNumber(double v);
/// How a value is shown back to the user: numbers bare, anything else quoted.
std::string ShowValue(const YAML::Node& n);
/// " (did you mean 'x'?)" for the nearest candidate, or "".
std::string Suggest(const std::string& key, const std::vector<std::string>& candidates);

}  // namespace coco::core::detail
