#include "coco/estimator/estimator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coco/estimator/models.h"
#include "estimator_detail.h"

namespace coco::estimator {

namespace {

// A prior whose entries are all equal (to rounding) is the uniform prior: exactly 1/n, as
// Baseline's, so a method whose answers carry no information (a calibration that shrinks to
// uniform) plans exactly as Baseline does instead of on ties broken by the last bit.
void SnapFlatToUniform(std::vector<double>* p) {
  if (p->empty()) return;
  const auto [lo, hi] = std::minmax_element(p->begin(), p->end());
  if (*hi - *lo <= 1e-12 * *hi) p->assign(p->size(), 1.0 / static_cast<double>(p->size()));
}
}  // namespace

namespace {

// Particles further than this beyond the depth range cannot be visible; such surfaces skip the
// ray casts. [m]
constexpr double kRangeMarginM = 0.05;

bool Finite(const Eigen::Vector3d& p) { return p.allFinite(); }

}  // namespace

namespace detail {
void NormalizeInPlace(std::vector<double>* v, const char* what) {
  double sum = 0.0;
  for (double x : *v) sum += x;
  if (!(sum > 0.0) || !std::isfinite(sum))
    throw std::invalid_argument(std::string(what) + ": no positive mass to normalise");
  for (double& x : *v) x /= sum;
}

core::Box ObjectOccluder(const std::string& name, const Eigen::Vector3d& center,
                         const Eigen::Vector3d& size, double default_half_m) {
  core::Box b;
  b.name = name;
  b.center = center;
  for (int k = 0; k < 3; ++k) b.half[k] = size[k] > 0.0 ? 0.5 * size[k] : default_half_m;
  return b;
}
}  // namespace detail
using detail::NormalizeInPlace;
using detail::ObjectOccluder;

const char* ToString(UpdateStatus s) {
  switch (s) {
    case UpdateStatus::kApplied:
      return "applied";
    case UpdateStatus::kDuplicate:
      return "duplicate";
  }
  return "?";
}

std::string ValidateObservation(const core::Household& known, const core::Observation& obs) {
  if (obs.command_id < 0) return "command_id: negative";
  if (!Finite(obs.camera.position)) return "camera.position: not finite";
  if (!std::isfinite(obs.camera.yaw) || !std::isfinite(obs.camera.pitch))
    return "camera.yaw/pitch: not finite";
  if (!obs.looked_at_surface.empty() && known.SurfaceIndex(obs.looked_at_surface) < 0)
    return "looked_at_surface: unknown surface '" + obs.looked_at_surface + "'";
  for (size_t i = 0; i < obs.detections.size(); ++i) {
    const auto& d = obs.detections[i];
    const std::string f = "detections[" + std::to_string(i) + "]";
    if (d.object_class.empty()) return f + ".object_class: empty";
    if (!Finite(d.position)) return f + ".position: not finite";
    if (!std::isfinite(d.confidence) || d.confidence < 0.0 || d.confidence > 1.0)
      return f + ".confidence: outside [0,1]";
    if (!d.surface.empty() && known.SurfaceIndex(d.surface) < 0)
      return f + ".surface: unknown surface '" + d.surface + "'";
  }
  return "";
}

Estimator::Estimator(core::Household known, EstimatorConfig cfg, core::CameraConfig camera,
                     core::VisibilityModel* vis, uint64_t seed)
    : known_(std::move(known)),
      cfg_(std::move(cfg)),
      method_(ParseMethod(cfg_.method, cfg_.human_prior_colocation)),
      camera_(camera),
      vis_(vis),
      rng_(seed) {
  if (vis_ == nullptr) throw std::invalid_argument("Estimator needs a visibility model");
  if (known_.rooms.empty() || known_.surfaces.empty())
    throw std::invalid_argument("household '" + known_.name + "' has no rooms or no surfaces");
  if (cfg_.jitter_sigma_m.size() != 3)
    throw std::invalid_argument("estimator.jitter_sigma_m: needs 3 values");
  if (cfg_.similarity_transform == "calibrated")
    colocation_map_ = ColocationMap::Load(cfg_.colocation_map);  // names the file on errors
  room_surfaces_.resize(known_.rooms.size());
  for (int s = 0; s < static_cast<int>(known_.surfaces.size()); ++s) {
    const int r = known_.RoomOfSurface(s);
    if (r < 0) throw std::invalid_argument("surface '" + known_.surfaces[s].name + "': no room");
    room_surfaces_[r].push_back(s);
  }
}

std::vector<LlmQuery> Estimator::RequiredQueries(
    const std::vector<std::string>& task_objects) const {
  return estimator::RequiredQueries(known_, task_objects, method_);
}

void Estimator::Initialize(const std::vector<std::string>& task_objects,
                           const SemanticInputs& inputs) {
  if (task_objects.empty()) throw std::invalid_argument("Initialize: no task objects");
  const int R = static_cast<int>(known_.rooms.size());
  const int S = static_cast<int>(known_.surfaces.size());
  std::vector<ObjectState> objs;
  for (const auto& k : task_objects) {
    ObjectState o;
    o.name = k;
    if (method_.prior == PriorSource::kUniform) {
      o.room_prob.assign(R, 1.0 / R);
      o.surface_given_room.assign(S, 0.0);
      for (int s = 0; s < S; ++s)
        o.surface_given_room[s] = 1.0 / room_surfaces_[known_.RoomOfSurface(s)].size();
    } else {
      auto rp = inputs.room_prior.find(k);
      auto sp = inputs.surface_prior.find(k);
      if (rp == inputs.room_prior.end() || sp == inputs.surface_prior.end())
        throw std::invalid_argument("Initialize: method " + method_.name +
                                    " needs room_prior and surface_prior for '" + k + "'");
      if (static_cast<int>(rp->second.size()) != R || static_cast<int>(sp->second.size()) != S)
        throw std::invalid_argument(
            "Initialize: prior for '" + k + "' has " + std::to_string(rp->second.size()) +
            " rooms / " + std::to_string(sp->second.size()) + " surfaces, household has " +
            std::to_string(R) + " / " + std::to_string(S));
      const double floor = method_.prior == PriorSource::kLlm ? cfg_.prior_floor : 0.0;
      o.room_prob = rp->second;
      for (double& p : o.room_prob)
        if (!std::isfinite(p) || p < 0.0)
          throw std::invalid_argument("Initialize: room prior of '" + k + "' not a probability");
      o.surface_given_room = sp->second;
      for (double& p : o.surface_given_room)
        if (!std::isfinite(p) || p < 0.0)
          throw std::invalid_argument("Initialize: surface prior of '" + k + "' not a probability");
      if (cfg_.prior.room_from_surfaces) {
        // The surface answer's mass in each room is evidence about the room too.
        std::vector<double> mass(R, 0.0);
        double total = 0.0;
        for (int s = 0; s < S; ++s) {
          mass[known_.RoomOfSurface(s)] += sp->second[s];
          total += sp->second[s];
        }
        if (total > 0.0)
          for (int r = 0; r < R; ++r) o.room_prob[r] *= mass[r] / total;
        double sum = 0.0;
        for (double p : o.room_prob) sum += p;
        if (!(sum > 0.0)) o.room_prob = rp->second;  // no overlap: the room answer alone
      }
      for (double& p : o.room_prob) p = std::max(p, floor);
      NormalizeInPlace(&o.room_prob, "room prior");
      SnapFlatToUniform(&o.room_prob);
      // The surface prior is a distribution over all surfaces; bel(x_s | x_r) is it
      // conditioned on each room (a room with no surface mass gets uniform), then floored:
      // the floor applies to what the filter keeps, whatever share of the whole answer the
      // room had (the paper asks surfaces per room; docs/estimator.md).
      for (int r = 0; r < R; ++r) {
        double sum = 0.0;
        for (int s : room_surfaces_[r]) sum += o.surface_given_room[s];
        double floored = 0.0;
        for (int s : room_surfaces_[r]) {
          double& p = o.surface_given_room[s];
          p = std::max(sum > 0.0 ? p / sum : 1.0 / room_surfaces_[r].size(), floor);
          floored += p;
        }
        for (int s : room_surfaces_[r]) o.surface_given_room[s] /= floored;
        std::vector<double> in_room;
        for (int s : room_surfaces_[r]) in_room.push_back(o.surface_given_room[s]);
        SnapFlatToUniform(&in_room);
        for (size_t i = 0; i < in_room.size(); ++i)
          o.surface_given_room[room_surfaces_[r][i]] = in_room[i];
      }
    }
    o.visibility.assign(S, 0.0);
    o.filters.reserve(S);
    for (int s = 0; s < S; ++s) {
      o.filters.emplace_back(known_.surfaces[s].box, cfg_.num_particles, cfg_.particle_height_m);
      o.filters.back().InitUniform(rng_);
    }
    objs.push_back(std::move(o));
  }
  objects_ = std::move(objs);
  task_names_ = task_objects;
  inputs_ = inputs;
}

void Estimator::ApplyMemory(const HouseholdMemory& memory, double now_s) {
  if (!initialized()) throw std::logic_error("Estimator::ApplyMemory before Initialize");
  if (memory.empty()) return;
  const int S = static_cast<int>(known_.surfaces.size());
  const int R = static_cast<int>(known_.rooms.size());
  for (auto& o : objects_) {
    std::vector<double> prior(S);
    for (int s = 0; s < S; ++s)
      prior[s] = o.room_prob[known_.RoomOfSurface(s)] * o.surface_given_room[s];
    const std::vector<double> cells = memory.CellBelief(o.name, prior, now_s);
    std::vector<double> bs(S, 0.0);
    for (int s = 0; s < S; ++s)
      for (int c = 0; c < memory.CellsOf(s); ++c) bs[s] += cells[memory.FirstCell(s) + c];
    for (int r = 0; r < R; ++r) {
      double mass = 0.0;
      for (int s : room_surfaces_[r]) mass += bs[s];
      o.room_prob[r] = mass;
      for (int s : room_surfaces_[r])
        o.surface_given_room[s] = mass > 0.0 ? bs[s] / mass : 1.0 / room_surfaces_[r].size();
    }
    NormalizeInPlace(&o.room_prob, "memory room belief");
    // Particles: where the memory knows more than "somewhere on the surface" (a remembered
    // sighting, a partly seen top), from its cells; elsewhere the uniform draw stays.
    // In the cell of its last sighting the object sits where it was seen (the detection's
    // position, eq. 13's sigma), not anywhere on the cell: a view that sees the cell but not
    // that spot is not mistaken for a look at the object.
    const std::optional<RememberedObject> seen = memory.LastSeen(o.name);
    for (int s = 0; s < S; ++s) {
      const auto first = cells.begin() + memory.FirstCell(s);
      const std::vector<double> w(first, first + memory.CellsOf(s));
      const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
      if (seen && seen->surface == s)
        o.filters[s].InitFromCells(rng_, memory.GridX(s), memory.GridY(s), w,
                                   memory.CellAt(s, seen->position) - memory.FirstCell(s),
                                   seen->position, cfg_.measurement_sigma_m);
      else if (*hi > *lo * (1.0 + 1e-9))
        o.filters[s].InitFromCells(rng_, memory.GridX(s), memory.GridY(s), w);
    }
  }
  // What the robot saw in earlier tasks and is probably still there hides what is behind it:
  // the looks of this task are weighed, and its views chosen, with those objects in the way.
  for (const RememberedObject& r : memory.Remembered(now_s)) {
    if (std::find(task_names_.begin(), task_names_.end(), r.cls) != task_names_.end()) continue;
    if (r.p_there < memory.config().occluder_min_p_there) continue;
    const std::string id = "remembered:" + r.cls;
    detected_[id] = {ObjectOccluder(id, r.position, r.size, cfg_.detected_object_half_m), r.cls,
                     true};
  }
  RefreshOccluders();
}

std::map<int, std::vector<double>> Estimator::CellCoverage(const core::CameraPose& camera,
                                                           const HouseholdMemory& memory) const {
  std::map<int, std::vector<double>> out;
  std::vector<uint8_t> mask;
  for (int s = 0; s < static_cast<int>(known_.surfaces.size()); ++s) {
    if (!SurfaceInRange(camera, s)) continue;
    const auto& pts = memory.SamplePoints(s);
    vis_->Visible(camera, pts, &mask);
    std::vector<double> v(memory.CellsOf(s), 0.0);
    bool any = false;
    for (size_t i = 0; i < pts.size(); ++i)
      if (mask[i]) {
        v[i / 4] += 0.25;  // 2 x 2 sample points per cell (HouseholdMemory::SamplePoints)
        any = true;
      }
    if (any) out[s] = std::move(v);
  }
  return out;
}

void Estimator::UpdateSemantics(const SemanticInputs& more) {
  for (const auto& [k, v] : more.similarity) inputs_.similarity[k] = v;
  for (const auto& [k, v] : more.toggle) inputs_.toggle[k] = v;
}

Estimator::ObjectState& Estimator::Obj(const std::string& name) {
  for (auto& o : objects_)
    if (o.name == name) return o;
  throw std::invalid_argument("unknown task object '" + name + "'");
}
const Estimator::ObjectState& Estimator::Obj(const std::string& name) const {
  for (const auto& o : objects_)
    if (o.name == name) return o;
  throw std::invalid_argument("unknown task object '" + name + "'");
}

const SurfaceParticleFilter& Estimator::filter(const std::string& object, int surface) const {
  return Obj(object).filters.at(surface);
}

int Estimator::ResolveSurface(const core::Detection& d) const {
  if (!d.surface.empty()) return known_.SurfaceIndex(d.surface);
  // No surface given: the surface whose footprint holds the point and whose top is nearest
  // below it.
  int best = -1;
  double best_dz = 0.5;  // [m] farther above a top than this is not "on" it
  for (int s = 0; s < static_cast<int>(known_.surfaces.size()); ++s) {
    const auto& b = known_.surfaces[s].box;
    if (!b.FootprintContains(d.position.head<2>(), 0.05)) continue;
    const double dz = std::abs(d.position.z() - b.TopZ());
    if (dz < best_dz) {
      best_dz = dz;
      best = s;
    }
  }
  return best;
}

bool Estimator::SurfaceInRange(const core::CameraPose& cam, int s) const {
  // Nearest point of the top-face rectangle (in the box frame) to the camera.
  const auto& b = known_.surfaces[s].box;
  Eigen::Vector3d l = b.ToLocal(cam.position);
  l.x() = std::clamp(l.x(), -b.half.x(), b.half.x());
  l.y() = std::clamp(l.y(), -b.half.y(), b.half.y());
  l.z() = b.half.z() + cfg_.particle_height_m;
  return (b.ToWorld(l) - cam.position).norm() <= camera_.max_range_m + kRangeMarginM;
}

void Estimator::RefreshOccluders() {
  std::vector<core::Box> boxes;
  boxes.reserve(detected_.size());
  for (const auto& [id, d] : detected_) boxes.push_back(d.box);
  vis_->SetDynamicOccluders(boxes);
}

core::BeliefState Estimator::Export(int max_particles) const {
  if (max_particles < 0) max_particles = cfg_.summary_particles;
  core::BeliefState b;
  b.seq = seq_;
  b.method = method_.name;
  b.last_command_id = last_command_id_;
  for (const auto& o : objects_) {
    core::ObjectBelief ob;
    ob.object = o.name;
    ob.room_prob = o.room_prob;
    ob.surface_given_room = o.surface_given_room;
    ob.surface_visibility = o.visibility;
    ob.found = o.found;
    ob.found_position = o.found_position;
    ob.found_surface = o.found_surface;
    ob.particles.resize(o.filters.size());
    for (size_t s = 0; s < o.filters.size(); ++s) {
      const auto& f = o.filters[s];
      const int n = f.size();
      std::vector<int> idx(n);
      std::iota(idx.begin(), idx.end(), 0);
      std::stable_sort(idx.begin(), idx.end(),
                       [&](int a, int c) { return f.weights()[a] > f.weights()[c]; });
      std::vector<int> pick;
      if (max_particles <= 0 || max_particles >= n) {
        pick = idx;
      } else if (f.weights()[idx.front()] <= f.weights()[idx.back()] * (1.0 + 1e-9)) {
        // All weights equal (after resampling): a strided subset represents the set.
        for (int m = 0; m < max_particles; ++m)
          pick.push_back(idx[static_cast<size_t>(m) * n / max_particles]);
      } else {
        pick.assign(idx.begin(), idx.begin() + max_particles);
      }
      double sum = 0.0;
      for (int i : pick) sum += f.weights()[i];
      for (int i : pick)
        ob.particles[s].push_back({f.positions()[i], sum > 0.0 ? f.weights()[i] / sum : 0.0});
    }
    b.objects.push_back(std::move(ob));
  }
  for (const auto& [id, d] : detected_)
    if (std::find(task_names_.begin(), task_names_.end(), d.cls) == task_names_.end())
      b.occluders.push_back(d.box);
  return b;
}

double Estimator::DetectCost(const std::string& object, int surface,
                             const Eigen::Vector3d& pose) const {
  const auto& o = Obj(object);
  if (surface < 0 || surface >= static_cast<int>(known_.surfaces.size()))
    throw std::invalid_argument("DetectCost: surface index out of range");
  const double joint = o.room_prob[known_.RoomOfSurface(surface)] * o.surface_given_room[surface];
  const double pose_mass = o.filters[surface].MassWithin(pose, cfg_.detect_cost.radius_m);
  return core::DetectCost(joint * pose_mass, cfg_.detect_cost.c_a, cfg_.detect_cost.max);
}

}  // namespace coco::estimator
