#include "coco/ros1_bridge/boxes.h"

#include <sensor_msgs/image_encodings.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

namespace coco::ros1_bridge {
namespace {

std::string Fmt(const char* fmt, double a) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), fmt, a);
  return buf;
}

std::string Stamp(const ros::Time& t) { return Fmt("%.3f", t.toSec()); }

std::string Range(const PixelBox& b) {
  return std::to_string(b.xmin) + ".." + std::to_string(b.xmax) + " x " + std::to_string(b.ymin) +
         ".." + std::to_string(b.ymax);
}

std::string Size(uint32_t w, uint32_t h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

// ---- camera and depth ------------------------------------------------------------------

Intrinsics IntrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info) {
  Intrinsics k;
  k.fx = info.K[0];
  k.fy = info.K[4];
  k.cx = info.K[2];
  k.cy = info.K[5];
  k.width = info.width;
  k.height = info.height;
  if (k.width == 0 || k.height == 0) {
    throw std::invalid_argument("camera_info has size " + Size(k.width, k.height));
  }
  const bool finite =
      std::isfinite(k.fx) && std::isfinite(k.fy) && std::isfinite(k.cx) && std::isfinite(k.cy);
  if (!finite || k.fx <= 0.0 || k.fy <= 0.0) {
    throw std::invalid_argument("camera_info K has fx=" + Fmt("%g", k.fx) +
                                " fy=" + Fmt("%g", k.fy) + " (uncalibrated camera?)");
  }
  return k;
}

DepthFrame MakeDepthFrame(const sensor_msgs::ImageConstPtr& depth,
                          const sensor_msgs::CameraInfo& info) {
  namespace enc = sensor_msgs::image_encodings;
  const sensor_msgs::Image& im = *depth;
  size_t bytes = 0;
  if (im.encoding == enc::TYPE_16UC1 || im.encoding == enc::MONO16) {
    bytes = 2;
  } else if (im.encoding == enc::TYPE_32FC1) {
    bytes = 4;
  } else {
    throw std::invalid_argument("depth image encoding '" + im.encoding +
                                "' not supported (16UC1 or mono16 in mm, 32FC1 in m)");
  }
  if (im.is_bigendian) throw std::invalid_argument("big-endian depth images are not supported");
  if (im.width == 0 || im.height == 0) {
    throw std::invalid_argument("depth image has size " + Size(im.width, im.height));
  }
  if (im.step < im.width * bytes || im.data.size() < static_cast<size_t>(im.step) * im.height) {
    throw std::invalid_argument("depth image " + Size(im.width, im.height) + " has step " +
                                std::to_string(im.step) + " and " + std::to_string(im.data.size()) +
                                " bytes of data");
  }
  if (info.width != im.width || info.height != im.height) {
    throw std::invalid_argument("depth image is " + Size(im.width, im.height) +
                                " but its camera_info is " + Size(info.width, info.height));
  }
  if (im.header.frame_id.empty()) throw std::invalid_argument("depth image has no frame_id");
  DepthFrame f;
  f.k = IntrinsicsFromCameraInfo(info);
  f.stamp = im.header.stamp;
  f.frame_id = im.header.frame_id;
  try {
    f.image = cv_bridge::toCvShare(depth);
  } catch (const cv_bridge::Exception& e) {
    throw std::invalid_argument(std::string("depth image: ") + e.what());
  }
  return f;
}

Clip ClipToImage(PixelBox* b, uint32_t width, uint32_t height) {
  const int64_t w = width, h = height;
  if (b->xmin > b->xmax || b->ymin > b->ymax || b->xmax < 0 || b->ymax < 0 || b->xmin >= w ||
      b->ymin >= h) {
    return Clip::kOutside;
  }
  const PixelBox in = *b;
  b->xmin = std::max<int64_t>(b->xmin, 0);
  b->ymin = std::max<int64_t>(b->ymin, 0);
  b->xmax = std::min<int64_t>(b->xmax, w - 1);
  b->ymax = std::min<int64_t>(b->ymax, h - 1);
  const bool same =
      in.xmin == b->xmin && in.ymin == b->ymin && in.xmax == b->xmax && in.ymax == b->ymax;
  return same ? Clip::kInside : Clip::kClipped;
}

