// The Sec. IV-B scene (config/scenarios/hsr_apartment.yaml) with real Bullet ray casts: the
// apple is hidden from the natural first viewpoint and visible from the far side.
#include <gtest/gtest.h>

#include <string>

#include "coco/core/household.h"
#include "coco/simulator/simulator.h"

namespace coco::sim {
namespace {

const std::string kPath = std::string(COCO_SOURCE_DIR) + "/config/scenarios/hsr_apartment.yaml";

core::Action LookAt(const core::CameraConfig& cam, const core::Pose2& base,
                    const Eigen::Vector3d& target) {
  core::Action a;
  a.kind = core::ActionKind::kDetect;
  a.object = "apple";
  a.surface = "table";
  a.room = "kitchen";
  core::AimHead(cam, base, cam.min_height_m, target, &a.head_pan, &a.head_tilt);
  return a;
}

bool Detected(const core::Observation& o, const std::string& cls) {
  for (const auto& d : o.detections)
    if (d.object_class == cls) return true;
  return false;
}

TEST(HsrApartment, LayoutMatchesThePaper) {
  const core::Household h = core::LoadLayout(kPath);
  ASSERT_EQ(h.rooms.size(), 2u);
  ASSERT_EQ(h.surfaces.size(), 3u);
  EXPECT_EQ(h.surfaces[h.SurfaceIndex("table")].room, "kitchen");
  EXPECT_EQ(h.surfaces[h.SurfaceIndex("bench")].room, "living_room");
  EXPECT_EQ(h.task.target, "apple");
  EXPECT_EQ(h.task.goal_surface, "coffee_table");
  EXPECT_EQ(h.RoomAt(h.robot_start.xy()), h.RoomIndex("living_room"));
  EXPECT_EQ(h.objects.size(), 5u);
}

TEST(HsrApartment, AppleHiddenFromTheDoorwaySideVisibleFromTheFarSide) {
  const core::Household h = core::LoadLayout(kPath);
  SimConfig cfg;
  cfg.detect_pose_sigma_m = 0.0;
  const core::CameraConfig cam;
  Simulator sim(h, cfg, cam, core::RobotConfig{}, 1);
  const Eigen::Vector3d table_top(7.2, 2.0, 0.75);

  // Natural view: entered through the doorway, base 1.2 m from the table centre, facing it.
  core::RobotState s;
  s.base = {6.0, 2.0, 0.0};
  ASSERT_FALSE(sim.BaseCollides(s.base));
  sim.set_state(s);
  auto r = sim.Execute(LookAt(cam, s.base, table_top));
  ASSERT_TRUE(r.observation.has_value());
  EXPECT_EQ(r.result.outcome, core::ActionOutcome::kSucceeded)
      << r.result.reason;  // a look, even if a miss
  EXPECT_FALSE(Detected(*r.observation, "apple"));
  EXPECT_TRUE(Detected(*r.observation, "banana"));
  EXPECT_TRUE(Detected(*r.observation, "cereal_box"));
  EXPECT_LT(sim.ObjectVisibleFraction("apple"), 0.3);

  // Far side of the table, looking back at the apple.
  s.base = {8.4, 2.0, core::kPi};
  ASSERT_FALSE(sim.BaseCollides(s.base));
  sim.set_state(s);
  r = sim.Execute(LookAt(cam, s.base, Eigen::Vector3d(7.45, 2.0, 0.79)));
  EXPECT_EQ(r.result.outcome, core::ActionOutcome::kSucceeded) << r.result.reason;
  EXPECT_TRUE(Detected(*r.observation, "apple"));
  EXPECT_GT(sim.ObjectVisibleFraction("apple"), 0.9);
}

TEST(HsrApartment, OcclusionIsCausedByTheBoxes) {
  // Without the cracker and cereal boxes the same natural view sees the apple: the test
  // above fails for the right reason.
  core::Household h = core::LoadLayout(kPath);
  std::vector<core::ObjectPlacement> kept;
  for (const auto& o : h.objects)
    if (o.cls != "cracker_box" && o.cls != "cereal_box") kept.push_back(o);
  h.objects = kept;
  const core::CameraConfig cam;
  Simulator sim(h, SimConfig{}, cam, core::RobotConfig{}, 1);
  core::RobotState s;
  s.base = {6.0, 2.0, 0.0};
  sim.set_state(s);
  const auto r = sim.Execute(LookAt(cam, s.base, Eigen::Vector3d(7.2, 2.0, 0.75)));
  EXPECT_TRUE(Detected(*r.observation, "apple"));
}

}  // namespace
}  // namespace coco::sim
