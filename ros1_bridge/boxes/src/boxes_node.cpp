#include "boxes_node.h"

#include <spdlog/spdlog.h>

#include <boost/bind/bind.hpp>

#include "coco/core/util.h"
#include "coco/ros1_bridge/ros_codec.h"

namespace coco::ros1_bridge {

BoxesNode::BoxesNode(HsrConfig cfg)
    : cfg_(std::move(cfg)),
      depth_sync_(DepthPolicy(10)),
      tf_listener_(tf_),
      pipeline_(cfg_, [this](const std::string& frame_id, const ros::Time& stamp) {
        return ToIsometry(tf_.lookupTransform(cfg_.frames.map, frame_id, stamp,
                                              ros::Duration(cfg_.boxes.tf_wait_s))
                              .transform);
      }) {
  const BoxesConfig& c = cfg_.boxes;
  pub_ = nh_.advertise<coco_ros_msgs::DetectionArray>(cfg_.perception.topic, 10);
  // roscpp's subscribe(topic, q, lambda) is ambiguous: pass boost::function.
  boxes_sub_ = nh_.subscribe<darknet_ros_msgs::BoundingBoxes>(
      c.boxes_topic, 10,
      boost::function<void(const darknet_ros_msgs::BoundingBoxesConstPtr&)>(
          [this](const darknet_ros_msgs::BoundingBoxesConstPtr& m) {
            Publish(pipeline_.OnBoxes(m, core::MonotonicSeconds()));
          }));
  if (!c.object_count_topic.empty()) {
    count_sub_ = nh_.subscribe<darknet_ros_msgs::ObjectCount>(
        c.object_count_topic, 10,
        boost::function<void(const darknet_ros_msgs::ObjectCountConstPtr&)>(
            [this](const darknet_ros_msgs::ObjectCountConstPtr& m) {
              Publish(pipeline_.OnCount(*m, ros::Time::now()));
            }));
  }
  depth_sub_.subscribe(nh_, c.depth_topic, 5);
  info_sub_.subscribe(nh_, c.camera_info_topic, 5);
  depth_sync_.connectInput(depth_sub_, info_sub_);
  depth_sync_.setMaxIntervalDuration(ros::Duration(c.sync_slop_s));
  depth_sync_.registerCallback(
      boost::bind(&BoxesNode::OnDepth, this, boost::placeholders::_1, boost::placeholders::_2));
  poll_timer_ = nh_.createWallTimer(ros::WallDuration(0.02), [this](const ros::WallTimerEvent&) {
    Publish(pipeline_.Drain(core::MonotonicSeconds()));
  });
  stats_timer_ = nh_.createWallTimer(
      ros::WallDuration(c.stats_period_s),
      [this](const ros::WallTimerEvent&) { spdlog::info("stats: {}", Summary()); });
  spdlog::info("boxes '{}' + depth '{}' + camera_info '{}' -> '{}' in frame '{}' ({} classes)",
               c.boxes_topic, c.depth_topic, c.camera_info_topic, cfg_.perception.topic,
               cfg_.frames.map, c.classes.size());
}

void BoxesNode::OnDepth(const sensor_msgs::ImageConstPtr& depth,
                        const sensor_msgs::CameraInfoConstPtr& info) {
  Publish(pipeline_.OnDepth(depth, *info, core::MonotonicSeconds()));
}

void BoxesNode::Publish(const BoxesPipeline::Arrays& arrays) {
  for (const auto& a : arrays) pub_.publish(a);
}

}  // namespace coco::ros1_bridge
