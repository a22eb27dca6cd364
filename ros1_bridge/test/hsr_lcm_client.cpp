// coco_hsr_lcm_client: drives a robot process (coco_ros1_bridge or coco_sim) over LCM the way
// the executor does, for scripted tests. One command per run; prints one line per message:
//
//   world name=hsr_apartment rooms=2 surfaces=3 classes=5
//   state_before_status x=6.000 ... (the last state received before the final status)
//   state x=6.000 y=2.000 yaw=0.000 pan=0.000 tilt=-0.255 held=
//   status id=3 kind=3 outcome=succeeded duration_s=1.52 reason=
//   observation id=3 surface=table detections=1 camera=6.050,2.000,1.100 yaw=0.000 pitch=-0.255
//   detection class=banana id=banana conf=0.90 pos=7.300,2.450,0.770 surface=table
//
// Exit 0 iff the final outcome equals --expect (default succeeded); 2 on timeout.
//
//   coco_hsr_lcm_client wait-world | wait-state
//   coco_hsr_lcm_client move-base --id 1 --to 6,2,0 [--via 5,2,0]...
//   coco_hsr_lcm_client move-head --id 2 --pan 0.3 --tilt -0.4 [--height 1.35]
//   coco_hsr_lcm_client detect --id 3 --aim 7.2,2,0.75 --surface table
//   coco_hsr_lcm_client pick --id 4 --object banana --surface table
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"

#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include "coco/core/camera.h"
#include "coco/core/util.h"
#include "coco/transport/bus.h"
#include "coco/transport/channels.h"
#include "coco/transport/codec.h"

namespace {

using namespace coco;

std::vector<double> ParseNumbers(const std::string& s, size_t n, const std::string& flag) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) v.push_back(std::stod(item));
  if (v.size() != n) {
    throw std::invalid_argument(flag + " expects " + std::to_string(n) +
                                " comma-separated numbers, got '" + s + "'");
  }
  return v;
}

const char* OutcomeName(int8_t o) {
  switch (o) {
    case 1:
      return "running";
    case 2:
      return "succeeded";
    case 3:
      return "failed";
    case 4:
      return "preempted";
    case 5:
      return "rejected";
  }
  return "unknown";
}

