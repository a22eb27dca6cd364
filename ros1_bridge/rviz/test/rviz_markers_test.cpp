// What coco_rviz draws (rviz_markers.h), checked against hand-worked numbers. No ROS master.
#include "coco/ros1_bridge/rviz_markers.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace coco::ros1_bridge {
namespace {

using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;
constexpr double kEps = 1e-9;

// Two rooms, three surfaces: coffee_table (living room, top 0.45 m), shelf and counter
// (kitchen, tops 1.2 and 0.9 m).
core::Household Tiny() {
  core::ConfigReader r = core::ConfigReader::FromString(R"(name: tiny
object_classes: [apple, banana]
rooms:
  - {name: living_room, min: [0, 0], max: [4, 4]}
  - {name: kitchen, min: [4, 0], max: [8, 4]}
surfaces:
  - {name: coffee_table, room: living_room, center: [2, 2], size: [1.0, 0.6, 0.45]}
  - {name: shelf, room: kitchen, center: [6, 1], size: [0.8, 0.4, 1.2]}
  - {name: counter, room: kitchen, center: [6, 3], size: [1.2, 0.6, 0.9]}
)",
                                                        "tiny.yaml");
  return core::ParseLayout(r);
}

// bel(room) = (0.3, 0.7); bel(surface | room) = (1, 0.25, 0.75): joint (0.3, 0.175, 0.525).
core::ObjectBelief Apple() {
  core::ObjectBelief b;
  b.object = "apple";
  b.room_prob = {0.3, 0.7};
  b.surface_given_room = {1.0, 0.25, 0.75};
  b.surface_visibility = {0, 0, 0};
  b.particles = {{{Eigen::Vector3d(2, 2, 0.5), 0.5}, {Eigen::Vector3d(2.1, 2, 0.5), 0.5}},
                 {{Eigen::Vector3d(6, 1, 1.25), 1.0}},
                 {{Eigen::Vector3d(6, 3, 0.95), 0.2}, {Eigen::Vector3d(6.2, 3, 0.95), 0.8}}};
  return b;
}

std::map<std::string, std::vector<const Marker*>> ByNs(const MarkerArray& a) {
  std::map<std::string, std::vector<const Marker*>> out;
  for (const Marker& m : a.markers)
    if (m.action == Marker::ADD) out[m.ns].push_back(&m);
  return out;
}

TEST(RvizMarkers, PercentAndColour) {
  EXPECT_EQ(PercentText(0.525), "52%");  // printf rounds half to even on the binary value
  EXPECT_EQ(PercentText(0.175), "18%");
  EXPECT_EQ(PercentText(0.042), "4.2%");
  EXPECT_EQ(PercentText(0.0), "0.0%");
  EXPECT_EQ(PercentText(1.0), "100%");
  // sqrt ramp: 0 blue, 1/16 -> t = 0.25 cyan, 0.25 -> t = 0.5 green, 1 red.
  const auto blue = ProbabilityColor(0.0), cyan = ProbabilityColor(1.0 / 16),
             green = ProbabilityColor(0.25);
  const auto red = ProbabilityColor(1.0);
  EXPECT_FLOAT_EQ(blue.b, 1.0f);
  EXPECT_FLOAT_EQ(blue.g, 0.0f);
  EXPECT_FLOAT_EQ(cyan.g, 1.0f);
  EXPECT_FLOAT_EQ(cyan.b, 1.0f);
  EXPECT_FLOAT_EQ(green.g, 1.0f);
  EXPECT_FLOAT_EQ(green.b, 0.0f);
  EXPECT_FLOAT_EQ(green.r, 0.0f);
  EXPECT_FLOAT_EQ(red.r, 1.0f);
  EXPECT_FLOAT_EQ(red.g, 0.0f);
  EXPECT_FLOAT_EQ(ProbabilityColor(std::nan("")).b, 1.0f);  // NaN drawn as 0
}

