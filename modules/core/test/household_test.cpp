#include "coco/core/household.h"

#include <gtest/gtest.h>

namespace coco::core {
namespace {

const char* kLayout = R"(name: tiny
robot_start: [1.0, 1.0, 0.0]
object_classes: [apple, banana]
task: {target: apple, goal_surface: coffee_table}
rooms:
  - {name: living_room, min: [0, 0], max: [4, 4]}
  - {name: kitchen, min: [4, 0], max: [8, 4]}
surfaces:
  - {name: coffee_table, room: living_room, center: [2, 2], size: [1.0, 0.6, 0.45]}
  - {name: table, room: kitchen, center: [6, 2], size: [1.2, 0.8, 0.75], yaw: 0.5}
walls:
  - {from: [4, 0], to: [4, 1.5]}
obstacles:
  - {name: box1, center: [6, 2, 0.85], size: [0.2, 0.1, 0.2]}
objects:
  - {name: apple, class: apple, surface: table, position: [6.2, 2.1, 0.79]}
)";

TEST(Household, ParsesLayout) {
  ConfigReader r = ConfigReader::FromString(kLayout, "tiny.yaml");
  Household h = ParseLayout(r);
  ASSERT_EQ(h.rooms.size(), 2u);
  ASSERT_EQ(h.surfaces.size(), 2u);
  EXPECT_EQ(h.RoomOfSurface(1), 1);
  EXPECT_DOUBLE_EQ(h.surfaces[1].box.TopZ(), 0.75);
  EXPECT_EQ(h.SurfacesInRoom(0), std::vector<int>{0});
  EXPECT_EQ(h.RoomAt({5, 1}), 1);
  ASSERT_EQ(h.walls.size(), 1u);
  EXPECT_NEAR(h.walls[0].half.x(), 0.75, 1e-12);
  EXPECT_TRUE(h.KnownLayout().objects.empty());
}

TEST(Household, RoundTripsThroughYaml) {
  ConfigReader r = ConfigReader::FromString(kLayout, "tiny.yaml");
  Household h = ParseLayout(r);
  ConfigReader r2 = ConfigReader::FromString(LayoutToYaml(h), "round.yaml");
  Household h2 = ParseLayout(r2);
  EXPECT_EQ(LayoutToYaml(h), LayoutToYaml(h2));
  EXPECT_NEAR(h2.walls[0].center.y(), 0.75, 1e-9);
  EXPECT_NEAR(h2.surfaces[1].box.yaw, 0.5, 1e-12);
}

TEST(Household, SeedAbove2To63RoundTripsExactly) {
  // Generator seeds are DeriveSeed outputs (any uint64); episodes.csv row 6r12s
  // 13993675533462999173 used to come back as 9223372036854775807.
  ConfigReader r = ConfigReader::FromString(kLayout, "tiny.yaml");
  Household h = ParseLayout(r);
  h.seed = 13993675533462999173ull;
  ConfigReader r2 = ConfigReader::FromString(LayoutToYaml(h), "round.yaml");
  EXPECT_EQ(ParseLayout(r2).seed, 13993675533462999173ull);
}

TEST(Household, BadReferenceNamesTheFile) {
  std::string bad = kLayout;
  bad.replace(bad.find("room: kitchen"), 13, "room: kitchn");
  ConfigReader r = ConfigReader::FromString(bad, "tiny.yaml");
  try {
    ParseLayout(r);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_STREQ(e.what(), "tiny.yaml: surface 'table': room 'kitchn' is not defined");
  }
}

TEST(Household, BoxContainment) {
  Box b;
  b.center = {1, 1, 0.5};
  b.half = {1, 0.1, 0.5};
  b.yaw = kPi / 2;
  EXPECT_TRUE(b.Contains({1.05, 1.9, 0.5}));
  EXPECT_FALSE(b.Contains({1.9, 1.05, 0.5}));
}

}  // namespace
}  // namespace coco::core
