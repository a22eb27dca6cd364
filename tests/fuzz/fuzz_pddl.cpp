// libFuzzer target: the PDDL parser (domain, streams and a problem against the shipped
// domain). Any input parses or throws PddlError; nothing else.
#include <cstddef>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>

#include "coco/planner/pddl.h"

namespace {
const coco::planner::Domain& ShippedDomain() {
  static const coco::planner::Domain d = [] {
    std::ifstream f(std::string(COCO_SOURCE_DIR) + "/config/pddl/domain.pddl");
    std::stringstream ss;
    ss << f.rdbuf();
    return coco::planner::ParseDomain(ss.str(), "domain.pddl");
  }();
  return d;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  using namespace coco::planner;
  try {
    Domain d = ParseDomain(text, "fuzz.pddl");
    try {
      ParseStreams(text, "fuzz.pddl", &d);
    } catch (const PddlError&) {
    }
  } catch (const PddlError&) {
  }
  try {
    ParseStreams(text, "fuzz.pddl", &ShippedDomain());
  } catch (const PddlError&) {
  }
  try {
    ParseProblem(text, "fuzz.pddl", ShippedDomain());
  } catch (const PddlError&) {
  }
  return 0;
}