TEST(RvizMarkers, BeliefHasABarAndALabelPerSurfaceTallestOnTheMostBelieved) {
  const core::Household h = Tiny();
  const RvizConfig cfg;  // bars 0.01 + 0.6 p
  const MarkerArray a = BeliefMarkers(h, Apple(), cfg, "map", ros::Time(5, 0));
  ASSERT_FALSE(a.markers.empty());
  EXPECT_EQ(a.markers[0].action, Marker::DELETEALL);
  for (const Marker& m : a.markers) {
    EXPECT_EQ(m.header.frame_id, "map");
    EXPECT_EQ(m.header.stamp, ros::Time(5, 0));
  }
  auto ns = ByNs(a);
  ASSERT_EQ(ns["bars"].size(), 3u);
  ASSERT_EQ(ns["labels"].size(), 3u);
  ASSERT_EQ(ns["particles"].size(), 1u);
  EXPECT_EQ(ns.count("found"), 0u);
  EXPECT_EQ(a.markers.size(), 1u + 3u + 3u + 1u);
  const double want_h[3] = {0.01 + 0.6 * 0.3, 0.01 + 0.6 * 0.175, 0.01 + 0.6 * 0.525};
  const double top[3] = {0.45, 1.2, 0.9};
  for (int s = 0; s < 3; ++s) {
    const Marker& bar = *ns["bars"][s];
    EXPECT_EQ(bar.id, s);
    EXPECT_EQ(bar.type, Marker::CYLINDER);
    EXPECT_NEAR(bar.scale.z, want_h[s], kEps);
    EXPECT_NEAR(bar.pose.position.x, h.surfaces[s].box.center.x(), kEps);
    EXPECT_NEAR(bar.pose.position.y, h.surfaces[s].box.center.y(), kEps);
    EXPECT_NEAR(bar.pose.position.z - 0.5 * bar.scale.z, top[s], kEps);  // stands on the top
    EXPECT_NEAR(bar.scale.x, 0.2, kEps);
    EXPECT_EQ(ns["labels"][s]->type, Marker::TEXT_VIEW_FACING);
  }
  EXPECT_EQ(ns["labels"][0]->text, "coffee_table\n30%");
  EXPECT_EQ(ns["labels"][1]->text, "shelf\n18%");
  EXPECT_EQ(ns["labels"][2]->text, "counter\n52%");
  // Most believed: counter (0.525), and its bar is the tallest.
  EXPECT_EQ(MostBelievedSurface(h, Apple()), 2);
  EXPECT_GT(ns["bars"][2]->scale.z, ns["bars"][0]->scale.z);
  EXPECT_GT(ns["bars"][0]->scale.z, ns["bars"][1]->scale.z);
  // Colour by probability: the counter's bar is redder than the shelf's.
  EXPECT_GT(ns["bars"][2]->color.r, ns["bars"][1]->color.r);
  // Particles: 5 points; the heaviest (0.525 x 0.8 on the counter) gets red.
  const Marker& pts = *ns["particles"][0];
  EXPECT_EQ(pts.type, Marker::POINTS);
  ASSERT_EQ(pts.points.size(), 5u);
  ASSERT_EQ(pts.colors.size(), 5u);
  EXPECT_NEAR(pts.points[4].x, 6.2, kEps);
  EXPECT_FLOAT_EQ(pts.colors[4].r, 1.0f);
  EXPECT_FLOAT_EQ(pts.colors[4].g, 0.0f);
}

TEST(RvizMarkers, FoundObjectGetsASphere) {
  core::ObjectBelief b = Apple();
  b.found = true;
  b.found_position = Eigen::Vector3d(6.1, 3.0, 0.95);
  auto ns = ByNs(BeliefMarkers(Tiny(), b, RvizConfig{}, "map", ros::Time()));
  ASSERT_EQ(ns["found"].size(), 1u);
  EXPECT_EQ(ns["found"][0]->type, Marker::SPHERE);
  EXPECT_NEAR(ns["found"][0]->pose.position.x, 6.1, kEps);
}

