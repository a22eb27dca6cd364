#include "coco/transport/codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace coco::transport {
namespace {

core::Household Tiny() {
  core::ConfigReader r = core::ConfigReader::FromString(R"(name: tiny
object_classes: [apple, banana]
rooms:
  - {name: living_room, min: [0, 0], max: [4, 4]}
  - {name: kitchen, min: [4, 0], max: [8, 4]}
surfaces:
  - {name: coffee_table, room: living_room, center: [2, 2], size: [1.0, 0.6, 0.45]}
  - {name: bench, room: living_room, center: [1, 3.5], size: [1.2, 0.4, 0.45]}
  - {name: table, room: kitchen, center: [6, 2], size: [1.2, 0.8, 0.75], yaw: 0.5}
walls:
  - {from: [4, 0], to: [4, 1.5]}
obstacles:
  - {name: box1, center: [6, 2, 0.85], size: [0.2, 0.1, 0.2]}
objects:
  - {name: apple, surface: table, position: [6.2, 2.1, 0.79]}
)",
                                                        "tiny.yaml");
  return core::ParseLayout(r);
}

TEST(Codec, WorldRoundTripDropsGroundTruth) {
  const core::Household h = Tiny();
  const core::Household back = DecodeWorld(EncodeWorld(h, 1));
  EXPECT_TRUE(back.objects.empty());
  EXPECT_EQ(core::LayoutToYaml(back), core::LayoutToYaml(h.KnownLayout()));
}

TEST(Codec, WorldWithDanglingRoomIsRejectedNamingIt) {
  auto m = EncodeWorld(Tiny(), 1);
  m.surfaces[2].room = "garage";
  try {
    DecodeWorld(m);
    FAIL();
  } catch (const InvalidMessage& e) {
    EXPECT_NE(std::string(e.what()).find("room 'garage'"), std::string::npos) << e.what();
  }
}

TEST(Codec, ActionRoundTripAndValidation) {
  core::Action a;
  a.kind = core::ActionKind::kMoveBase;
  a.path = {{0, 0, 0}, {1, 2, 0.5}};
  a.cost = 3.2;
  a.belief = 0.35;
  auto m = EncodeAction(a, 7, 1);
  core::Action b = DecodeAction(m);
  EXPECT_EQ(b.path.size(), 2u);
  EXPECT_DOUBLE_EQ(b.path[1].y, 2.0);
  EXPECT_DOUBLE_EQ(b.belief, 0.35);
  m.kind = 9;
  EXPECT_THROW(DecodeAction(m), InvalidMessage);
  m = EncodeAction(a, 7, 1);
  m.path[1][0] = std::numeric_limits<double>::quiet_NaN();
  try {
    DecodeAction(m);
    FAIL();
  } catch (const InvalidMessage& e) {
    EXPECT_STREQ(e.what(), "field path[1] is not a finite number");
  }
  m = EncodeAction(a, 7, 1);
  m.belief = std::numeric_limits<double>::infinity();
  try {
    DecodeAction(m);
    FAIL();
  } catch (const InvalidMessage& e) {
    EXPECT_STREQ(e.what(), "field belief is not a finite number");
  }
}

