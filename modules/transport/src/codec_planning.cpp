// Message codecs of planning (coco/transport/codec.h): the belief, plan requests and plans.
#include <algorithm>
#include <cmath>

#include "coco/transport/codec.h"
#include "codec_detail.h"

namespace coco::transport {

using detail::CheckCount;
using detail::CheckFinite;
using detail::CheckPositive;
using detail::DecodeBox;
using detail::EncodeBox;

coco_lcm::belief_t EncodeBelief(const core::BeliefState& b, const core::Household& h, int64_t utime,
                                int max_particles_per_surface) {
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
      const size_t n =
          std::min(ps.size(), static_cast<size_t>(std::max(0, max_particles_per_surface)));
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
                           std::to_string(h.rooms.size()) + " / " +
                           std::to_string(h.surfaces.size()));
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
      if (s < 0)
        throw InvalidMessage("field " + f + ".surfaces: unknown surface '" + om.surfaces[i] + "'");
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

}  // namespace coco::transport
