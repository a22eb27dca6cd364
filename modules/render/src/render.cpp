#include "coco/render/render.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace coco::render {

void RenderOptions::Read(core::ConfigReader& r) {
  r.Get("pixels_per_m", &pixels_per_m, core::Range::Between(5, 1000));
  r.Get("margin_px", &margin_px, core::Range::Between(0, 1000));
  r.Get("draw_objects", &draw_objects);
  r.Get("draw_labels", &draw_labels);
  r.Get("draw_frustum", &draw_frustum);
  r.Get("font_scale", &font_scale, core::Range::Between(0.1, 5));
}

namespace {

constexpr double kBaseRadiusM = 0.22;  // drawing only (HSR footprint)

class Canvas {
 public:
  Canvas(const core::Household& h, const RenderOptions& o) : opt_(o) {
    bounds_ = h.Bounds();
    const Eigen::Vector2d size = bounds_.max - bounds_.min;
    const int w = static_cast<int>(std::ceil(size.x() * o.pixels_per_m)) + 2 * o.margin_px;
    const int ht = static_cast<int>(std::ceil(size.y() * o.pixels_per_m)) + 2 * o.margin_px;
    img = cv::Mat(std::max(ht, 10), std::max(w, 10), CV_8UC3, cv::Scalar(255, 255, 255));
  }
  cv::Point Px(const Eigen::Vector2d& p) const {
    const double u = opt_.margin_px + (p.x() - bounds_.min.x()) * opt_.pixels_per_m;
    const double v = opt_.margin_px + (bounds_.max.y() - p.y()) * opt_.pixels_per_m;
    return {static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v))};
  }
  std::vector<cv::Point> Poly(const core::Box& b) const {
    std::vector<cv::Point> out;
    for (const auto& c : b.Corners2d()) out.push_back(Px(c));
    return out;
  }
  void FillBox(const core::Box& b, const cv::Scalar& fill, const cv::Scalar& edge) {
    const auto poly = Poly(b);
    cv::fillConvexPoly(img, poly, fill, cv::LINE_AA);
    cv::polylines(img, std::vector<std::vector<cv::Point>>{poly}, true, edge, 1, cv::LINE_AA);
  }
  // Draws a label; with `avoid`, moves it down (then up) in steps of its height until it
  // overlaps no earlier avoiding label.
  void Text(const std::string& s, cv::Point p, const cv::Scalar& c, double scale_mul = 1.0,
            bool centred = false, bool avoid = false) {
    const double scale = opt_.font_scale * scale_mul;
    int base = 0;
    const cv::Size sz = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, 1, &base);
    if (centred) p = {p.x - sz.width / 2, p.y + sz.height / 2};
    if (avoid) {
      const int step = sz.height + 4;
      const cv::Point p0 = p;
      for (int k = 1; k < 12; ++k) {
        const cv::Rect r(p.x - 1, p.y - sz.height - 2, sz.width + 2, sz.height + base + 3);
        bool clash = false;
        for (const auto& o : placed_) clash |= (r & o).area() > 0;
        if (!clash) break;
        p = p0 + cv::Point(0, (k % 2 == 1 ? 1 : -1) * ((k + 1) / 2) * step);
      }
      placed_.push_back(cv::Rect(p.x - 1, p.y - sz.height - 2, sz.width + 2, sz.height + base + 3));
    }
    // A white halo keeps labels readable over fills and walls.
    cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 3,
                cv::LINE_AA);
    cv::putText(img, s, p, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
  }
  double ppm() const { return opt_.pixels_per_m; }

  cv::Mat img;

 private:
  RenderOptions opt_;
  core::Rect bounds_;
  std::vector<cv::Rect> placed_;
};

// Viridis-like ramp from pale (0) to saturated blue-violet (1), BGR.
cv::Scalar BeliefColour(double p) {
  p = std::clamp(p, 0.0, 1.0);
  const cv::Scalar lo(235, 245, 250), hi(130, 20, 200);
  return lo + (hi - lo) * p;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f", v);
  return buf;
}

}  // namespace

