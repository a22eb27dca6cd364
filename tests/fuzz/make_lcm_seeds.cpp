// Writes one encoded message of each coco_lcm type into DIR (the LCM fuzzer's seeds).
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "coco/transport/codec.h"
#include "coco_lcm/heartbeat_t.hpp"
#include "coco_lcm/llm_reply_t.hpp"
#include "coco_lcm/llm_request_t.hpp"
#include "coco_lcm/task_t.hpp"

template <class Msg>
void Write(const std::string& dir, const std::string& name, const Msg& m) {
  std::vector<char> buf(m.getEncodedSize());
  m.encode(buf.data(), 0, static_cast<int>(buf.size()));
  std::ofstream(dir + "/" + name, std::ios::binary)
      .write(buf.data(), static_cast<std::streamsize>(buf.size()));
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_lcm_seeds DIR\n");
    return 2;
  }
  const std::string dir = argv[1];
  using namespace coco;
  core::ConfigReader r = core::ConfigReader::FromString(R"(name: seed
object_classes: [apple]
rooms: [{name: kitchen, min: [0, 0], max: [4, 4]}]
surfaces: [{name: table, room: kitchen, center: [2, 2], size: [1, 1, 0.7]}]
walls: [{from: [0, 0], to: [4, 0]}]
)",
                                                        "seed.yaml");
  const core::Household h = core::ParseLayout(r);
  Write(dir, "world", transport::EncodeWorld(h, 1));
  core::RobotState rs;
  Write(dir, "robot_state", transport::EncodeRobotState(rs, 1));
  core::Action a;
  a.path = {{0, 0, 0}, {1, 1, 0}};
  Write(dir, "action", transport::EncodeAction(a, 1, 1));
  Write(dir, "status", transport::EncodeActionStatus({}, 1, core::ActionKind::kDetect, 1));
  core::Observation o;
  o.detections.resize(1);
  o.detections[0].object_class = "apple";
  Write(dir, "observation", transport::EncodeObservation(o, core::CameraConfig{}, 1));
  core::PlanRequest pr;
  pr.target_object = "apple";
  pr.goal_surface = "table";
  Write(dir, "plan_request", transport::EncodePlanRequest(pr, 1));
  core::Plan p;
  p.status = core::PlanStatus::kSolved;
  p.actions = {a};
  Write(dir, "plan", transport::EncodePlan(p, 1));
  core::EpisodeReport er;
  er.detects.resize(1);
  Write(dir, "report", transport::EncodeEpisodeReport(er, 1));
  core::BeliefState b;
  core::ObjectBelief ob;
  ob.object = "apple";
  ob.room_prob = {1.0};
  ob.surface_given_room = {1.0};
  ob.particles = {{{{2, 2, 0.7}, 1.0}}};
  b.objects = {ob};
  Write(dir, "belief", transport::EncodeBelief(b, h, 1));
  coco_lcm::llm_request_t q{};
  q.num_options = 1;
  q.options = {"kitchen"};
  Write(dir, "llm_request", q);
  coco_lcm::llm_reply_t y{};  // value-initialised: LCM leaves counts uninitialised otherwise
  y.num_options = 1;
  y.options = {"kitchen"};
  y.distribution = {1.0};
  Write(dir, "llm_reply", y);
  coco_lcm::task_t t{};
  Write(dir, "task", t);
  coco_lcm::heartbeat_t hb{};
  Write(dir, "heartbeat", hb);
  return 0;
}
