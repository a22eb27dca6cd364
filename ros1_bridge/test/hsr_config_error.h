// The bridge tests' view of a bad config/hsr.yaml: the error ParseHsrConfig gives for `text`.
#pragma once

#include <string>

#include "coco/core/config.h"
#include "coco/ros1_bridge/hsr_config.h"

namespace coco::ros1_bridge::test {

inline std::string ErrorOf(const std::string& text) {
  try {
    ParseHsrConfig(text, "hsr.yaml");
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace coco::ros1_bridge::test
