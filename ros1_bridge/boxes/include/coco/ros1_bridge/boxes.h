// The logic of coco_boxes_to_detections: 2-D detector boxes (darknet_ros_msgs/BoundingBoxes)
// plus the registered depth image and its camera_info -> coco_ros_msgs/DetectionArray in the
// map frame. No node handle, no master, no tf listener: everything here is tested with plain
// gtests (test/boxes_test.cpp). The node (src/boxes_node.*) only moves messages.
//
// Pixel coordinates follow sensor_msgs/CameraInfo: pixel (i, j) has its centre at u = i,
// v = j. A box covers the pixels xmin..xmax, ymin..ymax (both ends included); its centre is
// ((xmin + xmax) / 2, (ymin + ymax) / 2). Camera frames are REP-103 optical frames (x right,
// y down, z forward) and a depth image stores z, not the range along the ray.
#pragma once

#include <cv_bridge/cv_bridge.h>
#include <ros/time.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "coco/ros1_bridge/hsr_config.h"
#include "coco_ros_msgs/DetectionArray.h"
#include "darknet_ros_msgs/BoundingBoxes.h"

namespace coco::ros1_bridge {

// ---- camera and depth ------------------------------------------------------------------

/// Pinhole intrinsics of a rectified image: K[0], K[4], K[2], K[5] of its CameraInfo [px].
struct Intrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  uint32_t width = 0, height = 0;  ///< [px]
};

/// Throws std::invalid_argument naming the problem (zero size, fx/fy not > 0, not finite).
Intrinsics IntrinsicsFromCameraInfo(const sensor_msgs::CameraInfo& info);

/// One registered depth image with its intrinsics, ready to sample.
struct DepthFrame {
  ros::Time stamp;       ///< capture time (the image's header.stamp)
  std::string frame_id;  ///< the camera optical frame of the image
  Intrinsics k;
  cv_bridge::CvImageConstPtr image;  ///< CV_16UC1 [mm] or CV_32FC1 [m]; shares the message
};

/// Checks a depth image against its camera_info and wraps it (no copy). Throws
/// std::invalid_argument with a message naming the problem: an encoding other than 16UC1 /
/// mono16 (millimetres) or 32FC1 (metres), big-endian data, a buffer shorter than
/// step x height, image and camera_info sizes that differ, an unusable K, no frame_id.
DepthFrame MakeDepthFrame(const sensor_msgs::ImageConstPtr& depth,
                          const sensor_msgs::CameraInfo& info);

/// A box in pixels, both ends included (darknet_ros's xmin..xmax, ymin..ymax).
struct PixelBox {
  int64_t xmin = 0, ymin = 0, xmax = 0, ymax = 0;
  double CenterU() const { return 0.5 * static_cast<double>(xmin + xmax); }
  double CenterV() const { return 0.5 * static_cast<double>(ymin + ymax); }
  int64_t Pixels() const { return (xmax - xmin + 1) * (ymax - ymin + 1); }
};

enum class Clip { kInside, kClipped, kOutside };
/// Clips `b` to the image [0, width-1] x [0, height-1]. kOutside: no pixel of the box lies in
/// the image, or the box is inverted (xmin > xmax or ymin > ymax); `b` is then unchanged.
Clip ClipToImage(PixelBox* b, uint32_t width, uint32_t height);

/// The pixels of the central part of `b`: `fraction` of its extent per axis, around its centre,
/// i.e. u in [ceil(uc - f w / 2), floor(uc + f w / 2)] with w = xmax - xmin (likewise v). At
/// least the centre pixel. Example: 100..199 at 0.5 -> 125..174 (50 of the 100 columns).
PixelBox CentralRegion(const PixelBox& b, double fraction);

struct DepthSample {
  double depth_m = std::numeric_limits<double>::quiet_NaN();  ///< median; NaN if no valid pixel
  int64_t valid = 0;                                          ///< pixels with a valid reading
  int64_t total = 0;                                          ///< pixels in the region
};
/// Median of the valid depths in `region` (inside the image) of a CV_16UC1 [mm] or CV_32FC1 [m]
/// image, in metres. Valid: finite, not 0, within [min_m, max_m]. An even count gives the mean
/// of the two middle values.
DepthSample MedianDepth(const cv::Mat& depth, const PixelBox& region, double min_m, double max_m);

/// The optical-frame point at pixel (u, v) with depth z: ((u - cx) z / fx, (v - cy) z / fy, z).
Eigen::Vector3d BackProject(const Intrinsics& k, double u, double v, double z_m);

// ---- boxes -> detections ---------------------------------------------------------------

/// Why a box gave no detection.
enum class BoxDrop { kNone, kUnknownClass, kBadProbability, kOutsideImage, kNoDepth };
const char* ToString(BoxDrop d);  ///< "unknown_class", "bad_probability", ...

struct BoxResult {
  BoxDrop drop = BoxDrop::kNone;
  std::string detector_class;  ///< as the detector named it
  std::string cls;             ///< Housekeep class (classes table); "" if unknown
  double confidence = 0.0;     ///< the box's probability [0,1]
  PixelBox box;                ///< after clipping
  bool clipped = false;        ///< part of the box was outside the image
  PixelBox region;             ///< the central part the depth came from
  DepthSample depth;
  Eigen::Vector3d p_camera = Eigen::Vector3d::Zero();  ///< optical frame [m]
  Eigen::Vector3d p_map = Eigen::Vector3d::Zero();     ///< frames.map [m]
  /// One line for the log, e.g. "box 'apple' (100..199 x 50..149): 12 of 2500 central pixels
  /// have depth in [0.20, 6.00] m (need 10%)".
  std::string Describe(const BoxesConfig& cfg) const;
};

