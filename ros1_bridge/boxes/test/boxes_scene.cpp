// coco_boxes_scene: test tool for coco_boxes_to_detections. Publishes a synthetic RGB-D scene
// the way the HSR and darknet_ros do, and checks the DetectionArrays that come back.
//
//   coco_boxes_scene --case good [--hsr-config config/hsr.yaml] [--frames 8] [--rate-hz 10]
//
// The scene (all numbers in the map frame, metres): a camera optical frame at (1.20, 0.80,
// 1.25) with yaw 0.45, pitch 0.40 down and roll 0.08 rad (tf map -> head_rgbd_sensor_rgb_frame,
// static); a table top z = 0.72 over x in [1.8, 2.8], y in [1.0, 2.0]; an object, a 0.10 m
// cube whose front face is centred on the known point P = (2.30, 1.50, 0.85) and faces the
// camera. The depth image (640x480, fx 537.5, fy 536.0, cx 320.7, cy 238.2) is ray-cast
// against them, with 2 mm Gaussian noise and 1 % missing pixels (seeded). The box of class
// "apple" is the face's projection grown by 3 px (detectors are loose). Boxes are published 30
// ms after the depth image, with image_header.stamp = the depth stamp + 4 ms (RGB and depth are
// not captured together) and header.stamp = the publish time, as darknet_ros does.
//
// Cases (each prints one line per array and a summary, exit 0 if as expected):
//   good, good_float   16UC1 [mm] / 32FC1 [m] depth: every frame gives one apple within 2 cm
//                      of P (the 3-D error is printed)
//   no_depth           the object has no depth readings (0 mm): arrays with no detection
//   nan_depth          32FC1 with NaN on the object: arrays with no detection
//   outside            + a box right of the image (dropped) and one past the bottom-left corner
//                      (clipped, kept as "cup"): apple within 2 cm and a cup
//   unknown_class      + a "sports ball" box: only the apple
//   bad_probability    the apple's probability is NaN: arrays with no detection
//   size_mismatch      camera_info 320x240 for a 640x480 image: no array
//   encoding           depth encoding rgb8: no array
//   no_tf              depth frame "camera_nowhere" (no tf): no array
//   stale_tf           depth frame "stale_camera", on /tf only 3 s before the images: no array
//   empty              BoundingBoxes without boxes: empty arrays; ObjectCount 0: one empty array
//                      stamped with the count's stamp
//
//   coco_boxes_scene --listen-s 60 --quiet-s 2 --min-arrays 6
// publishes nothing and checks the arrays that arrive (e.g. from a replayed bag of "good"): at
// least --min-arrays, each with one apple within 2 cm of P. It listens until it has
// --min-arrays and none came for --quiet-s, or for --listen-s at most.
#include <CLI/CLI.hpp>

#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include "coco/core/cli.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "coco/ros1_bridge/hsr_config.h"
#include "coco_ros_msgs/DetectionArray.h"
#include "darknet_ros_msgs/BoundingBoxes.h"
#include "darknet_ros_msgs/ObjectCount.h"

