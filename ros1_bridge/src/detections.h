// Detections -> the observation of a detect: DetectionArrays queued while a dwell window is
// open, each resolved into the map frame through tf at its stamp, and those stamped inside the
// window collected.
#pragma once

#include <ros/time.h>
#include <tf2_ros/buffer.h>

#include <deque>
#include <vector>

#include "coco/core/robot.h"
#include "coco/ros1_bridge/hsr_config.h"
#include "coco_ros_msgs/DetectionArray.h"

namespace coco::ros1_bridge {

/// A detect's dwell window in ROS time and what it collected.
struct DetectionWindow {
  ros::Time start, end;
  std::vector<core::Detection> collected;
};

class DetectionQueue {
 public:
  /// `cfg` must outlive this (frames.map, perception.*).
  explicit DetectionQueue(const HsrConfig* cfg) : cfg_(cfg) {}

  /// Queues an array (the subscriber calls this only while a window is open). Its stamp is
  /// the header's, or the receive time if the publisher left it 0.
  void Push(const coco_ros_msgs::DetectionArray::ConstPtr& msg);
  void Clear() { pending_.clear(); }
  /// Converts the queued arrays in arrival order, each once tf can resolve every frame at its
  /// stamp (after perception.tf_wait_s: the latest transform if tf_fallback_latest, else the
  /// array is dropped); stops at the first that must still wait. Those stamped inside
  /// `window` join window->collected; with no window they are dropped.
  void Process(const tf2_ros::Buffer& tf, DetectionWindow* window);
  /// Whether an array stamped at or before `end` is still queued (waiting for tf).
  bool Waiting(const ros::Time& end) const;

 private:
  struct Pending {
    coco_ros_msgs::DetectionArray::ConstPtr msg;
    double received_s;  // monotonic
    ros::Time stamp;    // header stamp, or the receive time if the publisher left it 0
  };
  const HsrConfig* cfg_;
  std::deque<Pending> pending_;
  bool warned_latest_tf_ = false;
};

}  // namespace coco::ros1_bridge
