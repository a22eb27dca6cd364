// The head and torso-lift limits every robot side checks a command against: the simulator
// (a violation FAILS the action) and the HSR bridge (it is REJECTED before anything moves).
// One check, one wording; only how numbers print differs, as each side has always printed
// them.
#pragma once

#include <cstdio>
#include <sstream>
#include <string>

#include "coco/core/camera.h"

namespace coco::core {

/// How a limit reason prints numbers.
enum class ReasonNumbers {
  /// 3 significant digits, as the simulator: "head_height 1.6 m outside [1, 1.35]"
  kSignificant,
  /// 2 decimals (head angles 3), as the bridge: "head_height 1.60 m outside [1.00, 1.35]"
  kFixed,
};

namespace detail {

inline std::string LimitNumber(double v, ReasonNumbers n, bool angle) {
  if (n == ReasonNumbers::kSignificant) {
    std::ostringstream s;
    s.precision(3);
    s << v;
    return s.str();
  }
  char buf[32];
  std::snprintf(buf, sizeof(buf), angle ? "%.3f" : "%.2f", v);
  return buf;
}

}  // namespace detail

/// "" if head pan and tilt [rad] are within robot's joint limits, else why not, e.g.
/// "head (5.000, 0.000) outside limits pan [-3.84, 1.75], tilt [-1.57, 0.52] (robot.* in
/// config/coco.yaml)".
inline std::string CheckHeadLimits(const RobotConfig& robot, double pan_rad, double tilt_rad,
                                   ReasonNumbers n) {
  if (!(pan_rad < robot.pan_min_rad || pan_rad > robot.pan_max_rad ||
        tilt_rad < robot.tilt_min_rad || tilt_rad > robot.tilt_max_rad)) {
    return "";  // the comparisons both sides always made (a NaN is not caught here)
  }
  auto num = [n](double v) { return detail::LimitNumber(v, n, false); };
  return "head (" + detail::LimitNumber(pan_rad, n, true) + ", " +
         detail::LimitNumber(tilt_rad, n, true) + ") outside limits pan [" +
         num(robot.pan_min_rad) + ", " + num(robot.pan_max_rad) + "], tilt [" +
         num(robot.tilt_min_rad) + ", " + num(robot.tilt_max_rad) +
         "] (robot.* in config/coco.yaml)";
}

/// "" if the camera height [m] (the torso lift) is within [cam.min_height_m,
/// cam.max_height_m] (1e-9 m slack for values computed from the bounds), else why not, e.g.
/// "head_height 1.60 m outside [1.00, 1.35] (camera.*_height_m)".
inline std::string CheckHeadHeight(const CameraConfig& cam, double height_m, ReasonNumbers n) {
  if (!(height_m < cam.min_height_m - 1e-9 || height_m > cam.max_height_m + 1e-9)) return "";
  auto num = [n](double v) { return detail::LimitNumber(v, n, false); };
  return "head_height " + num(height_m) + " m outside [" + num(cam.min_height_m) + ", " +
         num(cam.max_height_m) + "] (camera.*_height_m)";
}

}  // namespace coco::core