namespace {

constexpr int kW = 640, kH = 480;
constexpr double kFx = 537.5, kFy = 536.0, kCx = 320.7, kCy = 238.2;
const Eigen::Vector3d kCamera(1.20, 0.80, 1.25);
const Eigen::Vector3d kP(2.30, 1.50, 0.85);  // the known point: the object's front face centre
constexpr double kSide = 0.10;
constexpr double kTableZ = 0.72;
const char* kCameraFrame = "head_rgbd_sensor_rgb_frame";

// map <- optical: body yaw/pitch(down)/roll, then REP-103 optical axes (x right, y down, z fwd).
Eigen::Isometry3d MapFromOptical() {
  const Eigen::Matrix3d body = (Eigen::AngleAxisd(0.45, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.40, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(0.08, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  Eigen::Matrix3d body_from_optical;
  body_from_optical.col(0) = Eigen::Vector3d(0, -1, 0);
  body_from_optical.col(1) = Eigen::Vector3d(0, 0, -1);
  body_from_optical.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = body * body_from_optical;
  t.translation() = kCamera;
  return t;
}

// The object: a cube behind its front face, the face centred on kP and facing the camera.
struct Cube {
  Eigen::Vector3d n, a, b, center;  // n: face normal towards the camera; a, b: in the face
  Cube() {
    n = (kCamera - kP).normalized();
    a = n.cross(Eigen::Vector3d::UnitZ()).normalized();
    b = n.cross(a);
    center = kP - 0.5 * kSide * n;
  }
  std::vector<Eigen::Vector3d> FaceCorners() const {
    std::vector<Eigen::Vector3d> c;
    for (double s : {-0.5, 0.5}) {
      for (double t : {-0.5, 0.5}) c.push_back(kP + s * kSide * a + t * kSide * b);
    }
    return c;
  }
  // Ray o + t d: smallest t > 0 inside the cube (slabs along a, b, n), or +inf.
  double Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d* axis : {&a, &b, &n}) {
      const double oo = axis->dot(o - center), dd = axis->dot(d);
      if (std::fabs(dd) < 1e-12) {
        if (std::fabs(oo) > 0.5 * kSide) return std::numeric_limits<double>::infinity();
        continue;
      }
      double ta = (-0.5 * kSide - oo) / dd, tb = (0.5 * kSide - oo) / dd;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1) return std::numeric_limits<double>::infinity();
    }
    return t0 > 0.0 ? t0 : std::numeric_limits<double>::infinity();
  }
};

// z-depth [m] per pixel (0 = no return), rays in the map frame. With z_optical = 1 per unit
// of t, t is the z-depth.
std::vector<double> RenderDepth(const Eigen::Isometry3d& map_from_opt, const Cube& cube) {
  std::vector<double> z(static_cast<size_t>(kW) * kH, 0.0);
  const Eigen::Vector3d o = map_from_opt.translation();
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const Eigen::Vector3d d =
          map_from_opt.linear() * Eigen::Vector3d((u - kCx) / kFx, (v - kCy) / kFy, 1.0);
      double t = cube.Hit(o, d);
      if (d.z() < 0) {
        const double tt = (kTableZ - o.z()) / d.z();
        const Eigen::Vector3d p = o + tt * d;
        if (tt > 0 && p.x() >= 1.8 && p.x() <= 2.8 && p.y() >= 1.0 && p.y() <= 2.0) {
          t = std::min(t, tt);
        }
        const double tf = -o.z() / d.z();  // the floor
        t = std::min(t, tf);
      }
      if (std::isfinite(t)) z[static_cast<size_t>(v) * kW + u] = t;
    }
  }
  return z;
}