TEST(RvizMarkers, ObjectToShowPrefersTheTarget) {
  core::BeliefState s;
  EXPECT_EQ(ObjectToShow(s, "apple"), nullptr);
  s.objects.push_back(Apple());
  s.objects.push_back(Apple());
  s.objects[1].object = "banana";
  EXPECT_EQ(ObjectToShow(s, "banana")->object, "banana");
  EXPECT_EQ(ObjectToShow(s, "")->object, "apple");
  EXPECT_EQ(ObjectToShow(s, "cup")->object, "apple");
}

TEST(RvizMarkers, DetectionsAreSpheresWithLabelsAndTheLookFrustum) {
  core::Observation o;
  o.camera.position = Eigen::Vector3d(1, 1, 1);
  o.camera.yaw = 0.0;
  o.camera.pitch = 0.0;
  core::Detection d1, d2;
  d1.object_class = "apple";
  d1.confidence = 0.9;
  d1.position = Eigen::Vector3d(2, 1, 0.5);
  d2.object_class = "banana";
  d2.confidence = 0.8;
  d2.position = Eigen::Vector3d(2, 1.3, 0.5);
  o.detections = {d1, d2};
  core::CameraConfig cam;  // 58 x 45 deg, 3.5 m
  RvizConfig cfg;
  cfg.view_range_m = 0.0;  // the frustum to the camera's range
  const MarkerArray a = DetectionMarkers(o, "apple", cam, cfg, "map", ros::Time());
  auto ns = ByNs(a);
  ASSERT_EQ(ns["detections"].size(), 2u);
  ASSERT_EQ(ns["detection_labels"].size(), 2u);
  EXPECT_EQ(ns["detection_labels"][0]->text, "apple 0.90");
  EXPECT_EQ(ns["detection_labels"][1]->text, "banana 0.80");
  EXPECT_FLOAT_EQ(ns["detections"][0]->color.g, 0.9f);  // the target green
  EXPECT_FLOAT_EQ(ns["detections"][1]->color.r, 1.0f);  // others orange
  ASSERT_EQ(ns["look"].size(), 1u);
  const auto& pts = ns["look"][0]->points;
  ASSERT_EQ(pts.size(), 16u);
  // Camera looking along +x: the far corners at x = 1 + 3.5, y = 1 +- 3.5 tan(29 deg),
  // z = 1 +- 3.5 tan(22.5 deg).
  EXPECT_NEAR(pts[0].x, 1.0, kEps);
  EXPECT_NEAR(pts[1].x, 4.5, kEps);
  EXPECT_NEAR(pts[1].y, 1.0 + 3.5 * std::tan(29.0 * M_PI / 180.0), 1e-9);
  EXPECT_NEAR(pts[1].z, 1.0 + 3.5 * std::tan(22.5 * M_PI / 180.0), 1e-9);
  EXPECT_NEAR(pts[5].y, 1.0 - 3.5 * std::tan(29.0 * M_PI / 180.0), 1e-9);
  EXPECT_NEAR(pts[5].z, 1.0 - 3.5 * std::tan(22.5 * M_PI / 180.0), 1e-9);
  // No detections: only the clear and the frustum, so old spheres disappear.
  o.detections.clear();
  EXPECT_EQ(DetectionMarkers(o, "apple", cam, RvizConfig{}, "map", ros::Time()).markers.size(), 2u);
}

core::Plan TwoMovesAndADetect() {
  core::Plan p;
  p.status = core::PlanStatus::kSolved;
  core::Action m1, m2, det, pick;
  m1.kind = m2.kind = core::ActionKind::kMoveBase;
  m1.path = {{0, 0, 0}, {1, 0, 0}, {2, 0, M_PI / 2}};
  m2.path = {{2, 0, M_PI / 2}, {2, 1, M_PI / 2}};  // starts where m1 ended
  det.kind = core::ActionKind::kDetect;
  det.object = "apple";
  det.surface = "counter";
  det.head_pan = M_PI / 2;  // base yaw pi/2 + pan pi/2: the camera looks along -x
  det.head_tilt = -0.5;
  det.head_height_m = 1.2;
  det.target = Eigen::Vector3d(0.5, 1.05, 0.9);
  det.belief = 0.525;
  pick.kind = core::ActionKind::kPick;
  p.actions = {m1, m2, det, pick};
  return p;
}

