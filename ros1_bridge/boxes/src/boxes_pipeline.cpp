#include "coco/ros1_bridge/boxes_pipeline.h"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <utility>

namespace coco::ros1_bridge {

BoxesPipeline::BoxesPipeline(HsrConfig cfg, LookupFn lookup)
    : cfg_(std::move(cfg)),
      lookup_(std::move(lookup)),
      sync_(cfg_.boxes.sync_slop_s, cfg_.boxes.frame_buffer_s, cfg_.boxes.box_wait_s),
      throttle_(cfg_.boxes.log_throttle_s) {}

void BoxesPipeline::Warn(const std::string& key, const std::string& message, double now_s) {
  uint64_t suppressed = 0;
  if (!throttle_.Allow(key, now_s, &suppressed)) return;
  if (suppressed > 0) {
    spdlog::warn("{} ({} similar since the last such message)", message, suppressed);
  } else {
    spdlog::warn("{}", message);
  }
}

BoxesPipeline::Arrays BoxesPipeline::OnDepth(const sensor_msgs::ImageConstPtr& depth,
                                             const sensor_msgs::CameraInfo& info, double now_s) {
  try {
    auto frame = std::make_shared<DepthFrame>(MakeDepthFrame(depth, info));
    if (!sync_.AddFrame(std::move(frame))) {
      ++stats_.dropped["depth_out_of_order"];
      Warn("order",
           "depth frame at " + std::to_string(depth->header.stamp.toSec()) +
               " is not newer than the last one: dropped",
           now_s);
      return {};
    }
    ++stats_.depth_frames;
  } catch (const std::invalid_argument& e) {
    ++stats_.dropped["bad_depth_frame"];
    Warn("frame",
         std::string("dropping depth frame on ") + cfg_.boxes.depth_topic + ": " + e.what(), now_s);
    return {};
  }
  return Drain(now_s);
}

BoxesPipeline::Arrays BoxesPipeline::OnBoxes(const darknet_ros_msgs::BoundingBoxesConstPtr& boxes,
                                             double now_s) {
  ++stats_.box_sets;
  if (boxes->image_header.stamp.isZero()) {
    Warn("stamp",
         cfg_.boxes.boxes_topic +
             " has no image_header stamp: pairing by its header stamp (publish time)",
         now_s);
  }
  sync_.AddBoxes(boxes, now_s);
  return Drain(now_s);
}

BoxesPipeline::Arrays BoxesPipeline::OnCount(const darknet_ros_msgs::ObjectCount& count,
                                             const ros::Time& now) {
  if (count.count != 0) return {};  // its BoundingBoxes come on boxes_topic
  // darknet_ros stamps the count with its publish time (a little after capture).
  ++stats_.empty_from_count;
  ++stats_.arrays;
  return {MakeDetectionArray(count.header.stamp.isZero() ? now : count.header.stamp,
                             cfg_.frames.map, {})};
}

BoxesPipeline::Arrays BoxesPipeline::Drain(double now_s) {
  std::vector<BoxesSync::Pair> pairs;
  std::vector<BoxesSync::Drop> drops;
  sync_.Poll(now_s, &pairs, &drops);
  for (const auto& d : drops) {
    ++stats_.dropped["unpaired_boxes"];
    Warn("unpaired",
         "dropping " + std::to_string(d.boxes->bounding_boxes.size()) + " box(es): " + d.why,
         now_s);
  }
  Arrays out;
  for (const auto& p : pairs) {
    const DepthFrame& f = *p.frame;
    Eigen::Isometry3d map_from_camera;
    try {
      map_from_camera = lookup_(f.frame_id, f.stamp);
    } catch (const std::exception& e) {
      ++stats_.dropped["no_tf"];
      char wait[32];
      std::snprintf(wait, sizeof(wait), "%.2f", cfg_.boxes.tf_wait_s);
      Warn("tf",
           "dropping " + std::to_string(p.boxes->bounding_boxes.size()) + " box(es): no tf " +
               cfg_.frames.map + " <- " + f.frame_id + " at " + std::to_string(f.stamp.toSec()) +
               " after waiting " + wait + " s: " + e.what(),
           now_s);
      continue;
    }
    const std::vector<BoxResult> results = ConvertBoxes(*p.boxes, f, map_from_camera, cfg_.boxes);
    for (const auto& r : results) {
      if (r.drop == BoxDrop::kUnknownClass) {
        // Once per class: the stats line carries the counts.
        if (!stats_.unknown_classes.count(r.detector_class)) {
          spdlog::warn("{}: dropped (counted in the stats line)", r.Describe(cfg_.boxes));
        }
      } else if (r.drop != BoxDrop::kNone) {
        Warn(ToString(r.drop), "dropping " + r.Describe(cfg_.boxes), now_s);
      } else if (r.clipped) {
        Warn("clipped", r.Describe(cfg_.boxes), now_s);
      } else {
        spdlog::debug("{}", r.Describe(cfg_.boxes));
      }
    }
    stats_.Count(results);
    ++stats_.arrays;
    out.push_back(MakeDetectionArray(f.stamp, cfg_.frames.map, results));
  }
  return out;
}

}  // namespace coco::ros1_bridge
