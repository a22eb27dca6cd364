// coco_render: top-down PNG of a layout (walls, surfaces, obstacles, objects, robot start).
//
//   coco_render --layout config/scenarios/hsr_apartment.yaml --out build/artifacts/apartment.png
//               [--config config/coco.yaml] [--pan RAD --tilt RAD]
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <filesystem>
#include <iostream>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/render/render.h"

int main(int argc, char** argv) {
  CLI::App app{"Render a household layout top-down to PNG"};
  std::string layout, out;
  double pan = 0.0, tilt = 0.0, head_height = 0.0;
  bool no_robot = false;
  coco::core::ConfigOptions copts;  // render: and camera: sections (none: the defaults)
  copts.files.clear();
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--layout", layout, "layout YAML")->required();
  app.add_option("--out", out, "output PNG")->required();
  app.add_option("--pan", pan, "head pan for the drawn frustum [rad]");
  app.add_option("--tilt", tilt, "head tilt for the drawn frustum [rad]");
  app.add_option("--head-height", head_height, "camera height [m] (default camera.min_height_m)");
  app.add_flag("--no-robot", no_robot, "do not draw the robot at robot_start");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_render");
    coco::render::RenderOptions opt;
    {
      auto root = coco::core::ConfigReader::FromFiles(copts.files);
      coco::core::ReadSection(root, "render", &opt);
      coco::core::ReadSection(root, "camera", &opt.camera);
    }
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    const coco::core::Household h = coco::core::LoadLayout(layout);
    coco::core::RobotState robot;
    robot.base = h.robot_start;
    robot.head_pan = pan;
    robot.head_tilt = tilt;
    robot.head_height_m = head_height > 0.0 ? head_height : opt.camera.min_height_m;
    const cv::Mat img = coco::render::Render(h, opt, no_robot ? nullptr : &robot);
    const auto parent = std::filesystem::path(out).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    coco::render::SavePng(img, out);
    spdlog::info("wrote {} ({}x{} px)", out, img.cols, img.rows);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_render: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
