#include "coco/render/render.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>

namespace coco::render {
namespace {

core::Household Tiny() {
  const char* kLayout = R"(name: tiny
robot_start: [1.0, 1.0, 0.0]
object_classes: [apple]
rooms:
  - {name: living_room, min: [0, 0], max: [4, 4]}
surfaces:
  - {name: coffee_table, room: living_room, center: [2.5, 2], size: [1.0, 0.6, 0.45]}
walls:
  - {from: [0, 0], to: [4, 0]}
objects:
  - {name: apple, surface: coffee_table, position: [2.5, 2.0, 0.49]}
)";
  auto r = core::ConfigReader::FromString(kLayout, "tiny.yaml");
  return core::ParseLayout(r);
}

cv::Vec3b At(const cv::Mat& m, const RenderOptions& o, double x, double y, double maxy) {
  return m.at<cv::Vec3b>(static_cast<int>(o.margin_px + (maxy - y) * o.pixels_per_m),
                         static_cast<int>(o.margin_px + x * o.pixels_per_m));
}

TEST(Render, DrawsSurfacesWallsAndBeliefFill) {
  const core::Household h = Tiny();
  RenderOptions opt;
  opt.draw_labels = false;
  const cv::Mat plain = Render(h, opt);
  EXPECT_EQ(plain.cols, static_cast<int>(4 * opt.pixels_per_m) + 2 * opt.margin_px);
  // Surface fill (light blue, BGR 235,205,160) away from the apple; wall is dark.
  EXPECT_EQ(At(plain, opt, 2.2, 2.2, 4.0), cv::Vec3b(235, 205, 160));
  EXPECT_LT(At(plain, opt, 2.0, 0.0, 4.0)[0], 60);
  // A belief with bel(x_r, x_s) = 1 on the only surface changes its fill.
  core::BeliefState bel;
  core::ObjectBelief ob;
  ob.object = "apple";
  ob.room_prob = {1.0};
  ob.surface_given_room = {1.0};
  ob.surface_visibility = {0.0};
  ob.particles = {{}};
  bel.objects.push_back(ob);
  core::RobotState robot;
  robot.base = h.robot_start;
  const cv::Mat with = Render(h, opt, &robot, &bel, "apple");
  EXPECT_NE(At(with, opt, 2.2, 2.2, 4.0), cv::Vec3b(235, 205, 160));
  // The robot disc (red) at its base.
  const cv::Vec3b r = At(with, opt, 1.0, 1.12, 4.0);  // beside the white heading arrow
  EXPECT_GT(r[2], 150);
  EXPECT_LT(r[0], 120);
  const std::string path = std::string(COCO_BINARY_DIR) + "/render_test.png";
  SavePng(with, path);
  EXPECT_EQ(cv::imread(path).cols, with.cols);
  std::remove(path.c_str());
  EXPECT_THROW(SavePng(with, "/nonexistent-dir/x.png"), std::runtime_error);
}

}  // namespace
}  // namespace coco::render
