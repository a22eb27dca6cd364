// coco_boxes_to_detections' logic, checked against numbers worked out by hand. No ROS master:
// messages are plain structs, depth images are built in memory.
#include "coco/ros1_bridge/boxes.h"
#include "coco/ros1_bridge/boxes_pipeline.h"

#include <gtest/gtest.h>

#include <boost/make_shared.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace coco::ros1_bridge {
namespace {

constexpr double kEps = 1e-9;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

sensor_msgs::CameraInfo Info(uint32_t w, uint32_t h, double fx, double fy, double cx, double cy) {
  sensor_msgs::CameraInfo info;
  info.width = w;
  info.height = h;
  info.K = {fx, 0.0, cx, 0.0, fy, cy, 0.0, 0.0, 1.0};
  return info;
}

// A 16UC1 depth image [mm] of `w` x `h` filled with `mm`.
sensor_msgs::ImagePtr Depth16(uint32_t w, uint32_t h, uint16_t mm) {
  auto im = boost::make_shared<sensor_msgs::Image>();
  im->header.stamp = ros::Time(100, 500000000);
  im->header.frame_id = "head_rgbd_sensor_rgb_frame";
  im->width = w;
  im->height = h;
  im->encoding = "16UC1";
  im->step = 2 * w;
  im->data.resize(static_cast<size_t>(im->step) * h);
  for (size_t i = 0; i < im->data.size(); i += 2) {
    im->data[i] = static_cast<uint8_t>(mm & 0xff);  // little-endian
    im->data[i + 1] = static_cast<uint8_t>(mm >> 8);
  }
  return im;
}

void Fill16(sensor_msgs::Image* im, const PixelBox& b, uint16_t mm) {
  for (int64_t v = b.ymin; v <= b.ymax; ++v) {
    for (int64_t u = b.xmin; u <= b.xmax; ++u) {
      const size_t i = static_cast<size_t>(v) * im->step + 2 * static_cast<size_t>(u);
      im->data[i] = static_cast<uint8_t>(mm & 0xff);
      im->data[i + 1] = static_cast<uint8_t>(mm >> 8);
    }
  }
}

darknet_ros_msgs::BoundingBox Box(const std::string& cls, double p, int64_t x0, int64_t y0,
                                  int64_t x1, int64_t y1) {
  darknet_ros_msgs::BoundingBox b;
  b.Class = cls;
  b.probability = p;
  b.xmin = x0;
  b.ymin = y0;
  b.xmax = x1;
  b.ymax = y1;
  return b;
}

// map <- optical frame of a camera at (1, 2, 3) looking along map +x: optical x (right) is
// map -y, optical y (down) is map -z, optical z (forward) is map +x.
Eigen::Isometry3d CameraLookingAlongX() {
  Eigen::Matrix3d r;
  r.col(0) = Eigen::Vector3d(0, -1, 0);
  r.col(1) = Eigen::Vector3d(0, 0, -1);
  r.col(2) = Eigen::Vector3d(1, 0, 0);
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = r;
  t.translation() = Eigen::Vector3d(1, 2, 3);
  return t;
}

// ---- camera and depth ------------------------------------------------------------------

TEST(Boxes, IntrinsicsAreKEntries0425) {
  const Intrinsics k = IntrinsicsFromCameraInfo(Info(640, 480, 537.0, 538.5, 319.5, 243.25));
  EXPECT_EQ(k.fx, 537.0);
  EXPECT_EQ(k.fy, 538.5);
  EXPECT_EQ(k.cx, 319.5);
  EXPECT_EQ(k.cy, 243.25);
  EXPECT_EQ(k.width, 640u);
  try {
    IntrinsicsFromCameraInfo(Info(640, 480, 0.0, 0.0, 0.0, 0.0));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "camera_info K has fx=0 fy=0 (uncalibrated camera?)");
  }
  EXPECT_THROW(IntrinsicsFromCameraInfo(Info(0, 480, 500, 500, 1, 1)), std::invalid_argument);
  EXPECT_THROW(IntrinsicsFromCameraInfo(Info(640, 480, kNaN, 500, 1, 1)), std::invalid_argument);
}

