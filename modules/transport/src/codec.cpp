#include "coco/transport/codec.h"

#include <algorithm>
#include <cmath>

namespace coco::transport {
namespace {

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

}  // namespace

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

coco_lcm::action_command_t EncodeAction(const core::Action& a, int64_t command_id,
                                        int64_t utime) {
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
static_assert(static_cast<int>(core::ActionKind::kMoveBase) == coco_lcm::action_command_t::MOVE_BASE);
static_assert(static_cast<int>(core::ActionKind::kMoveHead) == coco_lcm::action_command_t::MOVE_HEAD);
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

coco_lcm::observation_t EncodeObservation(const core::Observation& o,
                                          const core::CameraConfig& cam, int64_t utime) {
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

coco_lcm::belief_t EncodeBelief(const core::BeliefState& b, const core::Household& h,
                                int64_t utime, int max_particles_per_surface) {
  coco_lcm::belief_t m;
  m.utime = utime;
  m.seq = b.seq;
  m.method = b.method;
  m.last_command_id = b.last_command_id;
  for (const auto& ob : b.objects) {
    coco_lcm::object_belief_t om;
    om.object = ob.object;
    for (const auto& r : h.rooms) om.rooms.push_back(r.name);
    om.room_prob = ob.room_prob;
    for (size_t s = 0; s < h.surfaces.size(); ++s) {
      om.surfaces.push_back(h.surfaces[s].name);
      om.surface_room.push_back(h.RoomOfSurface(static_cast<int>(s)));
    }
    om.surface_prob_given_room = ob.surface_given_room;
    om.surface_visibility = ob.surface_visibility;
    om.surface_visibility.resize(h.surfaces.size(), 0.0);
    for (size_t s = 0; s < ob.particles.size(); ++s) {
      const auto& ps = ob.particles[s];
      const size_t n = std::min(ps.size(), static_cast<size_t>(std::max(0, max_particles_per_surface)));
      for (size_t i = 0; i < n; ++i) {
        coco_lcm::particle_t pm;
        pm.surface = static_cast<int32_t>(s);
        for (int j = 0; j < 3; ++j) pm.position[j] = static_cast<float>(ps[i].position[j]);
        pm.weight = static_cast<float>(ps[i].weight);
        om.particles.push_back(pm);
      }
    }
    om.found = ob.found;
    for (int j = 0; j < 3; ++j) om.found_position[j] = ob.found_position[j];
    om.found_surface = ob.found_surface >= 0 ? h.surfaces[ob.found_surface].name : "";
    om.num_rooms = static_cast<int32_t>(om.rooms.size());
    om.num_surfaces = static_cast<int32_t>(om.surfaces.size());
    om.num_particles = static_cast<int32_t>(om.particles.size());
    m.objects.push_back(om);
  }
  m.num_objects = static_cast<int32_t>(m.objects.size());
  for (const auto& o : b.occluders) m.occluders.push_back(EncodeBox(o));
  m.num_occluders = static_cast<int32_t>(m.occluders.size());
  return m;
}

core::BeliefState DecodeBelief(const coco_lcm::belief_t& m, const core::Household& h) {
  CheckCount(m.num_objects, m.objects.size(), "objects");
  CheckCount(m.num_occluders, m.occluders.size(), "occluders");
  core::BeliefState b;
  b.seq = m.seq;
  b.method = m.method;
  b.last_command_id = m.last_command_id;
  for (size_t k = 0; k < m.objects.size(); ++k) {
    const auto& om = m.objects[k];
    const std::string f = "objects[" + std::to_string(k) + "]";
    CheckCount(om.num_rooms, om.rooms.size(), f + ".rooms");
    CheckCount(om.num_rooms, om.room_prob.size(), f + ".room_prob");
    CheckCount(om.num_surfaces, om.surfaces.size(), f + ".surfaces");
    CheckCount(om.num_particles, om.particles.size(), f + ".particles");
    if (om.rooms.size() != h.rooms.size() || om.surfaces.size() != h.surfaces.size()) {
      throw InvalidMessage("field " + f + " has " + std::to_string(om.rooms.size()) + " rooms / " +
                           std::to_string(om.surfaces.size()) + " surfaces, layout has " +
                           std::to_string(h.rooms.size()) + " / " + std::to_string(h.surfaces.size()));
    }
    core::ObjectBelief ob;
    ob.object = om.object;
    ob.room_prob.assign(h.rooms.size(), 0.0);
    for (size_t i = 0; i < om.rooms.size(); ++i) {
      const int r = h.RoomIndex(om.rooms[i]);
      if (r < 0) throw InvalidMessage("field " + f + ".rooms: unknown room '" + om.rooms[i] + "'");
      CheckFinite(om.room_prob[i], f + ".room_prob");
      if (om.room_prob[i] < 0) throw InvalidMessage("field " + f + ".room_prob is negative");
      ob.room_prob[r] = om.room_prob[i];
    }
    ob.surface_given_room.assign(h.surfaces.size(), 0.0);
    ob.surface_visibility.assign(h.surfaces.size(), 0.0);
    std::vector<int> surface_index(om.surfaces.size());
    for (size_t i = 0; i < om.surfaces.size(); ++i) {
      const int s = h.SurfaceIndex(om.surfaces[i]);
      if (s < 0) throw InvalidMessage("field " + f + ".surfaces: unknown surface '" + om.surfaces[i] + "'");
      surface_index[i] = s;
      if (i < om.surface_prob_given_room.size()) {
        CheckFinite(om.surface_prob_given_room[i], f + ".surface_prob_given_room");
        ob.surface_given_room[s] = om.surface_prob_given_room[i];
      }
      if (i < om.surface_visibility.size()) ob.surface_visibility[s] = om.surface_visibility[i];
    }
    ob.particles.assign(h.surfaces.size(), {});
    for (const auto& pm : om.particles) {
      if (pm.surface < 0 || pm.surface >= om.num_surfaces) {
        throw InvalidMessage("field " + f + ".particles.surface out of range");
      }
      core::Particle p;
      p.position = {pm.position[0], pm.position[1], pm.position[2]};
      p.weight = pm.weight;
      ob.particles[surface_index[pm.surface]].push_back(p);
    }
    ob.found = om.found;
    ob.found_position = {om.found_position[0], om.found_position[1], om.found_position[2]};
    ob.found_surface = om.found_surface.empty() ? -1 : h.SurfaceIndex(om.found_surface);
    b.objects.push_back(ob);
  }
  for (size_t i = 0; i < m.occluders.size(); ++i)
    b.occluders.push_back(DecodeBox(m.occluders[i], "occluders[" + std::to_string(i) + "]"));
  return b;
}

coco_lcm::plan_request_t EncodePlanRequest(const core::PlanRequest& r, int64_t utime) {
  coco_lcm::plan_request_t m;
  m.utime = utime;
  m.request_id = r.request_id;
  m.target_object = r.target_object;
  m.goal_surface = r.goal_surface;
  m.belief_seq = r.belief_seq;
  m.robot = EncodeRobotState(r.robot, utime);
  m.time_budget_s = r.time_budget_s;
  m.seed = static_cast<int64_t>(r.seed);
  return m;
}

core::PlanRequest DecodePlanRequest(const coco_lcm::plan_request_t& m) {
  if (m.target_object.empty()) throw InvalidMessage("field target_object is empty");
  if (m.goal_surface.empty()) throw InvalidMessage("field goal_surface is empty");
  CheckFinite(m.time_budget_s, "time_budget_s");
  if (m.time_budget_s <= 0) throw InvalidMessage("field time_budget_s must be > 0");
  core::PlanRequest r;
  r.request_id = m.request_id;
  r.target_object = m.target_object;
  r.goal_surface = m.goal_surface;
  r.belief_seq = m.belief_seq;
  r.robot = DecodeRobotState(m.robot);
  r.time_budget_s = m.time_budget_s;
  r.seed = static_cast<uint64_t>(m.seed);
  return r;
}

coco_lcm::plan_t EncodePlan(const core::Plan& p, int64_t utime) {
  coco_lcm::plan_t m;
  m.utime = utime;
  m.request_id = p.request_id;
  m.status = static_cast<int8_t>(p.status);
  m.reason = p.reason;
  m.cost = p.cost;
  m.planning_time_s = p.planning_time_s;
  m.belief_seq = p.belief_seq;
  for (const auto& a : p.actions) m.actions.push_back(EncodeAction(a, 0, utime));
  m.num_actions = static_cast<int32_t>(m.actions.size());
  return m;
}

core::Plan DecodePlan(const coco_lcm::plan_t& m) {
  if (m.status < 1 || m.status > 4) {
    throw InvalidMessage("field status has unknown value " + std::to_string(m.status));
  }
  CheckCount(m.num_actions, m.actions.size(), "actions");
  core::Plan p;
  p.request_id = m.request_id;
  p.status = static_cast<core::PlanStatus>(m.status);
  p.reason = m.reason;
  p.cost = m.cost;
  p.planning_time_s = m.planning_time_s;
  p.belief_seq = m.belief_seq;
  for (size_t i = 0; i < m.actions.size(); ++i) {
    try {
      p.actions.push_back(DecodeAction(m.actions[i]));
    } catch (const InvalidMessage& e) {
      throw InvalidMessage("actions[" + std::to_string(i) + "]: " + e.what());
    }
  }
  return p;
}

coco_lcm::llm_request_t EncodeLlmRequest(const core::LlmQuery& q, int64_t request_id,
                                         const std::string& requester, int64_t utime) {
  coco_lcm::llm_request_t m;
  m.utime = utime;
  m.request_id = request_id;
  m.requester = requester;
  m.kind = static_cast<int8_t>(q.kind);
  m.object = q.object;
  m.other_object = q.other_object;
  m.options = q.options;
  m.num_options = static_cast<int32_t>(m.options.size());
  m.context = q.context;
  return m;
}

core::LlmQuery DecodeLlmRequest(const coco_lcm::llm_request_t& msg) {
  core::LlmQuery q;
  q.kind = static_cast<core::QueryKind>(msg.kind);
  q.object = msg.object;
  q.other_object = msg.other_object;
  q.options = msg.options;
  q.context = msg.context;
  return q;
}

core::LlmAnswer DecodeLlmAnswer(const coco_lcm::llm_reply_t& msg) {
  core::LlmAnswer a;
  a.distribution = msg.distribution;
  a.options = msg.options;
  a.value = msg.value;
  return a;
}

coco_lcm::memory_t EncodeMemory(const core::MemorySummary& s, int64_t utime) {
  coco_lcm::memory_t m;
  m.utime = utime;
  m.layout = s.layout;
  m.entries = s.entries;
  m.bytes = s.bytes;
  m.move_rate_per_h = s.move_rate_per_h;
  m.move_rate_lo_per_h = s.move_rate_lo_per_h;
  m.move_rate_hi_per_h = s.move_rate_hi_per_h;
  for (const auto& o : s.objects) {
    coco_lcm::remembered_object_t r;
    r.object_class = o.cls;
    r.surface = o.surface;
    for (int i = 0; i < 3; ++i) r.position[i] = o.position[i];
    r.last_seen_s = o.last_seen_s;
    r.p_there = o.p_there;
    m.objects.push_back(r);
  }
  m.num_objects = static_cast<int32_t>(m.objects.size());
  return m;
}

core::MemorySummary DecodeMemory(const coco_lcm::memory_t& m) {
  CheckCount(m.num_objects, m.objects.size(), "objects");
  if (m.entries < 0) throw InvalidMessage("field entries is negative");
  core::MemorySummary s;
  s.layout = m.layout;
  s.entries = m.entries;
  s.bytes = m.bytes;
  CheckFinite(m.move_rate_per_h, "move_rate_per_h");
  CheckFinite(m.move_rate_lo_per_h, "move_rate_lo_per_h");
  CheckFinite(m.move_rate_hi_per_h, "move_rate_hi_per_h");
  s.move_rate_per_h = m.move_rate_per_h;
  s.move_rate_lo_per_h = m.move_rate_lo_per_h;
  s.move_rate_hi_per_h = m.move_rate_hi_per_h;
  for (size_t i = 0; i < m.objects.size(); ++i) {
    const auto& r = m.objects[i];
    const std::string f = "objects[" + std::to_string(i) + "]";
    core::MemorySummary::Object o;
    o.cls = r.object_class;
    if (o.cls.empty()) throw InvalidMessage("field " + f + ".object_class is empty");
    o.surface = r.surface;
    for (int k = 0; k < 3; ++k) {
      CheckFinite(r.position[k], f + ".position");
      o.position[k] = r.position[k];
    }
    CheckFinite(r.last_seen_s, f + ".last_seen_s");
    o.last_seen_s = r.last_seen_s;
    if (!(r.p_there >= 0.0 && r.p_there <= 1.0))
      throw InvalidMessage("field " + f + ".p_there is outside [0,1]");
    o.p_there = r.p_there;
    s.objects.push_back(o);
  }
  return s;
}

void CheckMemoryCommand(const coco_lcm::memory_command_t& m) {
  if (m.command != coco_lcm::memory_command_t::FORGET)
    throw InvalidMessage("field command " + std::to_string(m.command) + " is not FORGET (1)");
}

coco_lcm::episode_report_t EncodeEpisodeReport(const core::EpisodeReport& r, int64_t utime) {
  coco_lcm::episode_report_t m;
  m.utime = utime;
  m.episode_id = r.episode_id;
  m.method = r.method;
  m.target_object = r.target_object;
  m.goal_surface = r.goal_surface;
  m.finished = r.finished;
  m.success = r.success;
  m.reason = r.reason;
  m.replans = r.replans;
  m.planning_s = r.planning_s;
  m.execution_s = r.execution_s;
  m.base_distance = r.base_distance;
  for (const auto& d : r.detects) {
    coco_lcm::detect_record_t dm;
    dm.object = d.object;
    dm.surface = d.surface;
    dm.room = d.room;
    dm.found = d.found;
    dm.belief = d.belief;
    dm.co_detected = d.co_detected;
    dm.num_co_detected = static_cast<int32_t>(dm.co_detected.size());
    m.detects.push_back(dm);
  }
  m.num_detects = static_cast<int32_t>(m.detects.size());
  m.fallbacks = r.fallbacks;
  m.num_fallbacks = static_cast<int32_t>(m.fallbacks.size());
  return m;
}

core::EpisodeReport DecodeEpisodeReport(const coco_lcm::episode_report_t& m) {
  CheckCount(m.num_detects, m.detects.size(), "detects");
  CheckCount(m.num_fallbacks, m.fallbacks.size(), "fallbacks");
  core::EpisodeReport r;
  r.episode_id = m.episode_id;
  r.method = m.method;
  r.target_object = m.target_object;
  r.goal_surface = m.goal_surface;
  r.finished = m.finished;
  r.success = m.success;
  r.reason = m.reason;
  r.replans = m.replans;
  r.planning_s = m.planning_s;
  r.execution_s = m.execution_s;
  r.base_distance = m.base_distance;
  for (const auto& dm : m.detects) {
    CheckCount(dm.num_co_detected, dm.co_detected.size(), "detects.co_detected");
    r.detects.push_back({dm.object, dm.surface, dm.room, dm.found != 0, dm.belief, dm.co_detected});
  }
  r.fallbacks = m.fallbacks;
  return r;
}

coco_lcm::sim_scenario_t EncodeSimScenario(const SimScenario& s, int64_t utime) {
  coco_lcm::sim_scenario_t m;
  m.utime = utime;
  m.request_id = s.request_id;
  m.layout_path = s.layout_path;
  m.status = static_cast<int8_t>(s.status);
  m.layout_name = s.layout_name;
  m.reason = s.reason;
  return m;
}

SimScenario DecodeSimScenario(const coco_lcm::sim_scenario_t& m) {
  if (m.request_id <= 0) throw InvalidMessage("field request_id must be > 0");
  if (m.status < coco_lcm::sim_scenario_t::REQUEST || m.status > coco_lcm::sim_scenario_t::FAILED)
    throw InvalidMessage("field status: unknown value " + std::to_string(m.status));
  SimScenario s;
  s.request_id = m.request_id;
  s.layout_path = m.layout_path;
  s.status = static_cast<SimScenario::Status>(m.status);
  s.layout_name = m.layout_name;
  s.reason = m.reason;
  if (s.status == SimScenario::Status::kRequest && s.layout_path.empty())
    throw InvalidMessage("field layout_path: empty in a request");
  return s;
}

}  // namespace coco::transport
