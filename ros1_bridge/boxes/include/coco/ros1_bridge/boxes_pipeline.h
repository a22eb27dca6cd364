// What coco_boxes_to_detections does between its subscriptions and its publisher: pairs the
// detector's boxes with depth frames (BoxesSync), converts them (ConvertBoxes), counts
// (BoxesStats) and logs, throttled per reason (LogThrottle). No master and no tf listener:
// the transform comes from a function, and every call returns the arrays to publish.
#pragma once

#include <Eigen/Geometry>

#include <functional>
#include <string>
#include <vector>

#include "coco/ros1_bridge/boxes.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco_ros_msgs/DetectionArray.h"
#include "darknet_ros_msgs/BoundingBoxes.h"
#include "darknet_ros_msgs/ObjectCount.h"

namespace coco::ros1_bridge {

class BoxesPipeline {
 public:
  using Arrays = std::vector<coco_ros_msgs::DetectionArray>;
  /// map <- camera optical frame `frame_id` at `stamp`; throws (any std::exception, e.g.
  /// tf2::TransformException) if unknown. The boxes of that frame are then dropped ("no_tf").
  using LookupFn =
      std::function<Eigen::Isometry3d(const std::string& frame_id, const ros::Time& stamp)>;

  BoxesPipeline(HsrConfig cfg, LookupFn lookup);

  /// A depth image and its camera_info (synchronised). `now_s`: monotonic seconds.
  Arrays OnDepth(const sensor_msgs::ImageConstPtr& depth, const sensor_msgs::CameraInfo& info,
                 double now_s);
  Arrays OnBoxes(const darknet_ros_msgs::BoundingBoxesConstPtr& boxes, double now_s);
  /// A count of 0 is "nothing seen" at its stamp (darknet_ros sends no BoundingBoxes then):
  /// one empty array; `now` stands in for a zero stamp. Other counts give nothing.
  Arrays OnCount(const darknet_ros_msgs::ObjectCount& count, const ros::Time& now);
  /// Boxes whose frame has come, or whose wait is over (call it periodically).
  Arrays Drain(double now_s);

  const BoxesStats& stats() const { return stats_; }

 private:
  coco_ros_msgs::DetectionArray Convert(const BoxesSync::Pair& pair);
  /// Logs a warning at most once per boxes.log_throttle_s per `key`.
  void Warn(const std::string& key, const std::string& message, double now_s);

  HsrConfig cfg_;
  LookupFn lookup_;
  BoxesSync sync_;
  BoxesStats stats_;
  LogThrottle throttle_;
};

}  // namespace coco::ros1_bridge
