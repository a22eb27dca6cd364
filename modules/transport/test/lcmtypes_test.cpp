// Round-trips every coco_lcm type and checks that truncated and wrong-type buffers fail to
// decode cleanly (negative return, no crash).
#include <gtest/gtest.h>

#include <vector>

#include "coco_lcm/action_command_t.hpp"
#include "coco_lcm/action_status_t.hpp"
#include "coco_lcm/belief_t.hpp"
#include "coco_lcm/box_t.hpp"
#include "coco_lcm/camera_t.hpp"
#include "coco_lcm/detect_record_t.hpp"
#include "coco_lcm/detection_t.hpp"
#include "coco_lcm/episode_report_t.hpp"
#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/llm_request_t.hpp"
#include "coco_lcm/memory_command_t.hpp"
#include "coco_lcm/memory_t.hpp"
#include "coco_lcm/object_belief_t.hpp"
#include "coco_lcm/observation_t.hpp"
#include "coco_lcm/particle_t.hpp"
#include "coco_lcm/plan_request_t.hpp"
#include "coco_lcm/plan_t.hpp"
#include "coco_lcm/robot_state_t.hpp"
#include "coco_lcm/room_t.hpp"
#include "coco_lcm/sim_scenario_t.hpp"
#include "coco_lcm/surface_t.hpp"
#include "coco_lcm/task_t.hpp"
#include "coco_lcm/world_layout_t.hpp"