TEST(Boxes, CentralRegionIsTheMiddleFractionPerAxis) {
  // 100..199: centre 149.5, half of 0.5 * 99 = 24.75 -> ceil(124.75) = 125 .. floor(174.25) = 174.
  const PixelBox r = CentralRegion({100, 50, 199, 149}, 0.5);
  EXPECT_EQ(r.xmin, 125);
  EXPECT_EQ(r.xmax, 174);
  EXPECT_EQ(r.ymin, 75);
  EXPECT_EQ(r.ymax, 124);
  EXPECT_EQ(r.Pixels(), 2500);  // 50 x 50 of the box's 100 x 100
  const PixelBox all = CentralRegion({100, 50, 199, 149}, 1.0);
  EXPECT_EQ(all.xmin, 100);
  EXPECT_EQ(all.xmax, 199);
  // One pixel, and two pixels (centre 10.5 lies between them: the lower one).
  const PixelBox one = CentralRegion({10, 20, 10, 20}, 0.5);
  EXPECT_EQ(one.xmin, 10);
  EXPECT_EQ(one.xmax, 10);
  const PixelBox two = CentralRegion({10, 20, 11, 21}, 0.5);
  EXPECT_EQ(two.xmin, 10);
  EXPECT_EQ(two.xmax, 10);
  EXPECT_EQ(two.ymin, 20);
  EXPECT_EQ(two.ymax, 20);
}

TEST(Boxes, BoxesAreClippedToTheImageOrDroppedWhenOutside) {
  PixelBox b{-10, 20, 50, 500};
  EXPECT_EQ(ClipToImage(&b, 640, 480), Clip::kClipped);
  EXPECT_EQ(b.xmin, 0);
  EXPECT_EQ(b.xmax, 50);
  EXPECT_EQ(b.ymin, 20);
  EXPECT_EQ(b.ymax, 479);
  PixelBox in{0, 0, 639, 479};
  EXPECT_EQ(ClipToImage(&in, 640, 480), Clip::kInside);
  PixelBox right{640, 10, 700, 50};  // first column past the image
  EXPECT_EQ(ClipToImage(&right, 640, 480), Clip::kOutside);
  EXPECT_EQ(right.xmin, 640);  // unchanged
  PixelBox above{10, -50, 50, -1};
  EXPECT_EQ(ClipToImage(&above, 640, 480), Clip::kOutside);
  PixelBox inverted{50, 10, 40, 20};
  EXPECT_EQ(ClipToImage(&inverted, 640, 480), Clip::kOutside);
}

TEST(Boxes, MedianOfValidMillimetreDepths) {
  cv::Mat d(1, 5, CV_16UC1);
  // 1.000 m, no reading, 1.200 m, 65.535 m (beyond max_depth), 1.100 m.
  d.at<uint16_t>(0, 0) = 1000;
  d.at<uint16_t>(0, 1) = 0;
  d.at<uint16_t>(0, 2) = 1200;
  d.at<uint16_t>(0, 3) = 65535;
  d.at<uint16_t>(0, 4) = 1100;
  const DepthSample s = MedianDepth(d, {0, 0, 4, 0}, 0.2, 6.0);
  EXPECT_EQ(s.total, 5);
  EXPECT_EQ(s.valid, 3);
  EXPECT_NEAR(s.depth_m, 1.1, kEps);  // median of 1.0, 1.1, 1.2
  // An even count: the mean of the middle two (1.1 and 1.2 of 1.0, 1.1, 1.2, 1.3).
  d.at<uint16_t>(0, 1) = 1300;
  EXPECT_NEAR(MedianDepth(d, {0, 0, 4, 0}, 0.2, 6.0).depth_m, 1.15, kEps);
  // A region of only pixel 3 (65.535 m > 6 m): nothing valid.
  const DepthSample none = MedianDepth(d, {3, 0, 3, 0}, 0.2, 6.0);
  EXPECT_EQ(none.valid, 0);
  EXPECT_TRUE(std::isnan(none.depth_m));
  EXPECT_THROW(MedianDepth(d, {3, 0, 5, 0}, 0.2, 6.0), std::invalid_argument);  // past the image
}

TEST(Boxes, MedianOfValidMetreDepthsSkipsNanInfZeroAndNegative) {
  cv::Mat d(2, 3, CV_32FC1);
  d.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  d.at<float>(0, 1) = 0.0f;
  d.at<float>(0, 2) = std::numeric_limits<float>::infinity();
  d.at<float>(1, 0) = -1.0f;
  d.at<float>(1, 1) = 2.5f;
  d.at<float>(1, 2) = 0.1f;  // below min_depth 0.2
  const DepthSample s = MedianDepth(d, {0, 0, 2, 1}, 0.2, 6.0);
  EXPECT_EQ(s.total, 6);
  EXPECT_EQ(s.valid, 1);
  EXPECT_NEAR(s.depth_m, 2.5, 1e-6);
}

