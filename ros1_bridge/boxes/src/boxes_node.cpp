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
      sync_(cfg_.boxes.sync_slop_s, cfg_.boxes.frame_buffer_s, cfg_.boxes.box_wait_s),
      throttle_(cfg_.boxes.log_throttle_s) {
  const BoxesConfig& c = cfg_.boxes;
  pub_ = nh_.advertise<coco_ros_msgs::DetectionArray>(cfg_.perception.topic, 10);
  // roscpp's subscribe(topic, q, lambda) is ambiguous: pass boost::function.
  boxes_sub_ = nh_.subscribe<darknet_ros_msgs::BoundingBoxes>(
      c.boxes_topic, 10,
      boost::function<void(const darknet_ros_msgs::BoundingBoxesConstPtr&)>(
          [this](const darknet_ros_msgs::BoundingBoxesConstPtr& m) { OnBoxes(m); }));
  if (!c.object_count_topic.empty()) {
    count_sub_ = nh_.subscribe<darknet_ros_msgs::ObjectCount>(
        c.object_count_topic, 10,
        boost::function<void(const darknet_ros_msgs::ObjectCountConstPtr&)>(
            [this](const darknet_ros_msgs::ObjectCountConstPtr& m) { OnCount(m); }));
  }
  depth_sub_.subscribe(nh_, c.depth_topic, 5);
  info_sub_.subscribe(nh_, c.camera_info_topic, 5);
  depth_sync_.connectInput(depth_sub_, info_sub_);
  depth_sync_.setMaxIntervalDuration(ros::Duration(c.sync_slop_s));
  depth_sync_.registerCallback(boost::bind(&BoxesNode::OnDepth, this, boost::placeholders::_1,
                                           boost::placeholders::_2));
  poll_timer_ = nh_.createWallTimer(ros::WallDuration(0.02), [this](const ros::WallTimerEvent&) {
    Drain();
  });
  stats_timer_ = nh_.createWallTimer(ros::WallDuration(c.stats_period_s),
                                     [this](const ros::WallTimerEvent&) {
                                       spdlog::info("stats: {}", stats_.Summary());
                                     });
  spdlog::info("boxes '{}' + depth '{}' + camera_info '{}' -> '{}' in frame '{}' ({} classes)",
               c.boxes_topic, c.depth_topic, c.camera_info_topic, cfg_.perception.topic,
               cfg_.frames.map, c.classes.size());
}

void BoxesNode::Warn(const std::string& key, const std::string& message) {
  uint64_t suppressed = 0;
  if (!throttle_.Allow(key, core::MonotonicSeconds(), &suppressed)) return;
  if (suppressed > 0) {
    spdlog::warn("{} ({} similar since the last such message)", message, suppressed);
  } else {
    spdlog::warn("{}", message);
  }
}

void BoxesNode::OnDepth(const sensor_msgs::ImageConstPtr& depth,
                        const sensor_msgs::CameraInfoConstPtr& info) {
  try {
    auto frame = std::make_shared<DepthFrame>(MakeDepthFrame(depth, *info));
    if (!sync_.AddFrame(std::move(frame))) {
      ++stats_.dropped["depth_out_of_order"];
      Warn("order", "depth frame at " + std::to_string(depth->header.stamp.toSec()) +
                        " is not newer than the last one: dropped");
      return;
    }
    ++stats_.depth_frames;
  } catch (const std::invalid_argument& e) {
    ++stats_.dropped["bad_depth_frame"];
    Warn("frame", std::string("dropping depth frame on ") + cfg_.boxes.depth_topic + ": " +
                      e.what());
    return;
  }
  Drain();
}

void BoxesNode::OnBoxes(const darknet_ros_msgs::BoundingBoxesConstPtr& boxes) {
  ++stats_.box_sets;
  if (boxes->image_header.stamp.isZero()) {
    Warn("stamp", cfg_.boxes.boxes_topic +
                      " has no image_header stamp: pairing by its header stamp (publish time)");
  }
  sync_.AddBoxes(boxes, core::MonotonicSeconds());
  Drain();
}

void BoxesNode::OnCount(const darknet_ros_msgs::ObjectCountConstPtr& count) {
  if (count->count != 0) return;  // its BoundingBoxes come on boxes_topic
  // darknet_ros sends no BoundingBoxes for a frame without detections and stamps the count
  // with its publish time (a little after capture): "nothing seen" at that time.
  ++stats_.empty_from_count;
  Publish(MakeDetectionArray(count->header.stamp.isZero() ? ros::Time::now() : count->header.stamp,
                             cfg_.frames.map, {}));
}

void BoxesNode::Drain() {
  std::vector<BoxesSync::Pair> pairs;
  std::vector<BoxesSync::Drop> drops;
  sync_.Poll(core::MonotonicSeconds(), &pairs, &drops);
  for (const auto& d : drops) {
    ++stats_.dropped["unpaired_boxes"];
    Warn("unpaired", "dropping " + std::to_string(d.boxes->bounding_boxes.size()) +
                         " box(es): " + d.why);
  }
  for (const auto& p : pairs) Process(p);
}

void BoxesNode::Process(const BoxesSync::Pair& pair) {
  const DepthFrame& f = *pair.frame;
  Eigen::Isometry3d map_from_camera;
  try {
    const auto t = tf_.lookupTransform(cfg_.frames.map, f.frame_id, f.stamp,
                                       ros::Duration(cfg_.boxes.tf_wait_s));
    map_from_camera = ToIsometry(t.transform);
  } catch (const tf2::TransformException& e) {
    ++stats_.dropped["no_tf"];
    char wait[32];
    std::snprintf(wait, sizeof(wait), "%.2f", cfg_.boxes.tf_wait_s);
    Warn("tf", "dropping " + std::to_string(pair.boxes->bounding_boxes.size()) +
                   " box(es): no tf " + cfg_.frames.map + " <- " + f.frame_id + " at " +
                   std::to_string(f.stamp.toSec()) + " after waiting " + wait + " s: " +
                   e.what());
    return;
  }
  const std::vector<BoxResult> results = ConvertBoxes(*pair.boxes, f, map_from_camera, cfg_.boxes);
  for (const auto& r : results) {
    if (r.drop == BoxDrop::kUnknownClass) {
      // Once per class: the stats line carries the counts.
      if (!stats_.unknown_classes.count(r.detector_class)) {
        spdlog::warn("{}: dropped (counted in the stats line)", r.Describe(cfg_.boxes));
      }
    } else if (r.drop != BoxDrop::kNone) {
      Warn(ToString(r.drop), "dropping " + r.Describe(cfg_.boxes));
    } else if (r.clipped) {
      Warn("clipped", r.Describe(cfg_.boxes));
    } else {
      spdlog::debug("{}", r.Describe(cfg_.boxes));
    }
  }
  stats_.Count(results);
  Publish(MakeDetectionArray(f.stamp, cfg_.frames.map, results));
}

void BoxesNode::Publish(const coco_ros_msgs::DetectionArray& array) {
  pub_.publish(array);
  ++stats_.arrays;
}

}  // namespace coco::ros1_bridge
