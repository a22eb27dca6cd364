// The ROS side of coco_boxes_to_detections: subscriptions, depth <-> camera_info sync, tf and
// the publisher. Pairing, conversion, counts and logs are BoxesPipeline's
// (coco/ros1_bridge/boxes_pipeline.h).
//
//   in : darknet_ros_msgs/BoundingBoxes (boxes.boxes_topic), darknet_ros_msgs/ObjectCount
//        (boxes.object_count_topic), sensor_msgs/Image + CameraInfo (boxes.depth_topic,
//        boxes.camera_info_topic; paired by message_filters ApproximateTime within
//        boxes.sync_slop_s), tf map <- camera optical frame at each image stamp
//   out: coco_ros_msgs/DetectionArray on perception.topic, in frames.map
//
// Callbacks run in ros::spin()'s thread; tf has its own listener thread, so a lookup may wait
// up to boxes.tf_wait_s for the transform at the image stamp.
#pragma once

#include <message_filters/subscriber.h>
#include <message_filters/sync_policies/approximate_time.h>
#include <message_filters/synchronizer.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <string>

#include "coco/ros1_bridge/boxes_pipeline.h"
#include "darknet_ros_msgs/ObjectCount.h"

namespace coco::ros1_bridge {

class BoxesNode {
 public:
  /// ros::init must have been called and the master must be up.
  explicit BoxesNode(HsrConfig cfg);
  /// The counts line (also logged every boxes.stats_period_s).
  std::string Summary() const { return pipeline_.stats().Summary(); }

 private:
  using DepthPolicy =
      message_filters::sync_policies::ApproximateTime<sensor_msgs::Image, sensor_msgs::CameraInfo>;

  void OnDepth(const sensor_msgs::ImageConstPtr& depth,
               const sensor_msgs::CameraInfoConstPtr& info);
  void Publish(const BoxesPipeline::Arrays& arrays);

  HsrConfig cfg_;
  ros::NodeHandle nh_;
  ros::Publisher pub_;
  ros::Subscriber boxes_sub_, count_sub_;
  message_filters::Subscriber<sensor_msgs::Image> depth_sub_;
  message_filters::Subscriber<sensor_msgs::CameraInfo> info_sub_;
  message_filters::Synchronizer<DepthPolicy> depth_sync_;
  tf2_ros::Buffer tf_;
  tf2_ros::TransformListener tf_listener_;  // own thread: lookups may wait
  BoxesPipeline pipeline_;
  ros::WallTimer poll_timer_, stats_timer_;
};

}  // namespace coco::ros1_bridge