TEST(Codec, ObservationRoundTrip) {
  core::Observation o;
  o.command_id = 4;
  o.robot.base = {1, 2, 0.3};
  o.camera.position = {1, 2, 1.1};
  o.looked_at_surface = "table";
  core::Detection d;
  d.object_class = "banana";
  d.position = {6, 2, 0.8};
  d.size = {0.18, 0.06, 0.04};
  d.surface = "table";
  o.detections.push_back(d);
  o.robot.head_height_m = 1.35;
  const core::Observation back = DecodeObservation(EncodeObservation(o, core::CameraConfig{}, 1));
  ASSERT_EQ(back.detections.size(), 1u);
  EXPECT_EQ(back.detections[0].object_id, "banana");
  EXPECT_EQ(back.detections[0].size, d.size);
  EXPECT_EQ(back.looked_at_surface, "table");
  EXPECT_DOUBLE_EQ(back.robot.head_height_m, 1.35);
  auto m = EncodeObservation(o, core::CameraConfig{}, 1);
  m.num_detections = 3;
  EXPECT_THROW(DecodeObservation(m), InvalidMessage);
  m = EncodeObservation(o, core::CameraConfig{}, 1);
  m.detections[0].size[1] = -0.1;
  try {
    DecodeObservation(m);
    FAIL();
  } catch (const InvalidMessage& e) {
    EXPECT_STREQ(e.what(), "field detections[0].size is negative");
  }
  m = EncodeObservation(o, core::CameraConfig{}, 1);
  m.head_height = 0.0;
  EXPECT_THROW(DecodeObservation(m), InvalidMessage);
}

TEST(Codec, MemoryRoundTripAndValidation) {
  core::MemorySummary s;
  s.layout = "apartment";
  s.entries = 12;
  s.bytes = 4096;
  s.move_rate_per_h = 0.12;
  s.move_rate_lo_per_h = 0.05;
  s.move_rate_hi_per_h = 0.3;
  s.objects.push_back({"mug", "table", {7.5, 2.5, 0.74}, 3600.0, 0.83});
  const core::MemorySummary back = DecodeMemory(EncodeMemory(s, 1));
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(back.objects[0].cls, "mug");
  EXPECT_EQ(back.objects[0].position, s.objects[0].position);
  EXPECT_DOUBLE_EQ(back.objects[0].p_there, 0.83);
  EXPECT_EQ(back.entries, 12);
  EXPECT_DOUBLE_EQ(back.move_rate_hi_per_h, 0.3);
  auto m = EncodeMemory(s, 1);
  m.objects[0].p_there = 1.5;
  try {
    DecodeMemory(m);
    FAIL();
  } catch (const InvalidMessage& e) {
    EXPECT_STREQ(e.what(), "field objects[0].p_there is outside [0,1]");
  }
  m = EncodeMemory(s, 1);
  m.num_objects = 2;
  EXPECT_THROW(DecodeMemory(m), InvalidMessage);
  coco_lcm::memory_command_t c;
  c.command = coco_lcm::memory_command_t::FORGET;
  EXPECT_NO_THROW(CheckMemoryCommand(c));
  c.command = 7;
  EXPECT_THROW(CheckMemoryCommand(c), InvalidMessage);
}