PixelBox CentralRegion(const PixelBox& b, double fraction) {
  const double uc = b.CenterU(), vc = b.CenterV();
  const double hu = 0.5 * fraction * static_cast<double>(b.xmax - b.xmin);
  const double hv = 0.5 * fraction * static_cast<double>(b.ymax - b.ymin);
  PixelBox r;
  r.xmin = static_cast<int64_t>(std::ceil(uc - hu));
  r.xmax = static_cast<int64_t>(std::floor(uc + hu));
  r.ymin = static_cast<int64_t>(std::ceil(vc - hv));
  r.ymax = static_cast<int64_t>(std::floor(vc + hv));
  // A box one pixel wide with its centre between two pixels: keep the lower one.
  if (r.xmax < r.xmin) r.xmax = r.xmin = static_cast<int64_t>(std::floor(uc));
  if (r.ymax < r.ymin) r.ymax = r.ymin = static_cast<int64_t>(std::floor(vc));
  return r;
}

DepthSample MedianDepth(const cv::Mat& depth, const PixelBox& region, double min_m, double max_m) {
  DepthSample s;
  if (depth.type() != CV_16UC1 && depth.type() != CV_32FC1) {
    throw std::invalid_argument("MedianDepth: image type must be CV_16UC1 or CV_32FC1");
  }
  if (region.xmin < 0 || region.ymin < 0 || region.xmax >= depth.cols ||
      region.ymax >= depth.rows || region.xmin > region.xmax || region.ymin > region.ymax) {
    throw std::invalid_argument("MedianDepth: region " + Range(region) + " not inside the " +
                                Size(depth.cols, depth.rows) + " image");
  }
  s.total = region.Pixels();
  std::vector<double> z;
  z.reserve(static_cast<size_t>(s.total));
  const bool mm = depth.type() == CV_16UC1;
  for (int64_t v = region.ymin; v <= region.ymax; ++v) {
    for (int64_t u = region.xmin; u <= region.xmax; ++u) {
      const double d = mm ? 0.001 * depth.at<uint16_t>(static_cast<int>(v), static_cast<int>(u))
                          : depth.at<float>(static_cast<int>(v), static_cast<int>(u));
      if (std::isfinite(d) && d > 0.0 && d >= min_m && d <= max_m) z.push_back(d);
    }
  }
  s.valid = static_cast<int64_t>(z.size());
  if (z.empty()) return s;
  const size_t mid = z.size() / 2;
  std::nth_element(z.begin(), z.begin() + mid, z.end());
  s.depth_m = z[mid];
  if (z.size() % 2 == 0) {
    s.depth_m = 0.5 * (s.depth_m + *std::max_element(z.begin(), z.begin() + mid));
  }
  return s;
}

Eigen::Vector3d BackProject(const Intrinsics& k, double u, double v, double z_m) {
  return {(u - k.cx) * z_m / k.fx, (v - k.cy) * z_m / k.fy, z_m};
}

// ---- boxes -> detections ---------------------------------------------------------------

const char* ToString(BoxDrop d) {
  switch (d) {
    case BoxDrop::kNone:
      return "none";
    case BoxDrop::kUnknownClass:
      return "unknown_class";
    case BoxDrop::kBadProbability:
      return "bad_probability";
    case BoxDrop::kOutsideImage:
      return "outside_image";
    case BoxDrop::kNoDepth:
      return "no_depth";
  }
  return "?";
}

std::string BoxResult::Describe(const BoxesConfig& cfg) const {
  const std::string name = "box '" + detector_class + "' (" + Range(box) + ")";
  switch (drop) {
    case BoxDrop::kUnknownClass:
      return name + ": class not in boxes.classes";
    case BoxDrop::kBadProbability:
      return name + ": probability " + Fmt("%g", confidence) + " not in [0,1]";
    case BoxDrop::kOutsideImage:
      return name + ": outside the image";
    case BoxDrop::kNoDepth:
      return name + ": " + std::to_string(depth.valid) + " of " + std::to_string(depth.total) +
             " central pixels have depth in [" + Fmt("%.2f", cfg.min_depth_m) + ", " +
             Fmt("%.2f", cfg.max_depth_m) + "] m (need " +
             Fmt("%.0f", 100.0 * cfg.min_valid_fraction) + "%)";
    case BoxDrop::kNone:
      break;
  }
  return name + " -> " + cls + " at map (" + Fmt("%.3f", p_map.x()) + ", " +
         Fmt("%.3f", p_map.y()) + ", " + Fmt("%.3f", p_map.z()) + "), depth " +
         Fmt("%.3f", depth.depth_m) + " m from " + std::to_string(depth.valid) + " of " +
         std::to_string(depth.total) + " pixels" + (clipped ? ", clipped to the image" : "");
}