void PrintState(const coco_lcm::robot_state_t& s, const char* what = "state") {
  std::printf("%s x=%.3f y=%.3f yaw=%.3f pan=%.3f tilt=%.3f height=%.3f held=%s\n", what, s.base[0],
              s.base[1], s.base[2], s.head_pan, s.head_tilt, s.head_height, s.held_object.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_hsr_lcm_client: send one action command over LCM and report the result"};
  std::string mode, url, to, aim, object, surface, room, expect = "succeeded";
  std::vector<std::string> via;
  int64_t id = 1;
  double pan = 0, tilt = 0, height = 0, timeout = 30, cmd_timeout = 0;
  bool no_wait = false;
  app.add_option("mode", mode, "wait-world, wait-state, move-base, move-head, detect, pick, place")
      ->required()
      ->check(CLI::IsMember(
          {"wait-world", "wait-state", "move-base", "move-head", "detect", "pick", "place"}));
  app.add_option("--url", url, "LCM URL (default: $LCM_DEFAULT_URL)");
  app.add_option("--id", id, "command_id (> 0)");
  app.add_option("--to", to, "move-base goal x,y,yaw (path starts at the current pose)");
  app.add_option("--via", via, "move-base intermediate waypoint x,y,yaw (repeatable)");
  app.add_option("--pan", pan, "head pan [rad]");
  app.add_option("--height", height, "move-head/detect: camera height [m] (0 = keep)");
  app.add_option("--tilt", tilt, "head tilt [rad]");
  app.add_option("--aim", aim, "detect/move-head: aim the camera at x,y,z (default camera config)");
  app.add_option("--object", object, "object of the action");
  app.add_option("--surface", surface, "surface of the action");
  app.add_option("--room", room, "room of the surface");
  app.add_option("--cmd-timeout", cmd_timeout, "timeout_s field of the command [s] (0 = default)");
  app.add_option("--timeout", timeout, "give up waiting after [s]");
  app.add_option("--expect", expect, "expected final outcome")
      ->check(CLI::IsMember({"succeeded", "failed", "preempted", "rejected"}));
  app.add_flag("--no-wait", no_wait, "send, wait for RUNNING (or any status) and exit 0");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    core::InitLogging("coco_hsr_lcm_client", "warn");  // logs on stderr; stdout is the report
    transport::Bus bus(url);
    std::optional<coco_lcm::robot_state_t> state;
    std::optional<coco_lcm::action_status_t> final_status;
    bool running = false, world = false;
    bus.Subscribe<coco_lcm::robot_state_t>(transport::kRobotState,
                                           [&](const coco_lcm::robot_state_t& m) { state = m; });
    using coco_lcm::action_status_t;
    using coco_lcm::observation_t;
    using coco_lcm::world_layout_t;
    bus.Subscribe<world_layout_t>(transport::kWorld, [&](const world_layout_t& m) {
      if (mode == "wait-world" && !world) {
        std::printf("world name=%s rooms=%d surfaces=%d classes=%d\n", m.name.c_str(), m.num_rooms,
                    m.num_surfaces, m.num_classes);
      }
      world = true;
    });
    bus.Subscribe<action_status_t>(transport::kActionStatus, [&](const action_status_t& m) {
      if (m.command_id != id) return;
      std::printf("status id=%lld kind=%d outcome=%s duration_s=%.2f reason=%s\n",
                  static_cast<long long>(m.command_id), m.kind, OutcomeName(m.outcome),
                  m.duration_s, m.reason.c_str());
      std::fflush(stdout);
      if (m.outcome == coco_lcm::action_status_t::RUNNING) {
        running = true;
      } else {
        final_status = m;
        // The executor plans from the state it holds now: it must be the post-action state.
        if (state) PrintState(*state, "state_before_status");
      }
    });
    bus.Subscribe<observation_t>(transport::kObservation, [&](const observation_t& m) {
      if (m.command_id != id) return;
      std::printf(
          "observation id=%lld surface=%s detections=%d camera=%.3f,%.3f,%.3f "
          "yaw=%.3f pitch=%.3f\n",
          static_cast<long long>(m.command_id), m.looked_at_surface.c_str(), m.num_detections,
          m.camera.position[0], m.camera.position[1], m.camera.position[2], m.camera.yaw,
          m.camera.pitch);
      for (const auto& d : m.detections) {
        std::printf("detection class=%s id=%s conf=%.2f pos=%.3f,%.3f,%.3f surface=%s\n",
                    d.object_class.c_str(), d.object_id.c_str(), d.confidence, d.position[0],
                    d.position[1], d.position[2], d.surface.c_str());
      }
    });
    const double t0 = core::MonotonicSeconds();
    auto pump_until = [&](const std::function<bool()>& done) {
      while (!done()) {
        if (core::MonotonicSeconds() - t0 > timeout) return false;
        bus.Handle(50);
      }
      return true;
    };
    if (mode == "wait-world") {
      if (!pump_until([&] { return world; })) return 2;
      return 0;
    }
    // Every command needs the robot's current pose (path start, aiming).
    const bool need_state = mode != "move-head" || !aim.empty();
    if (mode == "wait-state" || need_state) {
      if (!pump_until([&] { return state.has_value(); })) {
        std::printf("timeout: no %s within %.1f s\n", transport::kRobotState, timeout);
        return 2;
      }
      if (mode == "wait-state") {
        PrintState(*state);
        return 0;
      }
    }
    core::Action a;
    a.object = object;
    a.surface = surface;
    a.room = room;
    a.timeout_s = cmd_timeout;
    a.head_pan = pan;
    a.head_tilt = tilt;
    a.head_height_m = height;
    if (mode == "move-base") {
      a.kind = core::ActionKind::kMoveBase;
      a.path.push_back({state->base[0], state->base[1], state->base[2]});
      for (const auto& v : via) {
        auto p = ParseNumbers(v, 3, "--via");
        a.path.push_back({p[0], p[1], p[2]});
      }
      auto p = ParseNumbers(to, 3, "--to");
      a.path.push_back({p[0], p[1], p[2]});
    } else if (mode == "move-head") {
      a.kind = core::ActionKind::kMoveHead;
    } else if (mode == "detect") {
      a.kind = core::ActionKind::kDetect;
    } else if (mode == "pick") {
      a.kind = core::ActionKind::kPick;
    } else {
      a.kind = core::ActionKind::kPlace;
    }
    if (!aim.empty()) {
      auto p = ParseNumbers(aim, 3, "--aim");
      a.target = {p[0], p[1], p[2]};
      core::AimHead(core::CameraConfig{}, {state->base[0], state->base[1], state->base[2]},
                    height > 0 ? height : state->head_height, a.target, &a.head_pan, &a.head_tilt);
    }
    bus.Publish(transport::kActionCommand, transport::EncodeAction(a, id, core::NowUtime()));
    if (no_wait) {
      return pump_until([&] { return running || final_status.has_value(); }) ? 0 : 2;
    }
    if (!pump_until([&] { return final_status.has_value(); })) {
      std::printf("timeout: no final status for command %lld within %.1f s\n",
                  static_cast<long long>(id), timeout);
      return 2;
    }
    // Let a detect's observation (published just before its status) and a fresh state arrive.
    state.reset();
    pump_until([&] { return state.has_value(); });
    if (state) PrintState(*state);
    return OutcomeName(final_status->outcome) == expect ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "coco_hsr_lcm_client: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