// The capture time travels as the message's utime (the household memory orders its looks by
// it).
TEST(Codec, ObservationTimeIsItsUtime) {
  core::Observation o;
  o.camera.position = {1, 2, 1.1};
  EXPECT_DOUBLE_EQ(
      DecodeObservation(EncodeObservation(o, core::CameraConfig{}, 1'700'000'000'250'000)).time_s,
      1'700'000'000.25);
}

TEST(Codec, BeliefRoundTrip) {
  const core::Household h = Tiny();
  core::BeliefState b;
  b.seq = 5;
  b.method = "comodel";
  core::ObjectBelief ob;
  ob.object = "apple";
  ob.room_prob = {0.25, 0.75};
  ob.surface_given_room = {0.5, 0.5, 1.0};
  ob.surface_visibility = {0, 0.3, 0};
  ob.particles.resize(3);
  ob.particles[2] = {{{6, 2, 0.76}, 0.6}, {{6.1, 2, 0.76}, 0.4}};
  ob.found_surface = 2;
  b.objects.push_back(ob);
  core::Box seen;
  seen.name = "detected:cereal_box";
  seen.center = {7.15, 2.1, 0.9};
  seen.half = {0.035, 0.095, 0.15};
  b.occluders.push_back(seen);
  const core::BeliefState back = DecodeBelief(EncodeBelief(b, h, 1), h);
  ASSERT_EQ(back.occluders.size(), 1u);
  EXPECT_EQ(back.occluders[0].name, "detected:cereal_box");
  EXPECT_EQ(back.occluders[0].half, seen.half);
  ASSERT_EQ(back.objects.size(), 1u);
  EXPECT_EQ(back.seq, 5);
  EXPECT_DOUBLE_EQ(back.objects[0].SurfaceJoint(h, 2), 0.75);
  EXPECT_EQ(back.objects[0].particles[2].size(), 2u);
  EXPECT_EQ(back.objects[0].found_surface, 2);
  auto m = EncodeBelief(b, h, 1);
  m.objects[0].rooms[1] = "attic";
  EXPECT_THROW(DecodeBelief(m, h), InvalidMessage);
  m = EncodeBelief(b, h, 1);
  m.occluders[0].half_extents[2] = -1;
  try {
    DecodeBelief(m, h);
    FAIL();
  } catch (const InvalidMessage& e) {
    EXPECT_STREQ(e.what(), "field occluders[0].half_extents is negative");
  }
}

}  // namespace
}  // namespace coco::transport

namespace coco::transport {
namespace {

TEST(Codec, PlanAndReportRoundTrip) {
  core::Plan p;
  p.request_id = 3;
  p.status = core::PlanStatus::kSolved;
  p.cost = 4.5;
  core::Action d;
  d.kind = core::ActionKind::kDetect;
  d.object = "apple";
  d.surface = "table";
  d.cost = 1.5;
  p.actions = {d};
  const core::Plan back = DecodePlan(EncodePlan(p, 1));
  ASSERT_EQ(back.actions.size(), 1u);
  EXPECT_EQ(back.actions[0].kind, core::ActionKind::kDetect);
  EXPECT_EQ(back.status, core::PlanStatus::kSolved);
  core::EpisodeReport r;
  r.success = true;
  r.replans = 2;
  r.detects.push_back({"apple", "table", "kitchen", true, 0.4, {"banana"}});
  const core::EpisodeReport rb = DecodeEpisodeReport(EncodeEpisodeReport(r, 1));
  EXPECT_EQ(rb.replans, 2);
  ASSERT_EQ(rb.detects.size(), 1u);
  EXPECT_EQ(rb.detects[0].co_detected, std::vector<std::string>{"banana"});
  core::PlanRequest q;
  q.target_object = "apple";
  q.goal_surface = "coffee_table";
  auto qm = EncodePlanRequest(q, 1);
  EXPECT_EQ(DecodePlanRequest(qm).goal_surface, "coffee_table");
  qm.goal_surface = "";
  EXPECT_THROW(DecodePlanRequest(qm), InvalidMessage);
}

TEST(Codec, SimScenarioRoundTripAndValidation) {
  SimScenario req;
  req.request_id = 3;
  req.layout_path = "households/h001.yaml";
  const SimScenario back = DecodeSimScenario(EncodeSimScenario(req, 5));
  EXPECT_EQ(back.request_id, 3);
  EXPECT_EQ(back.layout_path, "households/h001.yaml");
  EXPECT_EQ(back.status, SimScenario::Status::kRequest);
  SimScenario ans;
  ans.request_id = 3;
  ans.status = SimScenario::Status::kFailed;
  ans.reason = "cannot read households/h001.yaml";
  const SimScenario a2 = DecodeSimScenario(EncodeSimScenario(ans, 6));
  EXPECT_EQ(a2.status, SimScenario::Status::kFailed);
  EXPECT_EQ(a2.reason, ans.reason);
  coco_lcm::sim_scenario_t bad = EncodeSimScenario(req, 5);
  bad.request_id = 0;
  EXPECT_THROW(DecodeSimScenario(bad), InvalidMessage);
  bad = EncodeSimScenario(req, 5);
  bad.status = 9;
  EXPECT_THROW(DecodeSimScenario(bad), InvalidMessage);
  bad = EncodeSimScenario(req, 5);
  bad.layout_path = "";
  EXPECT_THROW(DecodeSimScenario(bad), InvalidMessage);
}

}  // namespace
}  // namespace coco::transport