BoxResult ConvertBox(const darknet_ros_msgs::BoundingBox& b, const DepthFrame& frame,
                     const Eigen::Isometry3d& map_from_camera, const BoxesConfig& cfg) {
  BoxResult r;
  r.detector_class = b.Class;
  r.confidence = b.probability;
  r.box = {b.xmin, b.ymin, b.xmax, b.ymax};
  const auto it = cfg.classes.find(b.Class);
  if (it == cfg.classes.end()) {
    r.drop = BoxDrop::kUnknownClass;
    return r;
  }
  r.cls = it->second;
  if (!std::isfinite(b.probability) || b.probability < 0.0 || b.probability > 1.0) {
    r.drop = BoxDrop::kBadProbability;
    return r;
  }
  const Clip clip = ClipToImage(&r.box, frame.k.width, frame.k.height);
  if (clip == Clip::kOutside) {
    r.drop = BoxDrop::kOutsideImage;
    return r;
  }
  r.clipped = clip == Clip::kClipped;
  r.region = CentralRegion(r.box, cfg.center_fraction);
  r.depth = MedianDepth(frame.image->image, r.region, cfg.min_depth_m, cfg.max_depth_m);
  const double need = cfg.min_valid_fraction * static_cast<double>(r.depth.total);
  if (r.depth.valid == 0 || static_cast<double>(r.depth.valid) < need) {
    r.drop = BoxDrop::kNoDepth;
    return r;
  }
  r.p_camera = BackProject(frame.k, r.box.CenterU(), r.box.CenterV(), r.depth.depth_m);
  r.p_map = map_from_camera * r.p_camera;
  return r;
}

std::vector<BoxResult> ConvertBoxes(const darknet_ros_msgs::BoundingBoxes& boxes,
                                    const DepthFrame& frame,
                                    const Eigen::Isometry3d& map_from_camera,
                                    const BoxesConfig& cfg) {
  std::vector<BoxResult> out;
  out.reserve(boxes.bounding_boxes.size());
  for (const auto& b : boxes.bounding_boxes) {
    out.push_back(ConvertBox(b, frame, map_from_camera, cfg));
  }
  return out;
}

coco_ros_msgs::DetectionArray MakeDetectionArray(const ros::Time& stamp,
                                                 const std::string& map_frame,
                                                 const std::vector<BoxResult>& results) {
  coco_ros_msgs::DetectionArray a;
  a.header.stamp = stamp;
  a.header.frame_id = map_frame;
  for (const auto& r : results) {
    if (r.drop != BoxDrop::kNone) continue;
    coco_ros_msgs::Detection d;
    d.class_label = r.cls;
    d.confidence = static_cast<float>(r.confidence);
    d.pose.header = a.header;
    d.pose.pose.position.x = r.p_map.x();
    d.pose.pose.position.y = r.p_map.y();
    d.pose.pose.position.z = r.p_map.z();
    d.pose.pose.orientation.w = 1.0;
    a.detections.push_back(d);
  }
  return a;
}

// ---- pairing boxes with depth frames ---------------------------------------------------

ros::Time BoxesStamp(const darknet_ros_msgs::BoundingBoxes& b) {
  return b.image_header.stamp.isZero() ? b.header.stamp : b.image_header.stamp;
}

BoxesSync::BoxesSync(double slop_s, double keep_s, double wait_s)
    : slop_s_(slop_s), keep_s_(keep_s), wait_s_(wait_s) {}

bool BoxesSync::AddFrame(FramePtr frame) {
  if (!frames_.empty() && frame->stamp <= frames_.back()->stamp) return false;
  frames_.push_back(std::move(frame));
  const ros::Time newest = frames_.back()->stamp;
  while ((newest - frames_.front()->stamp).toSec() > keep_s_) frames_.pop_front();
  return true;
}

void BoxesSync::AddBoxes(BoxesPtr boxes, double now_s) {
  waiting_.push_back({std::move(boxes), now_s});
}

