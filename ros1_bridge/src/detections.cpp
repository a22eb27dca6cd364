#include "detections.h"

#include <spdlog/spdlog.h>

#include <string>

#include "coco/core/util.h"
#include "coco/ros1_bridge/ros_codec.h"

namespace coco::ros1_bridge {

void DetectionQueue::Push(const coco_ros_msgs::DetectionArray::ConstPtr& m) {
  pending_.push_back(
      {m, core::MonotonicSeconds(), m->header.stamp.isZero() ? ros::Time::now() : m->header.stamp});
}

bool DetectionQueue::Waiting(const ros::Time& end) const {
  for (const auto& p : pending_) {
    if (p.stamp <= end) return true;
  }
  return false;
}

void DetectionQueue::Process(const tf2_ros::Buffer& tf, DetectionWindow* window) {
  const HsrConfig& c = *cfg_;
  const double now = core::MonotonicSeconds();
  while (!pending_.empty()) {
    const Pending& p = pending_.front();
    const auto& msg = *p.msg;
    const bool waited_out = now - p.received_s >= c.perception.tf_wait_s;
    // Resolve every frame of the array at its stamp (or, after tf_wait_s, the latest).
    std::vector<core::Detection> converted;
    bool ready = true, drop = false;
    for (const auto& d : msg.detections) {
      const std::string frame = DetectionFrame(d, msg);
      geometry_msgs::Transform t;
      t.rotation.w = 1.0;
      if (frame != c.frames.map) {
        const ros::Time stamp = d.pose.header.stamp.isZero() ? p.stamp : d.pose.header.stamp;
        std::string err;
        if (tf.canTransform(c.frames.map, frame, stamp, &err)) {
          t = tf.lookupTransform(c.frames.map, frame, stamp).transform;
        } else if (!waited_out) {
          ready = false;
          break;
        } else if (c.perception.tf_fallback_latest &&
                   tf.canTransform(c.frames.map, frame, ros::Time(0))) {
          if (!warned_latest_tf_) {
            warned_latest_tf_ = true;
            spdlog::warn("no tf {} -> {} at detection stamps ({}); using the latest transform",
                         c.frames.map, frame, err);
          }
          t = tf.lookupTransform(c.frames.map, frame, ros::Time(0)).transform;
        } else {
          spdlog::warn("dropping detections on {}: no tf {} -> {} ({})", c.perception.topic,
                       c.frames.map, frame, err);
          drop = true;
          break;
        }
      }
      try {
        converted.push_back(DetectionToCore(d, t));
      } catch (const std::exception& e) {
        spdlog::warn("ignoring a detection on {}: {}", c.perception.topic, e.what());
      }
    }
    if (!ready) return;  // wait for tf; keep order
    if (!drop && window && p.stamp >= window->start && p.stamp <= window->end) {
      window->collected.insert(window->collected.end(), converted.begin(), converted.end());
    }
    pending_.pop_front();
  }
}

}  // namespace coco::ros1_bridge