TEST(RvizMarkers, PlanPathIsTheMoveBaseWaypointsInOrder) {
  const nav_msgs::Path path = PlanPath(TwoMovesAndADetect(), "map", ros::Time(3, 0));
  EXPECT_EQ(path.header.frame_id, "map");
  ASSERT_EQ(path.poses.size(), 4u);  // the shared waypoint once
  const double xs[4] = {0, 1, 2, 2}, ys[4] = {0, 0, 0, 1};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(path.poses[i].pose.position.x, xs[i], kEps);
    EXPECT_NEAR(path.poses[i].pose.position.y, ys[i], kEps);
    EXPECT_EQ(path.poses[i].header.frame_id, "map");
  }
  EXPECT_NEAR(path.poses[3].pose.orientation.z, std::sin(M_PI / 4), kEps);
  EXPECT_TRUE(PlanPath(core::Plan{}, "map", ros::Time()).poses.empty());
}

TEST(RvizMarkers, NextDetectViewIsFromTheEndOfTheMovesBeforeIt) {
  core::CameraConfig cam;  // forward_m 0.05
  const auto v = NextDetectView(TwoMovesAndADetect(), std::nullopt, cam);
  ASSERT_TRUE(v.has_value());
  // Base (2, 1, pi/2): optical centre 0.05 m ahead = (2, 1.05), 1.2 m up; yaw pi, pitch -0.5.
  EXPECT_NEAR(v->position.x(), 2.0, 1e-9);
  EXPECT_NEAR(v->position.y(), 1.05, 1e-9);
  EXPECT_NEAR(v->position.z(), 1.2, 1e-9);
  EXPECT_NEAR(std::abs(v->yaw), M_PI, 1e-9);
  EXPECT_NEAR(v->pitch, -0.5, 1e-9);
  // A detect with no move before it and no height needs the robot state.
  core::Plan p;
  core::Action det;
  det.kind = core::ActionKind::kDetect;
  p.actions = {det};
  EXPECT_FALSE(NextDetectView(p, std::nullopt, cam).has_value());
  core::RobotState r;
  r.base = {1, 2, 0};
  r.head_height_m = 1.1;
  const auto w = NextDetectView(p, r, cam);
  ASSERT_TRUE(w.has_value());
  EXPECT_NEAR(w->position.x(), 1.05, 1e-9);
  EXPECT_NEAR(w->position.z(), 1.1, 1e-9);
  EXPECT_FALSE(NextDetectView(core::Plan{}, r, cam).has_value());
}

TEST(RvizMarkers, PlanMarkersShowTheViewItsLabelAndTheRobot) {
  core::CameraConfig cam;
  core::RobotState r;
  r.base = {0, 0, 0};
  r.head_height_m = 1.0;
  const MarkerArray a = PlanMarkers(TwoMovesAndADetect(), r, cam, RvizConfig{}, "map", ros::Time());
  for (const Marker& m : a.markers) EXPECT_EQ(m.header.frame_id, "map");
  auto ns = ByNs(a);
  ASSERT_EQ(ns["view"].size(), 2u);
  EXPECT_EQ(ns["view"][0]->type, Marker::LINE_LIST);
  EXPECT_EQ(ns["view"][0]->points.size(), 16u);
  EXPECT_EQ(ns["view"][1]->type, Marker::ARROW);
  EXPECT_NEAR(ns["view"][1]->points[1].x, 0.5, kEps);  // to the detect's target
  ASSERT_EQ(ns["view_label"].size(), 1u);
  EXPECT_EQ(ns["view_label"][0]->text, "next: detect apple on counter (52%)");
  ASSERT_EQ(ns["robot"].size(), 2u);
  // No plan, no robot: only the clear.
  EXPECT_EQ(
      PlanMarkers(core::Plan{}, std::nullopt, cam, RvizConfig{}, "map", ros::Time()).markers.size(),
      1u);
}