TEST(Boxes, BackProjectionUsesKAndTheDepth) {
  Intrinsics k;
  k.fx = 500;
  k.fy = 400;
  k.cx = 320;
  k.cy = 240;
  // (420 - 320) 2 / 500 = 0.4 right; (140 - 240) 2 / 400 = -0.5 (up); 2 m forward.
  const Eigen::Vector3d p = BackProject(k, 420, 140, 2.0);
  EXPECT_NEAR(p.x(), 0.4, kEps);
  EXPECT_NEAR(p.y(), -0.5, kEps);
  EXPECT_NEAR(p.z(), 2.0, kEps);
  EXPECT_NEAR(BackProject(k, 320, 240, 3.0).norm(), 3.0, kEps);  // the principal point
}

TEST(Boxes, DepthFramesAreCheckedAgainstTheirCameraInfo) {
  const auto info = Info(640, 480, 500, 500, 319.5, 239.5);
  const DepthFrame f = MakeDepthFrame(Depth16(640, 480, 1500), info);
  EXPECT_EQ(f.frame_id, "head_rgbd_sensor_rgb_frame");
  EXPECT_EQ(f.stamp, ros::Time(100, 500000000));
  EXPECT_EQ(f.image->image.type(), CV_16UC1);
  EXPECT_EQ(f.image->image.at<uint16_t>(479, 639), 1500);

  auto error = [&](const sensor_msgs::ImagePtr& im, const sensor_msgs::CameraInfo& ci) {
    try {
      MakeDepthFrame(im, ci);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error(Depth16(640, 480, 1), Info(320, 240, 250, 250, 159.5, 119.5)),
            "depth image is 640x480 but its camera_info is 320x240");
  auto rgb = Depth16(640, 480, 1);
  rgb->encoding = "rgb8";
  EXPECT_EQ(error(rgb, info),
            "depth image encoding 'rgb8' not supported (16UC1 or mono16 in mm, 32FC1 in m)");
  auto no_frame = Depth16(640, 480, 1);
  no_frame->header.frame_id.clear();
  EXPECT_EQ(error(no_frame, info), "depth image has no frame_id");
  auto short_data = Depth16(640, 480, 1);
  short_data->data.resize(100);
  EXPECT_EQ(error(short_data, info), "depth image 640x480 has step 1280 and 100 bytes of data");
  auto big = Depth16(640, 480, 1);
  big->is_bigendian = 1;
  EXPECT_EQ(error(big, info), "big-endian depth images are not supported");
  EXPECT_EQ(error(Depth16(640, 480, 1), Info(640, 480, 0, 0, 0, 0)),
            "camera_info K has fx=0 fy=0 (uncalibrated camera?)");
  auto mono16 = Depth16(640, 480, 1);
  mono16->encoding = "mono16";
  EXPECT_EQ(error(mono16, info), "no error");
}

// ---- boxes -> detections ---------------------------------------------------------------

class BoxesScene : public ::testing::Test {
 protected:
  // 640x480 at 2.000 m with an object at 1.500 m on pixels 300..339 x 200..239; fx = fy = 500,
  // principal point (319.5, 239.5).
  void SetUp() override {
    image_ = Depth16(640, 480, 2000);
    Fill16(image_.get(), {300, 200, 339, 239}, 1500);
  }
  DepthFrame Frame() { return MakeDepthFrame(image_, Info(640, 480, 500, 500, 319.5, 239.5)); }
  sensor_msgs::ImagePtr image_;
  BoxesConfig cfg_;
};

TEST_F(BoxesScene, ABoxOnTheObjectGivesItsFrontInTheMap) {
  const BoxResult r =
      ConvertBox(Box("apple", 0.87, 300, 200, 339, 239), Frame(), CameraLookingAlongX(), cfg_);
  ASSERT_EQ(r.drop, BoxDrop::kNone) << r.Describe(cfg_);
  EXPECT_EQ(r.cls, "apple");
  // Central 50 %: centre (319.5, 219.5), half 0.25 * 39 = 9.75 -> 310..329 x 210..229 (400 px).
  EXPECT_EQ(r.region.xmin, 310);
  EXPECT_EQ(r.region.xmax, 329);
  EXPECT_EQ(r.region.ymin, 210);
  EXPECT_EQ(r.region.ymax, 229);
  EXPECT_EQ(r.depth.total, 400);
  EXPECT_EQ(r.depth.valid, 400);
  EXPECT_NEAR(r.depth.depth_m, 1.5, kEps);
  // Optical: x = (319.5 - 319.5) 1.5 / 500 = 0, y = (219.5 - 239.5) 1.5 / 500 = -0.06, z = 1.5.
  EXPECT_NEAR(r.p_camera.x(), 0.0, kEps);
  EXPECT_NEAR(r.p_camera.y(), -0.06, kEps);
  EXPECT_NEAR(r.p_camera.z(), 1.5, kEps);
  // Map: (1, 2, 3) + 1.5 along +x, 0 along -y, -0.06 along -z = (2.5, 2.0, 3.06).
  EXPECT_NEAR(r.p_map.x(), 2.5, kEps);
  EXPECT_NEAR(r.p_map.y(), 2.0, kEps);
  EXPECT_NEAR(r.p_map.z(), 3.06, kEps);
  EXPECT_FALSE(r.clipped);
}

TEST_F(BoxesScene, ALooseBoxStillMeasuresTheObjectNotTheBackground) {
  // 290..349 x 190..249: 40 % of its pixels are background at 2 m, but its central 50 %
  // (305..334 x 205..234) lies on the object.
  const BoxResult r =
      ConvertBox(Box("banana", 0.5, 290, 190, 349, 249), Frame(), CameraLookingAlongX(), cfg_);
  ASSERT_EQ(r.drop, BoxDrop::kNone);
  EXPECT_EQ(r.region.xmin, 305);
  EXPECT_EQ(r.region.xmax, 334);
  EXPECT_NEAR(r.depth.depth_m, 1.5, kEps);
  // With the whole box (center_fraction 1) the median is still the object: 1600 of 3600
  // pixels are object at 1.5 m, 2000 are background at 2.0 m -> the median is background.
  BoxesConfig whole = cfg_;
  whole.center_fraction = 1.0;
  const BoxResult w =
      ConvertBox(Box("banana", 0.5, 290, 190, 349, 249), Frame(), CameraLookingAlongX(), whole);
  EXPECT_NEAR(w.depth.depth_m, 2.0, kEps);
}

TEST_F(BoxesScene, BadBoxesAreDroppedWithAReason) {
  const Eigen::Isometry3d t = CameraLookingAlongX();
  const BoxResult unknown =
      ConvertBox(Box("sports ball", 0.9, 300, 200, 339, 239), Frame(), t, cfg_);
  EXPECT_EQ(unknown.drop, BoxDrop::kUnknownClass);
  EXPECT_EQ(unknown.Describe(cfg_),
            "box 'sports ball' (300..339 x 200..239): class not in boxes.classes");
  EXPECT_EQ(ConvertBox(Box("apple", 1.5, 300, 200, 339, 239), Frame(), t, cfg_).drop,
            BoxDrop::kBadProbability);
  const BoxResult nan = ConvertBox(Box("apple", kNaN, 300, 200, 339, 239), Frame(), t, cfg_);
  EXPECT_EQ(nan.drop, BoxDrop::kBadProbability);
  EXPECT_EQ(nan.Describe(cfg_), "box 'apple' (300..339 x 200..239): probability nan not in [0,1]");
  const BoxResult outside = ConvertBox(Box("apple", 0.9, 650, 10, 700, 40), Frame(), t, cfg_);
  EXPECT_EQ(outside.drop, BoxDrop::kOutsideImage);
  EXPECT_EQ(outside.Describe(cfg_), "box 'apple' (650..700 x 10..40): outside the image");

  // No reading on the object (0 mm = no return): dropped, not placed at the background.
  Fill16(image_.get(), {300, 200, 339, 239}, 0);
  const BoxResult hole = ConvertBox(Box("apple", 0.9, 300, 200, 339, 239), Frame(), t, cfg_);
  EXPECT_EQ(hole.drop, BoxDrop::kNoDepth);
  EXPECT_EQ(hole.Describe(cfg_),
            "box 'apple' (300..339 x 200..239): 0 of 400 central pixels have depth in "
            "[0.20, 6.00] m (need 10%)");
}

TEST_F(BoxesScene, TooFewValidPixelsDropTheBox) {
  const Eigen::Isometry3d t = CameraLookingAlongX();
  Fill16(image_.get(), {300, 200, 339, 239}, 0);
  // 39 valid of the 400 central pixels (9.75 % < 10 %): dropped; 40 (10 %): kept.
  Fill16(image_.get(), {310, 210, 310, 248}, 1500);  // column 310, rows 210..229 are central
  Fill16(image_.get(), {311, 210, 311, 228}, 1500);  // + 19 -> 39
  EXPECT_EQ(ConvertBox(Box("apple", 0.9, 300, 200, 339, 239), Frame(), t, cfg_).drop,
            BoxDrop::kNoDepth);
  Fill16(image_.get(), {311, 229, 311, 229}, 1500);  // 40
  const BoxResult r = ConvertBox(Box("apple", 0.9, 300, 200, 339, 239), Frame(), t, cfg_);
  EXPECT_EQ(r.drop, BoxDrop::kNone);
  EXPECT_EQ(r.depth.valid, 40);
}

TEST_F(BoxesScene, APartlyOutsideBoxIsClippedAndKept) {
  Fill16(image_.get(), {0, 200, 39, 239}, 1000);  // an object at the left edge, 1 m
  const BoxResult r =
      ConvertBox(Box("cup", 0.6, -40, 200, 39, 239), Frame(), CameraLookingAlongX(), cfg_);
  ASSERT_EQ(r.drop, BoxDrop::kNone);
  EXPECT_TRUE(r.clipped);
  EXPECT_EQ(r.box.xmin, 0);
  EXPECT_EQ(r.cls, "cup");
  EXPECT_NEAR(r.depth.depth_m, 1.0, kEps);
  // The clipped box's centre: u = 19.5 -> x = (19.5 - 319.5) 1.0 / 500 = -0.6.
  EXPECT_NEAR(r.p_camera.x(), -0.6, kEps);
  EXPECT_NE(r.Describe(cfg_).find("clipped to the image"), std::string::npos);
}

TEST_F(BoxesScene, TheArrayHasTheCaptureStampEvenWhenEmpty) {
  darknet_ros_msgs::BoundingBoxes boxes;
  boxes.bounding_boxes = {Box("apple", 0.87, 300, 200, 339, 239),
                          Box("sports ball", 0.9, 300, 200, 339, 239)};
  const DepthFrame f = Frame();
  const auto results = ConvertBoxes(boxes, f, CameraLookingAlongX(), cfg_);
  ASSERT_EQ(results.size(), 2u);
  const coco_ros_msgs::DetectionArray a = MakeDetectionArray(f.stamp, "map", results);
  EXPECT_EQ(a.header.stamp, ros::Time(100, 500000000));
  EXPECT_EQ(a.header.frame_id, "map");
  ASSERT_EQ(a.detections.size(), 1u);
  const auto& d = a.detections[0];
  EXPECT_EQ(d.class_label, "apple");
  EXPECT_EQ(d.object_id, "");
  EXPECT_FLOAT_EQ(d.confidence, 0.87f);
  EXPECT_EQ(d.pose.header.frame_id, "map");
  EXPECT_EQ(d.pose.header.stamp, ros::Time(100, 500000000));
  EXPECT_NEAR(d.pose.pose.position.z, 3.06, kEps);
  EXPECT_EQ(d.pose.pose.orientation.w, 1.0);
  const auto empty = MakeDetectionArray(ros::Time(7, 0), "map", {});
  EXPECT_EQ(empty.header.stamp, ros::Time(7, 0));
  EXPECT_TRUE(empty.detections.empty());

  BoxesStats stats;
  stats.depth_frames = 3;
  stats.box_sets = 2;
  stats.arrays = 2;
  stats.Count(results);
  stats.Count(results);
  ++stats.dropped["no_tf"];
  EXPECT_EQ(stats.Summary(),
            "3 depth frames, 2 box sets -> 2 arrays (2 detections, 0 empty from ObjectCount); "
            "dropped: no_tf=1; unknown classes: sports ball=2");
  EXPECT_EQ(BoxesStats{}.Summary(),
            "0 depth frames, 0 box sets -> 0 arrays (0 detections, 0 empty from ObjectCount); "
            "dropped: none; unknown classes: none");
}

// ---- pairing -----------------------------------------------------------------------------

BoxesSync::FramePtr FrameAt(double t) {
  auto f = std::make_shared<DepthFrame>();
  f->stamp = ros::Time(t);
  return f;
}

BoxesSync::BoxesPtr BoxesAt(double t) {
  auto b = boost::make_shared<darknet_ros_msgs::BoundingBoxes>();
  b->header.stamp = ros::Time(t + 0.2);  // darknet_ros: publish time, after the capture
  b->image_header.stamp = ros::Time(t);
  return b;
}

TEST(BoxesSync, BoxesPairWithTheNearestFrameByImageStamp) {
  BoxesSync s(0.05, 1.0, 0.5);
  EXPECT_TRUE(s.AddFrame(FrameAt(10.000)));
  EXPECT_TRUE(s.AddFrame(FrameAt(10.033)));
  EXPECT_TRUE(s.AddFrame(FrameAt(10.067)));
  EXPECT_FALSE(s.AddFrame(FrameAt(10.050)));  // out of order
  s.AddBoxes(BoxesAt(10.040), 0.0);           // nearest: 10.033 (7 ms; 10.067 is 27 ms)
  std::vector<BoxesSync::Pair> pairs;
  std::vector<BoxesSync::Drop> drops;
  s.Poll(0.0, &pairs, &drops);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].frame->stamp, ros::Time(10.033));
  EXPECT_TRUE(drops.empty());
  EXPECT_EQ(s.waiting(), 0u);
}

