// Top-down PNG rendering of a household (OpenCV): rooms, walls, surfaces, obstacles,
// ground-truth objects, the robot with its heading and camera frustum, and optionally one
// object's belief (particles as dots, bel(x_r, x_s) per surface as fill colour + number).
#pragma once

#include <opencv2/core.hpp>

#include <string>

#include "coco/core/belief.h"
#include "coco/core/camera.h"
#include "coco/core/config.h"
#include "coco/core/household.h"
#include "coco/core/robot.h"

namespace coco::render {

struct RenderOptions {
  double pixels_per_m = 100.0;  ///< image scale [px/m]
  int margin_px = 30;           ///< border around the household [px]
  bool draw_objects = true;     ///< ground-truth objects (simulator / debugging only)
  bool draw_labels = true;      ///< room, surface and object names
  bool draw_frustum = true;     ///< camera field of view (needs a robot state)
  double font_scale = 0.4;      ///< OpenCV Hershey font scale
  core::CameraConfig camera;    ///< for the frustum (not read from the render section)
  void Read(core::ConfigReader& r);
};

/// Renders the household. `robot` and `belief` may be null; `object` selects the belief.
/// `memory` (may be null): the household memory's remembered objects, drawn as rings whose
/// opacity is how sure the robot still is (p_there), labelled with the class and p_there.
cv::Mat Render(const core::Household& h, const RenderOptions& opt,
               const core::RobotState* robot = nullptr, const core::BeliefState* belief = nullptr,
               const std::string& object = "", const core::MemorySummary* memory = nullptr);

/// Writes a PNG; throws std::runtime_error naming the path on failure.
void SavePng(const cv::Mat& image, const std::string& path);

}  // namespace coco::render