namespace {

template <class T>
std::vector<uint8_t> Encode(const T& m) {
  std::vector<uint8_t> buf(m.getEncodedSize());
  EXPECT_EQ(m.encode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  return buf;
}

// Encode, decode, re-encode: identical bytes. Then: every strict prefix fails to decode,
// and a flipped fingerprint byte fails to decode.
template <class T>
void CheckRoundTrip(const T& m) {
  SCOPED_TRACE(T::getTypeName());
  const std::vector<uint8_t> buf = Encode(m);
  T back;
  ASSERT_EQ(back.decode(buf.data(), 0, static_cast<int>(buf.size())), static_cast<int>(buf.size()));
  EXPECT_EQ(Encode(back), buf);
  for (size_t n = 0; n < buf.size(); n += std::max<size_t>(1, buf.size() / 64)) {
    T t;
    EXPECT_LT(t.decode(buf.data(), 0, static_cast<int>(n)), 0) << "prefix " << n;
  }
  std::vector<uint8_t> bad = buf;
  bad[0] ^= 0x5a;
  T t;
  EXPECT_LT(t.decode(bad.data(), 0, static_cast<int>(bad.size())), 0);
}

coco_lcm::box_t Box(const std::string& name) {
  coco_lcm::box_t b;
  b.name = name;
  for (int i = 0; i < 3; ++i) {
    b.center[i] = 1.5 * i;
    b.half_extents[i] = 0.1 + i;
  }
  b.yaw = 0.25;
  return b;
}

coco_lcm::robot_state_t Robot() {
  coco_lcm::robot_state_t r;
  r.utime = 42;
  r.frame = "map";
  r.base[0] = 1;
  r.base[1] = 2;
  r.base[2] = 0.5;
  r.head_pan = 0.1;
  r.head_tilt = -0.4;
  r.held_object = "apple";
  return r;
}

coco_lcm::action_command_t Command() {
  coco_lcm::action_command_t c;
  c.utime = 7;
  c.command_id = 3;
  c.kind = coco_lcm::action_command_t::MOVE_BASE;
  c.object = "apple";
  c.surface = "table";
  c.room = "kitchen";
  c.num_waypoints = 2;
  c.path = {{0, 0, 0}, {1, 1, 0.5}};
  c.head[0] = 0.2;
  c.target[2] = 0.8;
  c.cost = 2.5;
  c.belief = 0.4;
  c.timeout_s = 30;
  return c;
}

TEST(LcmTypes, ElementTypes) {
  CheckRoundTrip(Box("wall_1"));
  coco_lcm::room_t room;
  room.name = "kitchen";
  room.type = "kitchen";
  room.max_xy[0] = 4;
  CheckRoundTrip(room);
  coco_lcm::surface_t s;
  s.name = "table";
  s.type = "table";
  s.room = "kitchen";
  s.box = Box("table");
  CheckRoundTrip(s);
  coco_lcm::camera_t cam;
  cam.hfov = 1.0;
  cam.max_range = 3.5;
  CheckRoundTrip(cam);
  coco_lcm::detection_t d;
  d.object_class = "banana";
  d.object_id = "banana_1";
  d.confidence = 0.9f;
  d.surface = "table";
  CheckRoundTrip(d);
  coco_lcm::particle_t p;
  p.surface = 2;
  p.weight = 0.5f;
  CheckRoundTrip(p);
  coco_lcm::detect_record_t r;
  r.object = "apple";
  r.num_co_detected = 1;
  r.co_detected = {"banana"};
  CheckRoundTrip(r);
}

TEST(LcmTypes, WorldAndRobot) {
  coco_lcm::world_layout_t w;
  w.utime = 1;
  w.frame = "map";
  w.name = "apartment";
  w.num_rooms = 1;
  w.rooms.resize(1);
  w.rooms[0].name = "kitchen";
  w.num_surfaces = 1;
  w.surfaces.resize(1);
  w.surfaces[0].box = Box("table");
  w.num_walls = 2;
  w.walls = {Box("w0"), Box("w1")};
  w.num_obstacles = 1;
  w.obstacles = {Box("o")};
  w.num_classes = 2;
  w.object_classes = {"apple", "banana"};
  CheckRoundTrip(w);
  CheckRoundTrip(Robot());
}

TEST(LcmTypes, ActionsAndObservation) {
  CheckRoundTrip(Command());
  coco_lcm::action_status_t st;
  st.utime = 9;
  st.command_id = 3;
  st.kind = coco_lcm::action_command_t::DETECT;
  st.outcome = coco_lcm::action_status_t::FAILED;
  st.reason = "path collides";
  st.duration_s = 4.5;
  CheckRoundTrip(st);
  coco_lcm::observation_t o;
  o.utime = 11;
  o.command_id = 3;
  o.frame = "map";
  o.camera.hfov = 1.0;
  o.looked_at_surface = "table";
  o.num_detections = 2;
  o.detections.resize(2);
  o.detections[0].object_class = "banana";
  o.detections[1].object_class = "apple";
  CheckRoundTrip(o);
}

TEST(LcmTypes, BeliefAndPlans) {
  coco_lcm::object_belief_t ob;
  ob.object = "apple";
  ob.num_rooms = 2;
  ob.rooms = {"living_room", "kitchen"};
  ob.room_prob = {0.3, 0.7};
  ob.num_surfaces = 3;
  ob.surfaces = {"coffee_table", "bench", "table"};
  ob.surface_room = {0, 0, 1};
  ob.surface_prob_given_room = {0.5, 0.5, 1.0};
  ob.surface_visibility = {0, 0, 0.4};
  ob.num_particles = 1;
  ob.particles.resize(1);
  ob.particles[0].weight = 1.0f;
  ob.found = true;
  ob.found_surface = "table";
  CheckRoundTrip(ob);
  coco_lcm::belief_t b;
  b.utime = 5;
  b.seq = 17;
  b.method = "mcqa_comodel";
  b.last_command_id = 0;
  b.num_objects = 1;
  b.objects = {ob};
  b.num_occluders = 0;  // was left uninitialised: the round trip depended on stack garbage
  CheckRoundTrip(b);
  coco_lcm::plan_request_t rq;
  rq.utime = 3;
  rq.request_id = 8;
  rq.target_object = "apple";
  rq.goal_surface = "coffee_table";
  rq.robot = Robot();
  rq.time_budget_s = 5;
  rq.seed = 99;
  CheckRoundTrip(rq);
  coco_lcm::plan_t pl;
  pl.utime = 4;
  pl.request_id = 8;
  pl.status = coco_lcm::plan_t::SOLVED;
  pl.cost = 3.3;
  pl.num_actions = 2;
  pl.actions = {Command(), Command()};
  CheckRoundTrip(pl);
}

TEST(LcmTypes, Memory) {
  coco_lcm::memory_t m;
  m.utime = 1;
  m.layout = "apartment";
  m.entries = 3;
  m.bytes = 100;
  m.move_rate_per_h = 0.1;
  m.num_objects = 1;
  m.objects.resize(1);
  m.objects[0].object_class = "mug";
  m.objects[0].surface = "table";
  m.objects[0].p_there = 0.5;
  CheckRoundTrip(m);
  coco_lcm::memory_command_t c;
  c.utime = 1;
  c.command = coco_lcm::memory_command_t::FORGET;
  c.reason = "test";
  CheckRoundTrip(c);
}

TEST(LcmTypes, LlmEpisodeTaskHeartbeat) {
  coco_lcm::llm_request_t rq;
  rq.utime = 1;
  rq.request_id = 2;
  rq.requester = "coco_estimator";
  rq.kind = coco_lcm::llm_request_t::PRIOR_ROOM;
  rq.object = "apple";
  rq.num_options = 2;
  rq.options = {"kitchen", "bathroom"};
  rq.context = "{}";
  CheckRoundTrip(rq);
  coco_lcm::llm_reply_t rp;
  rp.utime = 1;
  rp.request_id = 2;
  rp.kind = rq.kind;
  rp.status = coco_lcm::llm_reply_t::FALLBACK;
  rp.reason = "server down";
  rp.num_options = 2;
  rp.options = rq.options;
  rp.distribution = {0.5, 0.5};
  rp.num_values = 3;
  rp.vector = {0.1f, 0.2f, 0.3f};
  CheckRoundTrip(rp);
  coco_lcm::episode_report_t er;
  er.utime = 1;
  er.episode_id = "ep1";
  er.success = true;
  er.replans = 1;
  er.num_detects = 1;
  er.detects.resize(1);
  er.detects[0].object = "apple";
  er.num_fallbacks = 1;
  er.fallbacks = {"prior: server down"};
  CheckRoundTrip(er);
  coco_lcm::task_t t;
  t.utime = 1;
  t.episode_id = "ep1";
  t.target_object = "apple";
  t.goal_surface = "coffee_table";
  CheckRoundTrip(t);
  coco_lcm::heartbeat_t hb;
  hb.utime = 1;
  hb.process = "coco_sim";
  hb.pid = 123;
  hb.status = "ok";
  CheckRoundTrip(hb);
  coco_lcm::sim_scenario_t sc;
  sc.utime = 1;
  sc.request_id = 7;
  sc.layout_path = "build/state/soak/households/h000.yaml";
  sc.status = coco_lcm::sim_scenario_t::LOADED;
  sc.layout_name = "h000";
  CheckRoundTrip(sc);
}

// Regressions found by tests/fuzz/fuzz_lcm_decode: lcmtypes/harden_decode.sh rejects these.
TEST(LcmTypes, NegativeCountAndZeroStringLengthFailCleanly) {
  coco_lcm::task_t t;
  t.episode_id = "e";
  std::vector<uint8_t> buf = Encode(t);
  // Layout: 8-byte fingerprint, 8-byte utime, then episode_id's int32 length (big endian).
  buf[16] = buf[17] = buf[18] = buf[19] = 0;
  coco_lcm::task_t back;
  EXPECT_LT(back.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
  coco_lcm::llm_request_t rq;
  rq.num_options = 1;
  rq.options = {"kitchen"};
  std::vector<uint8_t> b2 = Encode(rq);
  // Find the num_options field (value 1 followed by the string length 8) and make it -1.
  bool patched = false;
  for (size_t i = 8; i + 8 <= b2.size(); ++i) {
    if (b2[i] == 0 && b2[i + 1] == 0 && b2[i + 2] == 0 && b2[i + 3] == 1 && b2[i + 7] == 8) {
      b2[i] = b2[i + 1] = b2[i + 2] = b2[i + 3] = 0xff;
      patched = true;
      break;
    }
  }
  ASSERT_TRUE(patched);
  coco_lcm::llm_request_t back2;
  EXPECT_LT(back2.decode(b2.data(), 0, static_cast<int>(b2.size())), 0);
}

TEST(LcmTypes, WrongTypeFailsToDecode) {
  coco_lcm::heartbeat_t hb;
  hb.process = "x";
  const std::vector<uint8_t> buf = Encode(hb);
  coco_lcm::task_t t;
  EXPECT_LT(t.decode(buf.data(), 0, static_cast<int>(buf.size())), 0);
}

}  // namespace