TEST(BoxesSync, BoxesWaitForTheirFrameThenExpire) {
  BoxesSync s(0.05, 1.0, 0.5);
  s.AddFrame(FrameAt(10.000));
  std::vector<BoxesSync::Pair> pairs;
  std::vector<BoxesSync::Drop> drops;
  // 10.010 is within slop of 10.000, but the frame at 10.010 may still come: wait.
  s.AddBoxes(BoxesAt(10.010), 0.0);
  s.AddBoxes(BoxesAt(10.300), 0.0);  // no frame near yet
  s.Poll(0.1, &pairs, &drops);
  EXPECT_TRUE(pairs.empty());
  EXPECT_EQ(s.waiting(), 2u);
  s.AddFrame(FrameAt(10.011));
  s.Poll(0.2, &pairs, &drops);
  ASSERT_EQ(pairs.size(), 1u);
  EXPECT_EQ(pairs[0].frame->stamp, ros::Time(10.011));
  s.Poll(0.6, &pairs, &drops);  // the 10.300 boxes waited 0.5 s
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_EQ(drops[0].why,
            "no depth frame within 0.050 s of boxes at 10.300 after waiting 0.50 s (newest "
            "depth frame 10.011)");
  // Boxes before any frame, expired.
  BoxesSync empty(0.05, 1.0, 0.5);
  empty.AddBoxes(BoxesAt(5.0), 0.0);
  drops.clear();
  empty.Poll(1.0, &pairs, &drops);
  ASSERT_EQ(drops.size(), 1u);
  EXPECT_EQ(drops[0].why,
            "no depth frame within 0.050 s of boxes at 5.000 after waiting 0.50 s (no depth "
            "frame yet)");
}

