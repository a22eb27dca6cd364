// libFuzzer target: the YAML config loader and the layout parser. Any input must either
// parse or throw ConfigError; nothing else (no crash, no other exception).
#include <cstddef>
#include <cstdint>
#include <string>

#include "coco/core/camera.h"
#include "coco/core/config.h"
#include "coco/core/household.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    coco::core::ConfigReader r = coco::core::ConfigReader::FromString(text, "fuzz.yaml");
    coco::core::Household h = coco::core::ParseLayout(r);
    (void)coco::core::LayoutToYaml(h);
  } catch (const coco::core::ConfigError&) {
  }
  try {
    coco::core::ConfigReader root = coco::core::ConfigReader::FromString(text, "fuzz.yaml");
    coco::core::CameraConfig cam;
    coco::core::RobotConfig robot;
    coco::core::ReadSection(root, "camera", &cam);
    coco::core::ReadSection(root, "robot", &robot);
    root.FinishSections(coco::core::KnownConfigSections());
  } catch (const coco::core::ConfigError&) {
  }
  return 0;
}