cv::Mat Render(const core::Household& h, const RenderOptions& opt, const core::RobotState* robot,
               const core::BeliefState* belief, const std::string& object,
               const core::MemorySummary* memory) {
  Canvas c(h, opt);
  const core::ObjectBelief* ob = belief ? belief->Find(object) : nullptr;
  if (ob && (ob->room_prob.size() != h.rooms.size() ||
             ob->surface_given_room.size() != h.surfaces.size()))
    throw std::invalid_argument("render: belief for '" + object +
                                "' does not match the household's rooms/surfaces");

  // Rooms.
  const cv::Scalar room_fill[2] = {cv::Scalar(246, 246, 246), cv::Scalar(236, 240, 236)};
  for (size_t i = 0; i < h.rooms.size(); ++i) {
    const auto& r = h.rooms[i];
    cv::rectangle(c.img, c.Px({r.bounds.min.x(), r.bounds.max.y()}),
                  c.Px({r.bounds.max.x(), r.bounds.min.y()}), room_fill[i % 2], cv::FILLED);
  }
  // Walls.
  for (const auto& w : h.walls) c.FillBox(w, cv::Scalar(40, 40, 40), cv::Scalar(0, 0, 0));
  // Surfaces (belief fill if given).
  for (size_t s = 0; s < h.surfaces.size(); ++s) {
    const auto& sf = h.surfaces[s];
    const double joint = ob ? ob->SurfaceJoint(h, static_cast<int>(s)) : 0.0;
    c.FillBox(sf.box, ob ? BeliefColour(joint) : cv::Scalar(235, 205, 160),
              cv::Scalar(160, 80, 20));
  }
  // Obstacles.
  for (const auto& b : h.obstacles) c.FillBox(b, cv::Scalar(0, 210, 250), cv::Scalar(0, 140, 180));
  // Particles.
  if (ob)
    for (const auto& list : ob->particles)
      for (const auto& p : list)
        cv::circle(c.img, c.Px(p.position.head<2>()), 1, cv::Scalar(30, 30, 200), cv::FILLED);
  // Objects.
  if (opt.draw_objects)
    for (const auto& o : h.objects) {
      core::Box b;
      b.center = o.position;
      b.half = o.half;
      c.FillBox(b, cv::Scalar(130, 130, 130), cv::Scalar(50, 50, 50));
    }
  // Remembered objects: a ring per class where it was last seen, as opaque as the robot is
  // sure it is still there (magenta: what the robot knows, not ground truth).
  if (memory)
    for (const auto& m : memory->objects) {
      const double a = std::clamp(m.p_there, 0.0, 1.0);
      cv::Mat overlay = c.img.clone();
      cv::circle(overlay, c.Px(m.position.head<2>()), std::max(4, static_cast<int>(0.07 * c.ppm())),
                 cv::Scalar(180, 40, 200), 2, cv::LINE_AA);
      cv::addWeighted(overlay, 0.15 + 0.85 * a, c.img, 0.85 - 0.85 * a, 0.0, c.img);
    }
  if (ob && ob->found)
    cv::drawMarker(c.img, c.Px(ob->found_position.head<2>()), cv::Scalar(0, 0, 255),
                   cv::MARKER_CROSS, 14, 2);
  // Robot and camera frustum.
  if (robot) {
    const Eigen::Vector2d b = robot->base.xy();
    if (opt.draw_frustum) {
      const core::CameraPose cam = core::CameraOf(opt.camera, *robot);
      const double half = 0.5 * opt.camera.hfov_deg * core::kPi / 180.0;
      // Horizontal extent of the depth range along the optical axis.
      const double cp = std::max(0.05, std::cos(cam.pitch));
      const double rmin = opt.camera.min_range_m * cp, rmax = opt.camera.max_range_m * cp;
      std::vector<cv::Point> wedge;
      const int n = 16;
      for (int k = 0; k <= n; ++k) {
        const double a = cam.yaw - half + 2 * half * k / n;
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        wedge.push_back(c.Px(cam.position.head<2>() + rmax * dir));
      }
      for (int k = n; k >= 0; --k) {
        const double a = cam.yaw - half + 2 * half * k / n;
        const Eigen::Vector2d dir(std::cos(a), std::sin(a));
        wedge.push_back(c.Px(cam.position.head<2>() + rmin * dir));
      }
      cv::Mat overlay = c.img.clone();
      cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{wedge}, cv::Scalar(120, 220, 120),
                   cv::LINE_AA);
      cv::addWeighted(overlay, 0.35, c.img, 0.65, 0.0, c.img);
      cv::polylines(c.img, std::vector<std::vector<cv::Point>>{wedge}, true,
                    cv::Scalar(40, 150, 40), 1, cv::LINE_AA);
    }
    const int rad = std::max(3, static_cast<int>(kBaseRadiusM * c.ppm()));
    cv::circle(c.img, c.Px(b), rad, cv::Scalar(60, 60, 220), cv::FILLED, cv::LINE_AA);
    cv::circle(c.img, c.Px(b), rad, cv::Scalar(20, 20, 120), 1, cv::LINE_AA);
    const Eigen::Vector2d heading(std::cos(robot->base.yaw), std::sin(robot->base.yaw));
    const Eigen::Vector2d tip = b + 1.6 * kBaseRadiusM * heading;
    cv::arrowedLine(c.img, c.Px(b), c.Px(tip), cv::Scalar(255, 255, 255), 2, cv::LINE_AA, 0, 0.35);
    if (!robot->held_object.empty() && opt.draw_labels)
      c.Text("holding " + robot->held_object, c.Px(b) + cv::Point(rad + 4, -rad),
             cv::Scalar(20, 20, 120));
  }
  // Labels last so nothing covers them.
  if (opt.draw_labels) {
    for (size_t i = 0; i < h.rooms.size(); ++i) {
      const auto& r = h.rooms[i];
      std::string label = r.name;
      if (ob) label += "  bel(r)=" + Num(ob->room_prob[i]);
      c.Text(label, c.Px({r.bounds.min.x(), r.bounds.max.y()}) + cv::Point(8, 20),
             cv::Scalar(90, 60, 20), 1.3, false, true);
    }
    for (size_t s = 0; s < h.surfaces.size(); ++s) {
      const auto& sf = h.surfaces[s];
      const cv::Point p = c.Px(sf.box.center.head<2>());
      c.Text(sf.name, p + cv::Point(0, ob ? -7 : 0), cv::Scalar(120, 50, 10), 1.0, true, true);
      if (ob)
        c.Text(Num(ob->SurfaceJoint(h, static_cast<int>(s))), p + cv::Point(0, 9),
               cv::Scalar(0, 0, 0), 1.1, true, true);
    }
    if (opt.draw_objects)
      for (const auto& o : h.objects)
        c.Text(o.name, c.Px(o.position.head<2>()) + cv::Point(8, 4), cv::Scalar(40, 40, 40), 0.9,
               false, true);
    if (memory)
      for (const auto& m : memory->objects)
        c.Text(m.cls + " " + Num(m.p_there), c.Px(m.position.head<2>()) + cv::Point(8, -8),
               cv::Scalar(150, 30, 170), 0.8, false, true);
  }
  return c.img;
}

void SavePng(const cv::Mat& image, const std::string& path) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw std::runtime_error(path + ": cannot write PNG (does the folder exist?)");
}

}  // namespace coco::render