TEST(BoxesSync, MissedAndTooOldFramesDropAtOnce) {
  BoxesSync s(0.05, 1.0, 0.5);
  s.AddFrame(FrameAt(10.0));
  s.AddFrame(FrameAt(10.3));
  std::vector<BoxesSync::Pair> pairs;
  std::vector<BoxesSync::Drop> drops;
  s.AddBoxes(BoxesAt(10.2), 0.0);  // frames after 10.25 exist, none within 50 ms
  s.AddBoxes(BoxesAt(9.0), 0.0);   // before the oldest frame
  s.Poll(0.0, &pairs, &drops);
  EXPECT_TRUE(pairs.empty());
  ASSERT_EQ(drops.size(), 2u);
  EXPECT_EQ(drops[0].why, "no depth frame within 0.050 s of boxes at 10.200 (nearest 10.300)");
  EXPECT_EQ(drops[1].why,
            "boxes at 9.000 are older than every buffered depth frame (oldest 10.000, "
            "boxes.frame_buffer_s 1.00 s)");
  // Frames older than the newest minus frame_buffer_s are forgotten.
  s.AddFrame(FrameAt(11.1));
  EXPECT_EQ(s.frames(), 2u);  // 10.3 and 11.1
}

TEST(BoxesSync, ImageHeaderStampPairsNotThePublishStamp) {
  darknet_ros_msgs::BoundingBoxes b;
  b.header.stamp = ros::Time(12.5);
  b.image_header.stamp = ros::Time(12.3);
  EXPECT_EQ(BoxesStamp(b), ros::Time(12.3));
  b.image_header.stamp = ros::Time(0);  // darknet_ros before image_header existed
  EXPECT_EQ(BoxesStamp(b), ros::Time(12.5));
}