void BoxesSync::Poll(double now_s, std::vector<Pair>* pairs, std::vector<Drop>* drops) {
  std::deque<Waiting> still;
  for (auto& w : waiting_) {
    const ros::Time t = BoxesStamp(*w.boxes);
    FramePtr best;
    double best_dt = 0.0;
    for (const auto& f : frames_) {
      const double dt = std::fabs((f->stamp - t).toSec());
      if (!best || dt < best_dt) {
        best = f;
        best_dt = dt;
      }
    }
    const bool expired = now_s - w.since_s >= wait_s_;
    const bool within = best && best_dt <= slop_s_;
    // A frame closer than `best` can still come while no buffered frame is at or after t.
    const bool may_improve = frames_.empty() || frames_.back()->stamp < t;
    if (within && (!may_improve || expired)) {
      pairs->push_back({w.boxes, best});
    } else if (!within && !frames_.empty() && (frames_.back()->stamp - t).toSec() > slop_s_) {
      // Frames after t + slop exist: the one for these boxes was never received or is gone.
      if ((frames_.front()->stamp - t).toSec() > slop_s_) {
        drops->push_back({w.boxes, "boxes at " + Stamp(t) +
                                       " are older than every buffered depth frame (oldest " +
                                       Stamp(frames_.front()->stamp) + ", boxes.frame_buffer_s " +
                                       Fmt("%.2f", keep_s_) + " s)"});
      } else {
        drops->push_back({w.boxes, "no depth frame within " + Fmt("%.3f", slop_s_) +
                                       " s of boxes at " + Stamp(t) + " (nearest " +
                                       Stamp(best->stamp) + ")"});
      }
    } else if (expired) {
      drops->push_back(
          {w.boxes, "no depth frame within " + Fmt("%.3f", slop_s_) + " s of boxes at " + Stamp(t) +
                        " after waiting " + Fmt("%.2f", wait_s_) + " s (" +
                        (frames_.empty() ? std::string("no depth frame yet")
                                         : "newest depth frame " + Stamp(frames_.back()->stamp)) +
                        ")"});
    } else {
      still.push_back(std::move(w));
    }
  }
  waiting_ = std::move(still);
}

// ---- logging and counts ----------------------------------------------------------------

bool LogThrottle::Allow(const std::string& key, double now_s, uint64_t* suppressed) {
  auto [it, first] = entries_.try_emplace(key);
  Entry& e = it->second;
  if (first || now_s - e.last_s >= period_s_) {
    *suppressed = e.held;
    e.held = 0;
    e.last_s = now_s;
    return true;
  }
  ++e.held;
  return false;
}

void BoxesStats::Count(const std::vector<BoxResult>& results) {
  for (const auto& r : results) {
    if (r.drop == BoxDrop::kNone) {
      ++detections;
    } else if (r.drop == BoxDrop::kUnknownClass) {
      ++unknown_classes[r.detector_class];
    } else {
      ++dropped[ToString(r.drop)];
    }
  }
}

std::string BoxesStats::Summary() const {
  std::string s = std::to_string(depth_frames) + " depth frames, " + std::to_string(box_sets) +
                  " box sets -> " + std::to_string(arrays) + " arrays (" +
                  std::to_string(detections) + " detections, " + std::to_string(empty_from_count) +
                  " empty from ObjectCount); dropped:";
  if (dropped.empty()) s += " none";
  for (const auto& [why, n] : dropped) s += " " + why + "=" + std::to_string(n);
  s += "; unknown classes:";
  if (unknown_classes.empty()) s += " none";
  bool first = true;
  for (const auto& [cls, n] : unknown_classes) {
    s += (first ? " " : ", ") + cls + "=" + std::to_string(n);
    first = false;
  }
  return s;
}

std::vector<std::string> RecordTopics(const HsrConfig& cfg, bool with_images) {
  std::set<std::string> t = {"/tf",
                             "/tf_static",
                             cfg.frames.pose_topic,
                             cfg.frames.joint_states_topic,
                             cfg.head.topic,
                             cfg.arm.topic,
                             cfg.gripper.topic,
                             cfg.perception.topic,
                             cfg.boxes.boxes_topic};
  for (const char* s : {"goal", "cancel", "status", "feedback", "result"}) {
    t.insert(cfg.navigation.action + "/" + s);
  }
  if (!cfg.boxes.object_count_topic.empty()) t.insert(cfg.boxes.object_count_topic);
  if (with_images) {
    t.insert(cfg.boxes.depth_topic);
    t.insert(cfg.boxes.camera_info_topic);
  }
  return {t.begin(), t.end()};
}

}  // namespace coco::ros1_bridge