/// One box: class table, probability in [0,1], clip to the image, median depth of the central
/// part (cfg.center_fraction, at least cfg.min_valid_fraction of its pixels valid), back-project
/// the box centre, then map <- camera.
BoxResult ConvertBox(const darknet_ros_msgs::BoundingBox& b, const DepthFrame& frame,
                     const Eigen::Isometry3d& map_from_camera, const BoxesConfig& cfg);

/// Every box of one frame, in order.
std::vector<BoxResult> ConvertBoxes(const darknet_ros_msgs::BoundingBoxes& boxes,
                                    const DepthFrame& frame,
                                    const Eigen::Isometry3d& map_from_camera,
                                    const BoxesConfig& cfg);

/// The array published for one frame: stamp = the depth image's capture time, every pose in
/// `map_frame` with identity orientation, object_id "" (no tracking), confidence = the box's
/// probability. Dropped boxes are left out; the array is published even when empty.
coco_ros_msgs::DetectionArray MakeDetectionArray(const ros::Time& stamp,
                                                 const std::string& map_frame,
                                                 const std::vector<BoxResult>& results);

// ---- pairing boxes with depth frames ---------------------------------------------------

/// The stamp boxes are paired by: image_header.stamp (the capture time of the image the
/// detector saw). darknet_ros's header.stamp is its publish time; it is used only if
/// image_header.stamp is 0 (older darknet_ros versions).
ros::Time BoxesStamp(const darknet_ros_msgs::BoundingBoxes& b);

/// Pairs each BoundingBoxes with the buffered depth frame nearest its BoxesStamp, within
/// `slop_s`. Frames older than the newest frame minus `keep_s` are forgotten. Boxes whose
/// frame may still come (newer than every frame within slop) wait up to `wait_s` (monotonic
/// seconds of the caller's clock); after that, or when frames after them exist but none is
/// within slop, they are dropped with a reason.
class BoxesSync {
 public:
  using BoxesPtr = darknet_ros_msgs::BoundingBoxesConstPtr;
  using FramePtr = std::shared_ptr<const DepthFrame>;
  struct Pair {
    BoxesPtr boxes;
    FramePtr frame;
  };
  struct Drop {
    BoxesPtr boxes;
    std::string why;  ///< e.g. "no depth frame within 0.050 s of boxes at 12.300 (nearest 12.400)"
  };

  BoxesSync(double slop_s, double keep_s, double wait_s);
  /// Frames must come in stamp order; an older one than the newest is ignored (returns false).
  bool AddFrame(FramePtr frame);
  void AddBoxes(BoxesPtr boxes, double now_s);
  /// Moves every pairable and every expired box set out, in arrival order.
  void Poll(double now_s, std::vector<Pair>* pairs, std::vector<Drop>* drops);
  size_t frames() const { return frames_.size(); }
  size_t waiting() const { return waiting_.size(); }

 private:
  struct Waiting {
    BoxesPtr boxes;
    double since_s;
  };
  double slop_s_, keep_s_, wait_s_;
  std::deque<FramePtr> frames_;  // stamp order
  std::deque<Waiting> waiting_;
};

// ---- logging and counts ----------------------------------------------------------------

/// At most one message per key every `period_s`; counts what it held back.
class LogThrottle {
 public:
  explicit LogThrottle(double period_s) : period_s_(period_s) {}
  /// True if a message for `key` may be logged now; `*suppressed` = how many were held back
  /// since the last one that was.
  bool Allow(const std::string& key, double now_s, uint64_t* suppressed);

 private:
  struct Entry {
    double last_s = 0.0;
    uint64_t held = 0;
  };
  double period_s_;
  std::map<std::string, Entry> entries_;
};

/// Totals since the node started, printed every boxes.stats_period_s.
struct BoxesStats {
  uint64_t depth_frames = 0;                ///< depth + camera_info pairs accepted
  uint64_t box_sets = 0;                    ///< BoundingBoxes messages received
  uint64_t arrays = 0;                      ///< DetectionArrays published (also the empty ones)
  uint64_t detections = 0;                  ///< detections in them
  uint64_t empty_from_count = 0;            ///< empty arrays published for an ObjectCount of 0
  std::map<std::string, uint64_t> dropped;  ///< reason -> boxes, frames or box sets
  std::map<std::string, uint64_t> unknown_classes;  ///< detector class -> boxes dropped
  void Count(const std::vector<BoxResult>& results);
  /// "12 depth frames, 10 box sets -> 10 arrays (9 detections, 2 empty from ObjectCount);
  /// dropped: no_depth=1 no_tf=2; unknown classes: sports ball=3" (none: "unknown classes: none").
  std::string Summary() const;
};

/// Every ROS topic coco_ros1_bridge and coco_boxes_to_detections use under `cfg`, sorted, for
/// `rosbag record`: /tf, /tf_static, the pose and joint states, head/arm/gripper commands,
/// move_base's action topics, the perception topic and the detector's boxes and counts.
/// with_images adds the depth image and its camera_info (about 18 MB/s at 640x480, 30 Hz).
std::vector<std::string> RecordTopics(const HsrConfig& cfg, bool with_images);

}  // namespace coco::ros1_bridge