// ---- logging, topics, messages, config ---------------------------------------------------

TEST(Boxes, LogThrottleCountsWhatItHeldBack) {
  LogThrottle t(5.0);
  uint64_t n = 99;
  EXPECT_TRUE(t.Allow("no_depth", 100.0, &n));
  EXPECT_EQ(n, 0u);
  EXPECT_FALSE(t.Allow("no_depth", 101.0, &n));
  EXPECT_FALSE(t.Allow("no_depth", 104.9, &n));
  EXPECT_TRUE(t.Allow("no_tf", 101.0, &n));  // other keys are independent
  EXPECT_TRUE(t.Allow("no_depth", 105.0, &n));
  EXPECT_EQ(n, 2u);
}

TEST(Boxes, RecordTopicsCoverTheBridgeAndTheDetector) {
  const HsrConfig cfg;
  const auto t = RecordTopics(cfg, false);
  const std::vector<std::string> want = {"/coco/detections",
                                         "/darknet_ros/bounding_boxes",
                                         "/darknet_ros/found_object",
                                         "/global_pose",
                                         "/hsrb/arm_trajectory_controller/command",
                                         "/hsrb/gripper_controller/command",
                                         "/hsrb/head_trajectory_controller/command",
                                         "/hsrb/joint_states",
                                         "/move_base/move/cancel",
                                         "/move_base/move/feedback",
                                         "/move_base/move/goal",
                                         "/move_base/move/result",
                                         "/move_base/move/status",
                                         "/tf",
                                         "/tf_static"};
  EXPECT_EQ(t, want);
  const auto with = RecordTopics(cfg, true);
  EXPECT_EQ(with.size(), want.size() + 2);
  EXPECT_NE(
      std::find(with.begin(), with.end(), "/hsrb/head_rgbd_sensor/depth_registered/image_rect_raw"),
      with.end());
}