TEST(RvizMarkers, WorldHasRoomsAndSurfaces) {
  const core::Household h = Tiny();
  auto ns = ByNs(WorldMarkers(h, RvizConfig{}, "map", ros::Time()));
  ASSERT_EQ(ns["rooms"].size(), 2u);
  EXPECT_EQ(ns["rooms"][0]->points.size(), 5u);  // closed outline
  EXPECT_EQ(ns["room_names"][1]->text, "kitchen");
  ASSERT_EQ(ns["surfaces"].size(), 3u);
  EXPECT_NEAR(ns["surfaces"][1]->scale.z, 1.2, kEps);
  EXPECT_NEAR(ns["surfaces"][1]->pose.position.z, 0.6, kEps);
}

// The household memory: a sphere per remembered object, opacity 0.15 + 0.85 p_there (mug
// 0.8 -> 0.83; book 0 -> 0.15), labels with the percentage.
TEST(RvizMarkers, MemoryHasASpherePerRememberedObjectAsSureAsTheRobot) {
  core::MemorySummary m;
  m.objects.push_back({"mug", "counter", {6.0, 3.0, 0.95}, 100.0, 0.8});
  m.objects.push_back({"book", "shelf", {6.0, 1.0, 1.25}, 50.0, 0.0});
  const MarkerArray a = MemoryMarkers(m, RvizConfig{}, "map", ros::Time());
  ASSERT_FALSE(a.markers.empty());
  EXPECT_EQ(a.markers.front().action, Marker::DELETEALL);
  auto ns = ByNs(a);
  ASSERT_EQ(ns["remembered"].size(), 2u);
  EXPECT_NEAR(ns["remembered"][0]->color.a, 0.15 + 0.85 * 0.8, 1e-6);
  EXPECT_NEAR(ns["remembered"][1]->color.a, 0.15, 1e-6);
  EXPECT_NEAR(ns["remembered"][0]->pose.position.x, 6.0, kEps);
  ASSERT_EQ(ns["remembered_labels"].size(), 2u);
  EXPECT_EQ(ns["remembered_labels"][0]->text, "mug 80%");
  EXPECT_EQ(ns["remembered_labels"][1]->text, "book 0.0%");
}

TEST(RvizMarkers, ConfigSectionDefaultsAndErrors) {
  const HsrConfig c = LoadHsrConfig(std::string(COCO_SOURCE_DIR) + "/config/hsr.yaml");
  const RvizConfig d;
  EXPECT_EQ(c.rviz.belief_topic, d.belief_topic);
  EXPECT_EQ(c.rviz.plan_topic, d.plan_topic);
  EXPECT_EQ(c.rviz.memory_topic, d.memory_topic);
  EXPECT_EQ(c.rviz.period_s, d.period_s);
  EXPECT_EQ(c.rviz.bar_max_height_m, d.bar_max_height_m);
  EXPECT_EQ(c.rviz.object, "");
  EXPECT_EQ(c.rviz.view_range_m, d.view_range_m);
  EXPECT_EQ(c.rviz.text_height_m, d.text_height_m);
  try {
    ParseHsrConfig("rviz:\n  period_s: 0\n", "hsr.yaml");
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("key 'rviz.period_s'"), std::string::npos) << e.what();
  }
  try {
    ParseHsrConfig("rviz:\n  belief_topic: \"a b\"\n", "hsr.yaml");
    FAIL() << "no error";
  } catch (const core::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("rviz.belief_topic"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace coco::ros1_bridge
