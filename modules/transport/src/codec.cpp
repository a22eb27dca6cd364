// Message codecs (coco/transport/codec.h): the world, the robot's state, its actions and their
// statuses, and observations; the planning messages are in codec_planning.cpp, the services'
// (LLM, memory, episode reports, scenarios) in codec_services.cpp.
#include "coco/transport/codec.h"

#include <algorithm>
#include <cmath>

#include "codec_detail.h"

namespace coco::transport {
namespace detail {

void CheckFinite(double v, const std::string& field) {
  if (!std::isfinite(v)) throw InvalidMessage("field " + field + " is not a finite number");
}

void CheckPositive(double v, const std::string& field) {
  if (!std::isfinite(v) || v <= 0.0)
    throw InvalidMessage("field " + field + " must be a positive number, got " + std::to_string(v));
}

void CheckCount(int32_t n, size_t actual, const std::string& field) {
  if (n < 0 || static_cast<size_t>(n) != actual) {
    throw InvalidMessage("field " + field + " count " + std::to_string(n) + " does not match " +
                         std::to_string(actual) + " elements");
  }
}

coco_lcm::box_t EncodeBox(const core::Box& b) {
  coco_lcm::box_t m;
  m.name = b.name;
  for (int i = 0; i < 3; ++i) {
    m.center[i] = b.center[i];
    m.half_extents[i] = b.half[i];
  }
  m.yaw = b.yaw;
  return m;
}

core::Box DecodeBox(const coco_lcm::box_t& m, const std::string& field) {
  core::Box b;
  b.name = m.name;
  for (int i = 0; i < 3; ++i) {
    CheckFinite(m.center[i], field + ".center");
    CheckFinite(m.half_extents[i], field + ".half_extents");
    if (m.half_extents[i] < 0) throw InvalidMessage("field " + field + ".half_extents is negative");
    b.center[i] = m.center[i];
    b.half[i] = m.half_extents[i];
  }
  CheckFinite(m.yaw, field + ".yaw");
  b.yaw = m.yaw;
  return b;
}

}  // namespace detail

using detail::CheckCount;
using detail::CheckFinite;
using detail::CheckPositive;
using detail::DecodeBox;
using detail::EncodeBox;

coco_lcm::world_layout_t EncodeWorld(const core::Household& h, int64_t utime) {
  coco_lcm::world_layout_t m;
  m.utime = utime;
  m.frame = "map";
  m.name = h.name;
  for (const auto& r : h.rooms) {
    coco_lcm::room_t rm;
    rm.name = r.name;
    rm.type = r.type;
    rm.min_xy[0] = r.bounds.min.x();
    rm.min_xy[1] = r.bounds.min.y();
    rm.max_xy[0] = r.bounds.max.x();
    rm.max_xy[1] = r.bounds.max.y();
    m.rooms.push_back(rm);
  }
  for (const auto& s : h.surfaces) {
    coco_lcm::surface_t sm;
    sm.name = s.name;
    sm.type = s.type;
    sm.room = s.room;
    sm.box = EncodeBox(s.box);
    m.surfaces.push_back(sm);
  }
  for (const auto& w : h.walls) m.walls.push_back(EncodeBox(w));
  for (const auto& o : h.obstacles) m.obstacles.push_back(EncodeBox(o));
  m.object_classes = h.object_classes;
  m.num_rooms = static_cast<int32_t>(m.rooms.size());
  m.num_surfaces = static_cast<int32_t>(m.surfaces.size());
  m.num_walls = static_cast<int32_t>(m.walls.size());
  m.num_obstacles = static_cast<int32_t>(m.obstacles.size());
  m.num_classes = static_cast<int32_t>(m.object_classes.size());
  return m;
}

core::Household DecodeWorld(const coco_lcm::world_layout_t& m) {
  core::Household h;
  h.name = m.name;
  CheckCount(m.num_rooms, m.rooms.size(), "rooms");
  CheckCount(m.num_surfaces, m.surfaces.size(), "surfaces");
  for (size_t i = 0; i < m.rooms.size(); ++i) {
    const auto& rm = m.rooms[i];
    core::Room r;
    r.name = rm.name;
    r.type = rm.type;
    r.bounds.min = {rm.min_xy[0], rm.min_xy[1]};
    r.bounds.max = {rm.max_xy[0], rm.max_xy[1]};
    for (double v : {rm.min_xy[0], rm.min_xy[1], rm.max_xy[0], rm.max_xy[1]})
      CheckFinite(v, "rooms[" + std::to_string(i) + "]");
    h.rooms.push_back(r);
  }
  for (size_t i = 0; i < m.surfaces.size(); ++i) {
    const auto& sm = m.surfaces[i];
    core::Surface s;
    s.name = sm.name;
    s.type = sm.type;
    s.room = sm.room;
    s.box = DecodeBox(sm.box, "surfaces[" + std::to_string(i) + "].box");
    h.surfaces.push_back(s);
  }
  for (size_t i = 0; i < m.walls.size(); ++i)
    h.walls.push_back(DecodeBox(m.walls[i], "walls[" + std::to_string(i) + "]"));
  for (size_t i = 0; i < m.obstacles.size(); ++i)
    h.obstacles.push_back(DecodeBox(m.obstacles[i], "obstacles[" + std::to_string(i) + "]"));
  h.object_classes = m.object_classes;
  try {
    core::ValidateHousehold(h, "world_layout_t");
  } catch (const core::ConfigError& e) {
    throw InvalidMessage(e.what());
  }
  return h;
}

coco_lcm::robot_state_t EncodeRobotState(const core::RobotState& s, int64_t utime) {
  coco_lcm::robot_state_t m;
  m.utime = utime;
  m.frame = "map";
  m.base[0] = s.base.x;
  m.base[1] = s.base.y;
  m.base[2] = s.base.yaw;
  m.head_pan = s.head_pan;
  m.head_tilt = s.head_tilt;
  m.head_height = s.head_height_m;
  m.held_object = s.held_object;
  return m;
}

core::RobotState DecodeRobotState(const coco_lcm::robot_state_t& m) {
  for (int i = 0; i < 3; ++i) CheckFinite(m.base[i], "base");
  CheckFinite(m.head_pan, "head_pan");
  CheckFinite(m.head_tilt, "head_tilt");
  CheckPositive(m.head_height, "head_height");
  core::RobotState s;
  s.base = {m.base[0], m.base[1], m.base[2]};
  s.head_pan = m.head_pan;
  s.head_tilt = m.head_tilt;
  s.head_height_m = m.head_height;
  s.held_object = m.held_object;
  return s;
}

coco_lcm::action_command_t EncodeAction(const core::Action& a, int64_t command_id, int64_t utime) {
  coco_lcm::action_command_t m;
  m.utime = utime;
  m.command_id = command_id;
  m.kind = static_cast<int8_t>(a.kind);
  m.object = a.object;
  m.surface = a.surface;
  m.room = a.room;
  m.num_waypoints = static_cast<int32_t>(a.path.size());
  for (const auto& p : a.path) m.path.push_back({p.x, p.y, p.yaw});
  m.head[0] = a.head_pan;
  m.head[1] = a.head_tilt;
  m.head_height = a.head_height_m;
  for (int i = 0; i < 3; ++i) m.target[i] = a.target[i];
  m.cost = a.cost;
  m.belief = a.belief;
  m.timeout_s = a.timeout_s;
  return m;
}

// The wire values are the action table's (coco/core/actions.h): one definition, checked here
// against the message's constants.
static_assert(static_cast<int>(core::ActionKind::kMoveBase) ==
              coco_lcm::action_command_t::MOVE_BASE);
static_assert(static_cast<int>(core::ActionKind::kMoveHead) ==
              coco_lcm::action_command_t::MOVE_HEAD);
static_assert(static_cast<int>(core::ActionKind::kDetect) == coco_lcm::action_command_t::DETECT);
static_assert(static_cast<int>(core::ActionKind::kPick) == coco_lcm::action_command_t::PICK);
static_assert(static_cast<int>(core::ActionKind::kPlace) == coco_lcm::action_command_t::PLACE);

core::Action DecodeAction(const coco_lcm::action_command_t& m) {
  const core::ActionSpec* spec = core::FindActionByWire(m.kind);
  if (!spec) {
    throw InvalidMessage("field kind has unknown value " + std::to_string(m.kind) +
                         " (not in the action table, coco/core/actions.h)");
  }
  CheckCount(m.num_waypoints, m.path.size(), "path");
  core::Action a;
  a.kind = static_cast<core::ActionKind>(m.kind);
  a.object = m.object;
  a.surface = m.surface;
  a.room = m.room;
  for (size_t i = 0; i < m.path.size(); ++i) {
    for (int j = 0; j < 3; ++j) CheckFinite(m.path[i][j], "path[" + std::to_string(i) + "]");
    a.path.push_back({m.path[i][0], m.path[i][1], m.path[i][2]});
  }
  CheckFinite(m.head[0], "head");
  CheckFinite(m.head[1], "head");
  a.head_pan = m.head[0];
  a.head_tilt = m.head[1];
  CheckFinite(m.head_height, "head_height");
  a.head_height_m = m.head_height;
  for (int i = 0; i < 3; ++i) {
    CheckFinite(m.target[i], "target");
    a.target[i] = m.target[i];
  }
  a.cost = m.cost;
  CheckFinite(m.belief, "belief");
  a.belief = m.belief;
  a.timeout_s = m.timeout_s;
  if (spec->Has(core::kFlagMovesBase) && a.path.empty()) {
    throw InvalidMessage(std::string("field path is empty for ") + spec->name);
  }
  return a;
}

coco_lcm::action_status_t EncodeActionStatus(const core::ActionResult& r, int64_t command_id,
                                             core::ActionKind kind, int64_t utime) {
  coco_lcm::action_status_t m;
  m.utime = utime;
  m.command_id = command_id;
  m.kind = static_cast<int8_t>(kind);
  m.outcome = static_cast<int8_t>(r.outcome);
  m.reason = r.reason;
  m.duration_s = r.duration_s;
  return m;
}

core::ActionResult DecodeActionStatus(const coco_lcm::action_status_t& m) {
  if (m.outcome < 1 || m.outcome > 5) {
    throw InvalidMessage("field outcome has unknown value " + std::to_string(m.outcome));
  }
  CheckFinite(m.duration_s, "duration_s");
  core::ActionResult r;
  r.outcome = static_cast<core::ActionOutcome>(m.outcome);
  r.reason = m.reason;
  r.duration_s = m.duration_s;
  return r;
}

coco_lcm::observation_t EncodeObservation(const core::Observation& o, const core::CameraConfig& cam,
                                          int64_t utime) {
  coco_lcm::observation_t m;
  m.utime = utime;
  m.command_id = o.command_id;
  m.frame = "map";
  m.base[0] = o.robot.base.x;
  m.base[1] = o.robot.base.y;
  m.base[2] = o.robot.base.yaw;
  m.head_pan = o.robot.head_pan;
  m.head_tilt = o.robot.head_tilt;
  m.head_height = o.robot.head_height_m;
  m.camera.hfov = cam.hfov_deg * core::kPi / 180.0;
  m.camera.vfov = cam.vfov_deg * core::kPi / 180.0;
  m.camera.min_range = cam.min_range_m;
  m.camera.max_range = cam.max_range_m;
  for (int i = 0; i < 3; ++i) m.camera.position[i] = o.camera.position[i];
  m.camera.yaw = o.camera.yaw;
  m.camera.pitch = o.camera.pitch;
  m.looked_at_surface = o.looked_at_surface;
  for (const auto& d : o.detections) {
    coco_lcm::detection_t dm;
    dm.object_class = d.object_class;
    dm.object_id = d.object_id;
    dm.confidence = static_cast<float>(d.confidence);
    for (int i = 0; i < 3; ++i) {
      dm.position[i] = d.position[i];
      dm.size[i] = d.size[i];
    }
    dm.surface = d.surface;
    m.detections.push_back(dm);
  }
  m.num_detections = static_cast<int32_t>(m.detections.size());
  return m;
}

core::Observation DecodeObservation(const coco_lcm::observation_t& m) {
  CheckCount(m.num_detections, m.detections.size(), "detections");
  core::Observation o;
  o.command_id = m.command_id;
  o.time_s = static_cast<double>(m.utime) * 1e-6;
  for (int i = 0; i < 3; ++i) CheckFinite(m.base[i], "base");
  o.robot.base = {m.base[0], m.base[1], m.base[2]};
  o.robot.head_pan = m.head_pan;
  o.robot.head_tilt = m.head_tilt;
  CheckPositive(m.head_height, "head_height");
  o.robot.head_height_m = m.head_height;
  for (int i = 0; i < 3; ++i) {
    CheckFinite(m.camera.position[i], "camera.position");
    o.camera.position[i] = m.camera.position[i];
  }
  CheckFinite(m.camera.yaw, "camera.yaw");
  CheckFinite(m.camera.pitch, "camera.pitch");
  o.camera.yaw = m.camera.yaw;
  o.camera.pitch = m.camera.pitch;
  o.looked_at_surface = m.looked_at_surface;
  for (size_t i = 0; i < m.detections.size(); ++i) {
    const auto& dm = m.detections[i];
    const std::string field = "detections[" + std::to_string(i) + "]";
    if (dm.object_class.empty()) throw InvalidMessage("field " + field + ".object_class is empty");
    core::Detection d;
    d.object_class = dm.object_class;
    d.object_id = dm.object_id.empty() ? dm.object_class : dm.object_id;
    d.confidence = dm.confidence;
    for (int j = 0; j < 3; ++j) {
      CheckFinite(dm.position[j], field + ".position");
      d.position[j] = dm.position[j];
      CheckFinite(dm.size[j], field + ".size");
      if (dm.size[j] < 0) throw InvalidMessage("field " + field + ".size is negative");
      d.size[j] = dm.size[j];
    }
    d.surface = dm.surface;
    o.detections.push_back(d);
  }
  return o;
}

}  // namespace coco::transport