TEST(Boxes, VendoredMessagesHaveTheUpstreamMd5sums) {
  // Upstream leggedrobotics/darknet_ros darknet_ros_msgs (ROS 1); see
  // ros1_bridge/msg/darknet_ros_msgs/README.md for how these were verified.
  namespace mt = ros::message_traits;
  EXPECT_STREQ(mt::MD5Sum<darknet_ros_msgs::BoundingBox>::value(),
               "6b8f03f076d75c692c40b501a56253e0");
  EXPECT_STREQ(mt::MD5Sum<darknet_ros_msgs::BoundingBoxes>::value(),
               "004f6f4f48a741582d10735997905846");
  EXPECT_STREQ(mt::DataType<darknet_ros_msgs::BoundingBoxes>::value(),
               "darknet_ros_msgs/BoundingBoxes");
}

std::string ConfigError(const std::string& text) {
  try {
    ParseHsrConfig(text, "hsr.yaml");
  } catch (const core::ConfigError& e) {
    return e.what();
  }
  return "no error";
}

TEST(BoxesConfigTest, RepositoryFileMatchesTheDefaults) {
  const HsrConfig c = LoadHsrConfig(std::string(COCO_SOURCE_DIR) + "/config/hsr.yaml");
  const BoxesConfig d;
  const BoxesConfig& b = c.boxes;
  EXPECT_EQ(b.boxes_topic, d.boxes_topic);
  EXPECT_EQ(b.object_count_topic, d.object_count_topic);
  EXPECT_EQ(b.depth_topic, d.depth_topic);
  EXPECT_EQ(b.camera_info_topic, d.camera_info_topic);
  EXPECT_EQ(b.sync_slop_s, d.sync_slop_s);
  EXPECT_EQ(b.frame_buffer_s, d.frame_buffer_s);
  EXPECT_EQ(b.box_wait_s, d.box_wait_s);
  EXPECT_EQ(b.center_fraction, d.center_fraction);
  EXPECT_EQ(b.min_valid_fraction, d.min_valid_fraction);
  EXPECT_EQ(b.min_depth_m, d.min_depth_m);
  EXPECT_EQ(b.max_depth_m, d.max_depth_m);
  EXPECT_EQ(b.tf_wait_s, d.tf_wait_s);
  EXPECT_EQ(b.stats_period_s, d.stats_period_s);
  EXPECT_EQ(b.log_throttle_s, d.log_throttle_s);
  EXPECT_EQ(b.classes, d.classes);
  EXPECT_EQ(d.boxes_topic, "/darknet_ros/bounding_boxes");
  EXPECT_EQ(d.depth_topic, "/hsrb/head_rgbd_sensor/depth_registered/image_rect_raw");
  EXPECT_EQ(d.classes.at("teddy bear"), "stuffed_toy");
  EXPECT_EQ(d.classes.count("sports ball"), 0u);
}