darknet_ros_msgs::BoundingBox FaceBox(const Eigen::Isometry3d& map_from_opt, const Cube& cube) {
  double u0 = 1e9, u1 = -1e9, v0 = 1e9, v1 = -1e9;
  for (const auto& c : cube.FaceCorners()) {
    const Eigen::Vector3d p = map_from_opt.inverse() * c;
    const double u = kFx * p.x() / p.z() + kCx, v = kFy * p.y() / p.z() + kCy;
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
  darknet_ros_msgs::BoundingBox b;
  b.Class = "apple";
  b.probability = 0.87;
  b.id = 47;  // COCO "apple"
  b.xmin = static_cast<int64_t>(std::floor(u0)) - 3;
  b.xmax = static_cast<int64_t>(std::ceil(u1)) + 3;
  b.ymin = static_cast<int64_t>(std::floor(v0)) - 3;
  b.ymax = static_cast<int64_t>(std::ceil(v1)) + 3;
  return b;
}

struct Case {
  std::string name;
  bool float_depth = false;
  bool expect_arrays = true;
  size_t expect_detections = 1;  // per array
  bool check_apple = true;
};

geometry_msgs::TransformStamped ToMsg(const Eigen::Isometry3d& t, const std::string& parent,
                                      const std::string& child, const ros::Time& stamp) {
  geometry_msgs::TransformStamped m;
  m.header.stamp = stamp;
  m.header.frame_id = parent;
  m.child_frame_id = child;
  m.transform.translation.x = t.translation().x();
  m.transform.translation.y = t.translation().y();
  m.transform.translation.z = t.translation().z();
  const Eigen::Quaterniond q(t.linear());
  m.transform.rotation.x = q.x();
  m.transform.rotation.y = q.y();
  m.transform.rotation.z = q.z();
  m.transform.rotation.w = q.w();
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "coco_boxes_scene", ros::init_options::AnonymousName);
  CLI::App app{"coco_boxes_scene: synthetic RGB-D scene + check for coco_boxes_to_detections"};
  std::string case_name = "good", hsr_path = "config/hsr.yaml";
  int frames = 8;
  double rate_hz = 10.0, connect_timeout_s = 15.0, listen_s = 0.0, quiet_s = 0.0;
  int min_arrays = 1;
  app.add_option("--case", case_name,
                 "good, good_float, no_depth, nan_depth, outside, "
                 "unknown_class, bad_probability, size_mismatch, encoding, "
                 "no_tf, stale_tf, empty");
  app.add_option("--hsr-config", hsr_path, "topic names (boxes and perception sections)");
  app.add_option("--frames", frames, "depth frames to publish")->check(coco::core::AtLeast(1));
  app.add_option("--rate-hz", rate_hz, "frame rate")->check(coco::core::Above(0));
  app.add_option("--connect-timeout", connect_timeout_s, "wait this long for the node [s]");
  app.add_option("--listen-s", listen_s, "only listen this long and check the arrays (replay)");
  app.add_option("--min-arrays", min_arrays, "--listen-s: arrays needed");
  app.add_option("--quiet-s", quiet_s,
                 "--listen-s: stop early once --min-arrays arrived and none came for this long "
                 "(0: listen the whole --listen-s)");
  COCO_CLI_PARSE(app, argc, argv);

  const std::map<std::string, Case> cases = {
      {"good", {"good", false, true, 1, true}},
      {"good_float", {"good_float", true, true, 1, true}},
      {"no_depth", {"no_depth", false, true, 0, false}},
      {"nan_depth", {"nan_depth", true, true, 0, false}},
      {"outside", {"outside", false, true, 2, true}},
      {"unknown_class", {"unknown_class", false, true, 1, true}},
      {"bad_probability", {"bad_probability", false, true, 0, false}},
      {"size_mismatch", {"size_mismatch", false, false, 0, false}},
      {"encoding", {"encoding", false, false, 0, false}},
      {"no_tf", {"no_tf", false, false, 0, false}},
      {"stale_tf", {"stale_tf", false, false, 0, false}},
      {"empty", {"empty", false, true, 0, false}},
  };
  const bool listen = listen_s > 0.0;
  if (listen) case_name = "good";
  const auto it = cases.find(case_name);
  if (it == cases.end()) {
    std::cerr << "coco_boxes_scene: unknown case '" << case_name << "'\n";
    return 2;
  }
  const Case& c = it->second;
  const coco::ros1_bridge::HsrConfig cfg = coco::ros1_bridge::LoadHsrConfig(hsr_path);
  if (!ros::master::check()) {
    std::cerr << "coco_boxes_scene: no ROS master at " << ros::master::getURI() << "\n";
    return 2;
  }

  ros::NodeHandle nh;
  auto depth_pub = nh.advertise<sensor_msgs::Image>(cfg.boxes.depth_topic, 5);
  auto info_pub = nh.advertise<sensor_msgs::CameraInfo>(cfg.boxes.camera_info_topic, 5);
  auto boxes_pub = nh.advertise<darknet_ros_msgs::BoundingBoxes>(cfg.boxes.boxes_topic, 5);
  ros::Publisher count_pub;
  if (!cfg.boxes.object_count_topic.empty()) {
    count_pub = nh.advertise<darknet_ros_msgs::ObjectCount>(cfg.boxes.object_count_topic, 5);
  }
  std::map<ros::Time, coco_ros_msgs::DetectionArray> got;
  auto sub = nh.subscribe<coco_ros_msgs::DetectionArray>(
      cfg.perception.topic, 50,
      boost::function<void(const coco_ros_msgs::DetectionArray::ConstPtr&)>(
          [&got](const coco_ros_msgs::DetectionArray::ConstPtr& m) { got[m->header.stamp] = *m; }));
  tf2_ros::StaticTransformBroadcaster static_tf;
  // /tf written directly (not through tf2_ros::TransformBroadcaster) so that the stale case can
  // wait for the node's tf listener: a transform sent before it connects is lost, and the lookup
  // then fails as "frame does not exist" instead of the extrapolation the case is about.
  auto tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 10);
  const Eigen::Isometry3d map_from_opt = MapFromOptical();
  if (!listen) {
    static_tf.sendTransform(ToMsg(map_from_opt, cfg.frames.map, kCameraFrame, ros::Time::now()));
  }

  // Wait for coco_boxes_to_detections on every topic (messages before that would be lost).
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(connect_timeout_s);
  auto connected = [&] {
    if (listen) return sub.getNumPublishers() > 0;
    return depth_pub.getNumSubscribers() > 0 && info_pub.getNumSubscribers() > 0 &&
           boxes_pub.getNumSubscribers() > 0 && sub.getNumPublishers() > 0 &&
           (!count_pub || count_pub.getNumSubscribers() > 0);
  };
  while (ros::ok() && !connected()) {
    if (ros::WallTime::now() > deadline) {
      std::cerr << "coco_boxes_scene: coco_boxes_to_detections did not connect within "
                << connect_timeout_s << " s\n";
      return 1;
    }
    ros::spinOnce();
    ros::WallDuration(0.05).sleep();
  }

  const Cube cube;
  const std::vector<double> z = RenderDepth(map_from_opt, cube);
  const darknet_ros_msgs::BoundingBox apple = FaceBox(map_from_opt, cube);
  std::mt19937 rng(17);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::uniform_real_distribution<double> drop01(0.0, 1.0);
  std::printf("scene: known point P = (%.3f, %.3f, %.3f) map; apple box %ld..%ld x %ld..%ld\n",
              kP.x(), kP.y(), kP.z(), static_cast<long>(apple.xmin), static_cast<long>(apple.xmax),
              static_cast<long>(apple.ymin), static_cast<long>(apple.ymax));

  std::string frame_id = kCameraFrame;
  if (c.name == "no_tf") frame_id = "camera_nowhere";
  if (c.name == "stale_tf") {
    frame_id = "stale_camera";
    // Once, 3 s in the past, and never again: lookups at the image stamps would extrapolate.
    while (ros::ok() && tf_pub.getNumSubscribers() == 0) {
      if (ros::WallTime::now() > deadline) {
        std::cerr << "coco_boxes_scene: nobody subscribed to /tf within " << connect_timeout_s
                  << " s\n";
        return 1;
      }
      ros::WallDuration(0.05).sleep();
    }
    tf2_msgs::TFMessage tf;
    tf.transforms.push_back(
        ToMsg(map_from_opt, cfg.frames.map, frame_id, ros::Time::now() - ros::Duration(3.0)));
    tf_pub.publish(tf);
    ros::WallDuration(0.3).sleep();
  }

  std::vector<ros::Time> stamps;
  ros::Time count_stamp;
  if (listen) {
    std::printf("listening %.1f s on %s\n", listen_s, cfg.perception.topic.c_str());
    std::fflush(stdout);
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(listen_s);
    size_t seen = 0;
    ros::WallTime last_new = ros::WallTime::now();
    while (ros::ok() && ros::WallTime::now() < until) {
      ros::spinOnce();
      if (got.size() != seen) {
        seen = got.size();
        last_new = ros::WallTime::now();
      }
      if (quiet_s > 0.0 && static_cast<int>(seen) >= min_arrays &&
          (ros::WallTime::now() - last_new).toSec() >= quiet_s) {
        break;
      }
      ros::WallDuration(0.02).sleep();
    }
    for (const auto& [stamp, array] : got) stamps.push_back(stamp);
    frames = static_cast<int>(stamps.size());
  }
  // One depth frame, its camera_info and (after the detector's latency) its boxes, as case cc
  // with the camera frame fid; i: the frame's index (-1: a warm-up frame).
  auto publish_frame = [&](const Case& cc, const std::string& fid, const ros::Time& stamp, int i) {
    sensor_msgs::CameraInfo info;
    info.header.stamp = stamp;
    info.header.frame_id = fid;
    info.width = kW;
    info.height = kH;
    info.distortion_model = "plumb_bob";
    info.D = {0, 0, 0, 0, 0};
    info.K = {kFx, 0, kCx, 0, kFy, kCy, 0, 0, 1};
    info.R = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    info.P = {kFx, 0, kCx, 0, 0, kFy, kCy, 0, 0, 0, 1, 0};
    if (cc.name == "size_mismatch") {
      info.width = kW / 2;
      info.height = kH / 2;
    }
    sensor_msgs::Image im;
    im.header = info.header;
    im.width = kW;
    im.height = kH;
    const bool fl = cc.float_depth;
    im.encoding = fl ? "32FC1" : "16UC1";
    if (cc.name == "encoding") im.encoding = "rgb8";
    const size_t bytes = fl ? 4 : (cc.name == "encoding" ? 3 : 2);
    im.step = static_cast<uint32_t>(kW * bytes);
    im.data.assign(static_cast<size_t>(im.step) * kH, 0);
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u) {
        double d = z[static_cast<size_t>(v) * kW + u];
        const bool on_object = u >= apple.xmin + 3 && u <= apple.xmax - 3 && v >= apple.ymin + 3 &&
                               v <= apple.ymax - 3 &&
                               std::fabs(d - (map_from_opt.inverse() * kP).z()) < 0.2;
        if (d > 0) d += noise(rng);
        if (drop01(rng) < 0.01) d = 0.0;
        if (on_object && (cc.name == "no_depth" || cc.name == "nan_depth")) {
          d = cc.name == "nan_depth" ? std::numeric_limits<double>::quiet_NaN() : 0.0;
        }
        uint8_t* px = &im.data[static_cast<size_t>(v) * im.step + u * bytes];
        if (fl) {
          const float f = static_cast<float>(d);
          std::memcpy(px, &f, 4);
        } else if (bytes == 2) {
          const long mm_l = std::clamp(std::lround(d * 1000.0), 0L, 65535L);
          const uint16_t mm = static_cast<uint16_t>(mm_l);
          px[0] = static_cast<uint8_t>(mm & 0xff);
          px[1] = static_cast<uint8_t>(mm >> 8);
        }
      }
    }
    info_pub.publish(info);
    depth_pub.publish(im);
    ros::WallDuration(0.03).sleep();  // the detector's latency

    darknet_ros_msgs::BoundingBoxes boxes;
    boxes.header.stamp = ros::Time::now();  // darknet_ros: publish time
    boxes.header.frame_id = "detection";
    boxes.image_header = im.header;
    boxes.image_header.frame_id = "head_rgbd_sensor_rgb_frame";
    boxes.image_header.stamp = stamp + ros::Duration(0.004);
    darknet_ros_msgs::BoundingBox b = apple;
    if (cc.name == "bad_probability") b.probability = std::numeric_limits<double>::quiet_NaN();
    if (cc.name != "empty") boxes.bounding_boxes.push_back(b);
    if (cc.name == "outside") {
      darknet_ros_msgs::BoundingBox right = apple;
      right.Class = "banana";
      right.xmin = kW + 10;
      right.xmax = kW + 60;
      darknet_ros_msgs::BoundingBox corner = apple;
      corner.Class = "cup";
      corner.xmin = -40;
      corner.ymin = kH - 50;
      corner.xmax = 60;
      corner.ymax = kH + 40;
      boxes.bounding_boxes.push_back(right);
      boxes.bounding_boxes.push_back(corner);
    }
    if (cc.name == "unknown_class") {
      darknet_ros_msgs::BoundingBox ball = apple;
      ball.Class = "sports ball";
      boxes.bounding_boxes.push_back(ball);
    }
    boxes_pub.publish(boxes);
    if (cc.name == "empty" && i == frames / 2 && count_pub) {
      darknet_ros_msgs::ObjectCount n;
      n.header.stamp = ros::Time::now();
      n.header.frame_id = "detection";
      n.count = 0;
      count_stamp = n.header.stamp;
      count_pub.publish(n);
    }
  };
  if (!listen) {
    // Warm up: good frames (at the frame rate) until the node answers one, so that its tf listener
    // holds the static transform and the counted frames measure the node, not the start-up race (on
    // a loaded machine 0.3 s was not always enough: two frames dropped as no_tf).
    const Case& good = cases.at("good");
    const ros::WallTime warm_deadline = ros::WallTime::now() + ros::WallDuration(connect_timeout_s);
    bool warm = false;
    while (ros::ok() && !warm && ros::WallTime::now() < warm_deadline) {
      const ros::Time stamp = ros::Time::now();
      publish_frame(good, kCameraFrame, stamp, -1);
      const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(1.0 / rate_hz);
      // An answer to any warm-up frame will do (the node's sync may answer one late).
      while (ros::ok() && !(warm = !got.empty()) && ros::WallTime::now() < until) {
        ros::spinOnce();
        ros::WallDuration(0.02).sleep();
      }
    }
    if (!warm) {
      std::cerr << "coco_boxes_scene: coco_boxes_to_detections answered no good frame within "
                << connect_timeout_s << " s\n";
      return 1;
    }
    got.clear();
  }
  for (int i = 0; i < frames && ros::ok() && !listen; ++i) {
    const ros::Time stamp = ros::Time::now();
    stamps.push_back(stamp);
    publish_frame(c, frame_id, stamp, i);
    ros::spinOnce();
    ros::WallDuration(std::max(0.0, 1.0 / rate_hz - 0.03)).sleep();
  }
  // Collect: the node answers within tf_wait_s + box_wait_s of the last frame.
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(listen ? 0.0 : 1.5);
  while (ros::ok() && ros::WallTime::now() < end) {
    ros::spinOnce();
    ros::WallDuration(0.02).sleep();
  }

  int arrays = 0, detections = 0, bad = 0, apples = 0;
  double max_err = 0.0, sum_err = 0.0;
  for (size_t i = 0; i < stamps.size(); ++i) {
    const auto g = got.find(stamps[i]);
    if (g == got.end()) {
      std::printf("frame %zu stamp=%.3f: no array\n", i, stamps[i].toSec());
      continue;
    }
    ++arrays;
    const auto& a = g->second;
    std::printf("frame %zu stamp=%.3f: array frame=%s with %zu detection(s)\n", i,
                stamps[i].toSec(), a.header.frame_id.c_str(), a.detections.size());
    if (a.header.frame_id != cfg.frames.map) ++bad;
    if (a.detections.size() != c.expect_detections) ++bad;
    for (const auto& d : a.detections) {
      ++detections;
      const auto& p = d.pose.pose.position;
      std::printf("  detection class=%s conf=%.2f frame=%s pos=%.4f,%.4f,%.4f",
                  d.class_label.c_str(), d.confidence, d.pose.header.frame_id.c_str(), p.x, p.y,
                  p.z);
      if (d.class_label == "apple") {
        const double err = (Eigen::Vector3d(p.x, p.y, p.z) - kP).norm();
        std::printf(" error_m=%.4f", err);
        max_err = std::max(max_err, err);
        sum_err += err;
        ++apples;
        if (err > 0.02 || std::fabs(d.confidence - 0.87f) > 1e-6) ++bad;
      }
      std::printf("\n");
    }
    if (c.check_apple && std::none_of(a.detections.begin(), a.detections.end(),
                                      [](const auto& d) { return d.class_label == "apple"; })) {
      ++bad;
    }
    if (c.name == "outside" && std::none_of(a.detections.begin(), a.detections.end(),
                                            [](const auto& d) { return d.class_label == "cup"; })) {
      ++bad;
    }
  }
  bool ok = bad == 0;
  // All frames answered (the first may be missed while the sync warms up), or none at all.
  if (c.expect_arrays && arrays < frames - 1) ok = false;
  if (!c.expect_arrays && arrays > 0) ok = false;
  if (listen && arrays < min_arrays) ok = false;
  if (c.name == "empty" && count_pub) {
    const bool have = got.count(count_stamp) && got[count_stamp].detections.empty();
    std::printf("ObjectCount 0 at %.3f -> %s\n", count_stamp.toSec(),
                have ? "empty array with its stamp" : "no array");
    if (!have) ok = false;
  }
  std::printf("case %s: %d frames, %d arrays, %d detections", listen ? "listen" : c.name.c_str(),
              frames, arrays, detections);
  if (apples > 0) {
    std::printf(", apple 3-D error max %.4f m mean %.4f m (tolerance 0.02 m)", max_err,
                sum_err / apples);
  }
  std::printf(": %s\n", ok ? "PASS" : "FAIL");
  return ok ? 0 : 1;
}