TEST(BoxesConfigTest, ClassesReplaceTheTableAndBadValuesNameTheKey) {
  const HsrConfig c = ParseHsrConfig(
      "boxes:\n  classes:\n    \"sports ball\": apple\n    tv: laptop\n  object_count_topic: "
      "\"\"\n",
      "hsr.yaml");
  EXPECT_EQ(c.boxes.classes.size(), 2u);
  EXPECT_EQ(c.boxes.classes.at("sports ball"), "apple");
  EXPECT_EQ(c.boxes.object_count_topic, "");
  EXPECT_EQ(ConfigError("boxes:\n  sync_slop: 0.1\n"),
            "hsr.yaml:2:3: key 'boxes.sync_slop': unknown key (did you mean 'sync_slop_s'?)");
  EXPECT_NE(ConfigError("boxes:\n  min_depth_m: 3\n  max_depth_m: 2\n")
                .find("key 'boxes.max_depth_m': must be greater than boxes.min_depth_m"),
            std::string::npos);
  EXPECT_NE(ConfigError("boxes:\n  classes:\n    apple: \"\"\n")
                .find("key 'boxes.classes.apple': must name a Housekeep class"),
            std::string::npos);
  EXPECT_NE(ConfigError("boxes:\n  center_fraction: 0\n").find("boxes.center_fraction"),
            std::string::npos);
  EXPECT_NE(ConfigError("boxes:\n  depth_topic: \"\"\n").find("must not be empty"),
            std::string::npos);
}

// The node's work without a master: boxes wait for their frame, pair, convert to the map and
// count; without tf they are dropped and counted; an ObjectCount of 0 is one empty array.
TEST_F(BoxesScene, ThePipelinePairsConvertsAndCountsWithoutAMaster) {
  HsrConfig cfg;
  bool tf_known = true;
  BoxesPipeline p(cfg, [&](const std::string& frame_id, const ros::Time&) {
    if (!tf_known) throw std::runtime_error("no transform to " + frame_id);
    return CameraLookingAlongX();
  });
  const auto info = Info(640, 480, 500, 500, 319.5, 239.5);
  auto boxes = boost::make_shared<darknet_ros_msgs::BoundingBoxes>();
  boxes->image_header.stamp = image_->header.stamp;
  boxes->bounding_boxes = {Box("apple", 0.87, 300, 200, 339, 239)};
  EXPECT_TRUE(p.OnBoxes(boxes, 0.0).empty());  // its frame has not come yet
  auto out = p.OnDepth(image_, info, 0.01);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].header.frame_id, cfg.frames.map);
  ASSERT_EQ(out[0].detections.size(), 1u);
  EXPECT_NEAR(out[0].detections[0].pose.pose.position.x, 2.5, kEps);  // as ConvertBox above
  EXPECT_NEAR(out[0].detections[0].pose.pose.position.z, 3.06, kEps);

  tf_known = false;
  auto later = boost::make_shared<sensor_msgs::Image>(*image_);
  later->header.stamp = ros::Time(101, 0);
  auto boxes2 = boost::make_shared<darknet_ros_msgs::BoundingBoxes>(*boxes);
  boxes2->image_header.stamp = later->header.stamp;
  EXPECT_TRUE(p.OnDepth(later, info, 0.02).empty());
  EXPECT_TRUE(p.OnBoxes(boxes2, 0.03).empty());        // paired, but no tf: dropped
  EXPECT_TRUE(p.OnDepth(image_, info, 0.04).empty());  // older than the newest frame

  darknet_ros_msgs::ObjectCount none, three;
  none.header.stamp = ros::Time(102, 0);
  three.count = 3;
  EXPECT_TRUE(p.OnCount(three, ros::Time(103, 0)).empty());
  out = p.OnCount(none, ros::Time(103, 0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].header.stamp, ros::Time(102, 0));
  EXPECT_TRUE(out[0].detections.empty());
  EXPECT_EQ(p.stats().Summary(),
            "2 depth frames, 2 box sets -> 2 arrays (1 detections, 1 empty from ObjectCount); "
            "dropped: depth_out_of_order=1 no_tf=1; unknown classes: none");
}

}  // namespace
}  // namespace coco::ros1_bridge
