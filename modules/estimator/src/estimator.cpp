#include "coco/estimator/estimator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coco/estimator/models.h"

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
/// Two sightings of one object within this distance are the same placement [m].
constexpr double kSamePlaceM = 0.3;
}  // namespace


namespace {

// A detection proves that part of its surface was visible even when the particles say
// otherwise (e.g. all of them were removed there by a jittered earlier miss). Eq. 6 needs
// v > 0 for a detection; any positive value gives the same posterior when this is the only
// detection term (v multiplies every hypothesis), so a small floor is used.
constexpr double kMinDetectionVisibility = 1e-3;
// Particles further than this beyond the depth range cannot be visible; such surfaces skip the
// ray casts. [m]
constexpr double kRangeMarginM = 0.05;

bool Finite(const Eigen::Vector3d& p) { return p.allFinite(); }

void NormalizeInPlace(std::vector<double>* v, const char* what) {
  double sum = 0.0;
  for (double x : *v) sum += x;
  if (!(sum > 0.0) || !std::isfinite(sum))
    throw std::invalid_argument(std::string(what) + ": no positive mass to normalise");
  for (double& x : *v) x /= sum;
}

}  // namespace

const char* ToString(UpdateStatus s) {
  switch (s) {
    case UpdateStatus::kApplied: return "applied";
    case UpdateStatus::kDuplicate: return "duplicate";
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
        throw std::invalid_argument("Initialize: prior for '" + k + "' has " +
                                    std::to_string(rp->second.size()) + " rooms / " +
                                    std::to_string(sp->second.size()) +
                                    " surfaces, household has " +
                                    std::to_string(R) + " / " + std::to_string(S));
      const double floor = method_.prior == PriorSource::kLlm ? cfg_.prior_floor : 0.0;
      o.room_prob = rp->second;
      for (double& p : o.room_prob)
        if (!std::isfinite(p) || p < 0.0)
          throw std::invalid_argument("Initialize: room prior of '" + k + "' not a probability");
      o.surface_given_room = sp->second;
      for (double& p : o.surface_given_room)
        if (!std::isfinite(p) || p < 0.0)
          throw std::invalid_argument("Initialize: surface prior of '" + k +
                                      "' not a probability");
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
    for (int s = 0; s < S; ++s) {
      const auto first = cells.begin() + memory.FirstCell(s);
      const std::vector<double> w(first, first + memory.CellsOf(s));
      const auto [lo, hi] = std::minmax_element(w.begin(), w.end());
      if (*hi > *lo * (1.0 + 1e-9))
        o.filters[s].InitFromCells(rng_, memory.GridX(s), memory.GridY(s), w);
    }
  }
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

UpdateReport Estimator::Update(const core::Observation& obs) {
  if (!initialized()) throw std::logic_error("Estimator::Update before Initialize");
  const std::string bad = ValidateObservation(known_, obs);
  if (!bad.empty()) throw std::invalid_argument("observation: " + bad);
  UpdateReport report;
  if (obs.command_id > 0 && applied_commands_.count(obs.command_id)) {
    report.status = UpdateStatus::kDuplicate;
    report.seq = seq_;
    return report;
  }
  const int S = static_cast<int>(known_.surfaces.size());

  // Resolve detections (surface, room); reject those on no known surface.
  using Resolved = ResolvedDetection;
  std::vector<Resolved> dets;
  for (size_t i = 0; i < obs.detections.size(); ++i) {
    const int s = ResolveSurface(obs.detections[i]);
    if (s < 0)
      throw std::invalid_argument("observation: detections[" + std::to_string(i) +
                                  "].surface: empty and the position is on no known surface");
    dets.push_back({&obs.detections[i], s});
  }

  // Objects are stationary, so seeing object j again where it was seen before says nothing
  // new about where a task object is: its co-location evidence counts once (first sighting
  // at a place). Without this, every look at a surface with a similar object compounds the
  // same evidence and the planner looks there forever.
  std::set<const core::Detection*> fresh;
  for (const auto& r : dets) {
    const std::string id = r.d->object_id.empty() ? r.d->object_class : r.d->object_id;
    auto it = detected_.find(id);
    if (!cfg_.colocation_once_per_object || it == detected_.end() ||
        (it->second.box.center - r.d->position).norm() > kSamePlaceM) {
      fresh.insert(r.d);
    }
  }

  // Detected objects become dynamic occluders, for this look and later ones.
  if (!dets.empty()) {
    for (const auto& r : dets) {
      const std::string id =
          r.d->object_id.empty() ? r.d->object_class : r.d->object_id;
      core::Box b;
      b.name = "detected:" + id;
      b.center = r.d->position;
      // The detector's extent when it gives one (a 2-D box and depth), else a small cube.
      for (int k = 0; k < 3; ++k)
        b.half[k] = r.d->size[k] > 0.0 ? 0.5 * r.d->size[k] : cfg_.detected_object_half_m;
      detected_[id] = {b, r.d->object_class};
    }
    RefreshOccluders();
  }

  std::vector<bool> in_range(S);
  for (int s = 0; s < S; ++s) in_range[s] = SurfaceInRange(obs.camera, s);

  std::set<std::string> unknown;
  for (auto& o : objects_) {
    // The task object's own detection (highest confidence if several).
    const Resolved* own = nullptr;
    for (const auto& r : dets)
      if (r.d->object_class == o.name && (!own || r.d->confidence > own->d->confidence)) own = &r;
    const int det_surface = own ? own->surface : -1;

    // Co-detections: every other detected class, through the co-location model unless the
    // method has none or the toggler says the class is spread through the house.
    std::vector<CoDetection> co;
    if (method_.colocation) {
      for (const auto& r : dets) {
        if (r.d->object_class == o.name) continue;
        if (!fresh.count(r.d)) continue;  // already counted at this place
        if (inputs_.Spread(r.d->object_class, cfg_.toggle_threshold)) continue;
        const auto raw = inputs_.Similarity(o.name, r.d->object_class);
        if (!raw) {
          unknown.insert(r.d->object_class);
          continue;
        }
        CoDetection c;
        c.cls = r.d->object_class;
        c.surface = r.surface;
        c.room = known_.RoomOfSurface(r.surface);
        c.position = r.d->position;
        if (colocation_map_) {
          c.sim = colocation_map_->Surface(*raw);
          c.sim_room = colocation_map_->Room(*raw);
        } else {
          c.sim = c.sim_room = TransformSimilarity(cfg_, *raw);
        }
        co.push_back(c);
      }
    }

    // Eq. 3: v_s = n_seen / n_{s,0} from this object's particles on s.
    std::vector<std::vector<uint8_t>> masks(S);
    for (int s = 0; s < S; ++s) {
      o.visibility[s] = 0.0;
      if (!in_range[s]) continue;
      vis_->Visible(obs.camera, o.filters[s].positions(), &masks[s]);
      o.visibility[s] = o.filters[s].VisibleMass(masks[s]);
    }

    if (!method_.lgbu) UpdateDiscrete(o, det_surface, co);
    if (method_.lgbu) {
      auto q = LgbuQueries(o, obs, det_surface, dets);
      report.lgbu_queries.insert(report.lgbu_queries.end(), q.begin(), q.end());
    }
    UpdatePose(o, det_surface, own ? own->d->position : Eigen::Vector3d::Zero(), masks, co,
               &report);
    if (own) {
      o.found = true;
      o.found_position = own->d->position;
      o.found_surface = own->surface;
      report.detected_task_objects.push_back(o.name);
    }
  }
  report.unknown_classes.assign(unknown.begin(), unknown.end());
  if (obs.command_id > 0) applied_commands_.insert(obs.command_id);
  last_command_id_ = obs.command_id;
  report.seq = ++seq_;
  return report;
}

void Estimator::UpdateDiscrete(ObjectState& o, int det_s, const std::vector<CoDetection>& co) {
  const int S = static_cast<int>(known_.surfaces.size());
  const int R = static_cast<int>(known_.rooms.size());
  const double pfn = cfg_.p_fn, pfp = cfg_.p_fp;
  std::vector<double> vs = o.visibility;
  if (det_s >= 0) vs[det_s] = std::max(vs[det_s], kMinDetectionVisibility);
  // Eq. 3, room level: sum of seen particles over the room's surfaces / sum of n_{s,0};
  // every n_{s,0} is N, so it is the mean of v_s over the room's surfaces.
  std::vector<double> vr(R, 0.0);
  for (int r = 0; r < R; ++r) {
    for (int s : room_surfaces_[r]) vr[r] += o.visibility[s];
    vr[r] /= room_surfaces_[r].size();
  }
  const int det_r = det_s >= 0 ? known_.RoomOfSurface(det_s) : -1;
  if (det_r >= 0) vr[det_r] = std::max(vr[det_r], kMinDetectionVisibility);

  // Surface level (surface appendix): P(Z_s | x_s) = prod over observed surfaces o of
  // P(z_o | x_s, v_o) (Case 1 if x_s = o, else Case 2) x prod_j P(z^j | x_s) (eq. 7 with the
  // joint (surface, room) co-location model over all S surfaces).
  std::vector<double> ls(S, 1.0);
  for (int os = 0; os < S; ++os) {
    if (!(vs[os] > 0.0) && os != det_s) continue;
    const bool det = os == det_s;
    for (int s = 0; s < S; ++s) ls[s] *= VisibilityAwareLikelihood(s == os, det, vs[os], pfn, pfp);
  }
  for (const auto& c : co)
    for (int s = 0; s < S; ++s) ls[s] *= CoDetectionLikelihood(c.sim, s == c.surface, S, pfn, pfp);
  // Eq. 2 within each room (bel(x_s | x_r) is normalised per room).
  for (int r = 0; r < R; ++r) {
    double sum = 0.0;
    for (int s : room_surfaces_[r]) sum += ls[s] * o.surface_given_room[s];
    if (!(sum > 0.0)) continue;  // room ruled out entirely; its conditional keeps the prior
    for (int s : room_surfaces_[r]) o.surface_given_room[s] = ls[s] * o.surface_given_room[s] / sum;
  }

  // Room level, eqs. 2, 5-9.
  std::vector<double> lr(R, 1.0);
  for (int orm = 0; orm < R; ++orm) {
    if (!(vr[orm] > 0.0) && orm != det_r) continue;
    const bool det = orm == det_r;
    for (int r = 0; r < R; ++r)
      lr[r] *= VisibilityAwareLikelihood(r == orm, det, vr[orm], pfn, pfp);
  }
  for (const auto& c : co)
    for (int r = 0; r < R; ++r)
      lr[r] *= CoDetectionLikelihood(c.sim_room, r == c.room, R, pfn, pfp);
  double sum = 0.0;
  for (int r = 0; r < R; ++r) sum += lr[r] * o.room_prob[r];
  if (!(sum > 0.0) || !std::isfinite(sum)) {
    spdlog::error("estimator: room posterior of '{}' has no mass; keeping the prior", o.name);
    return;
  }
  for (int r = 0; r < R; ++r) o.room_prob[r] = lr[r] * o.room_prob[r] / sum;
}

void Estimator::UpdatePose(ObjectState& o, int det_s, const Eigen::Vector3d& det_pos,
                           const std::vector<std::vector<uint8_t>>& masks,
                           const std::vector<CoDetection>& co, UpdateReport* report) {
  const int S = static_cast<int>(known_.surfaces.size());
  const Eigen::Vector3d jitter(cfg_.jitter_sigma_m[0], cfg_.jitter_sigma_m[1],
                               cfg_.jitter_sigma_m[2]);
  for (int s = 0; s < S; ++s) {
    auto& f = o.filters[s];
    bool changed = false;
    if (s == det_s) {
      f.ApplyDetection(det_pos, cfg_.measurement_sigma_m);  // eq. 13
      changed = true;
    } else {
      if (!masks[s].empty() && f.ApplyMiss(masks[s]) > 0) changed = true;  // eq. 14
      if (det_s < 0) {
        // Eq. 15 for objects detected in this surface's room (the pose-level effect is local;
        // across rooms the discrete filters carry the co-location evidence).
        const int r = known_.RoomOfSurface(s);
        for (const auto& c : co) {
          if (c.room != r) continue;
          f.ApplyCoLocation(c.position, c.sim, cfg_.colocation_lambda_m);
          changed = true;
        }
      }
    }
    if (!changed) continue;
    if (!f.Normalize()) {
      spdlog::info("estimator: every particle of '{}' on '{}' vanished; re-initialising "
                   "uniformly on the surface",
                   o.name, known_.surfaces[s].name);
      f.InitUniform(rng_);
      report->reinitialised.push_back(o.name + "/" + known_.surfaces[s].name);
      continue;
    }
    f.Resample(rng_, jitter);
  }
}

std::vector<LlmQuery> Estimator::LgbuQueries(const ObjectState& o, const core::Observation& obs,
                                             int det_s,
                                             const std::vector<ResolvedDetection>& dets) const {
  const int S = static_cast<int>(known_.surfaces.size());
  const int R = static_cast<int>(known_.rooms.size());
  // The inspected location: the surface the detect aimed at, else where the object was
  // found, else the most visible surface.
  int loc = obs.looked_at_surface.empty() ? -1 : known_.SurfaceIndex(obs.looked_at_surface);
  if (loc < 0) loc = det_s;
  if (loc < 0) {
    double best = 0.0;
    for (int s = 0; s < S; ++s)
      if (o.visibility[s] > best) best = o.visibility[s], loc = s;
  }
  const int loc_room = loc >= 0 ? known_.RoomOfSurface(loc) : -1;
  double v_room = 0.0;
  if (loc_room >= 0) {
    for (int s : room_surfaces_[loc_room]) v_room += o.visibility[s];
    v_room /= room_surfaces_[loc_room].size();
  }
  const bool found_here = det_s >= 0 && (loc < 0 || det_s == loc);
  // Two decimals, as ParseLgbuContext prints a belief given as numbers: the precision a
  // language model can use, and an LGBU loop that revisits a belief asks the same prompt (a
  // cache hit) instead of one that differs in the third decimal.
  auto fmt = [](double p) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.2f", p);
    return std::string(buf);
  };
  std::vector<LlmQuery> out;
  for (LgbuLevel level : {LgbuLevel::kRoom, LgbuLevel::kSurface}) {
    const bool room = level == LgbuLevel::kRoom;
    // The surface question is bel(x_s | x_r) of the inspected room, the factor of the
    // hierarchical belief a look at one room informs; with no inspected location there is
    // nothing to ask about surfaces.
    if (!room && loc_room < 0) continue;
    nlohmann::json ctx;
    ctx["object"] = o.name;
    ctx["level"] = room ? "room" : "surface";
    std::vector<std::string> options;
    std::string text;
    if (room) {
      for (int r = 0; r < R; ++r) {
        options.push_back(RoomOption(known_.rooms[r]));
        text += (r ? ", " : "") + options.back() + ": " + fmt(o.room_prob[r]);
      }
    } else {
      ctx["room"] = known_.rooms[loc_room].name;
      for (int s : room_surfaces_[loc_room]) {
        options.push_back(SurfaceOption(known_, s));
        text += (text.empty() ? "" : ", ") + options.back() + ": " + fmt(o.surface_given_room[s]);
      }
    }
    ctx["belief"] = text;  // the gateway's LGBU context (llm/prompts.cpp ParseLgbuContext)
    if (loc < 0) {
      ctx["observation_location"] = "nowhere";
      ctx["visibility"] = 0.0;
    } else {
      ctx["observation_location"] = room ? RoomOption(known_.rooms[loc_room])
                                         : SurfaceOption(known_, loc);
      ctx["visibility"] = room ? v_room : o.visibility[loc];
    }
    ctx["result"] = found_here ? "found" : "not found";
    nlohmann::json co = nlohmann::json::array();
    for (const auto& r : dets) {
      if (r.d->object_class == o.name) continue;
      const bool same = room ? (loc_room >= 0 && known_.RoomOfSurface(r.surface) == loc_room)
                             : r.surface == loc;
      if (same) co.push_back(r.d->object_class);
    }
    ctx["co_detected"] = co;
    LlmQuery q;
    q.kind = QueryKind::kLgbu;
    q.object = o.name;
    q.options = std::move(options);
    q.context = ctx.dump();
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<LlmQuery> Estimator::BuildLgbuQueries(const core::Observation& obs) const {
  const std::string bad = ValidateObservation(known_, obs);
  if (!bad.empty()) throw std::invalid_argument("observation: " + bad);
  std::vector<ResolvedDetection> dets;
  for (size_t i = 0; i < obs.detections.size(); ++i) {
    const int s = ResolveSurface(obs.detections[i]);
    if (s < 0)
      throw std::invalid_argument("observation: detections[" + std::to_string(i) +
                                  "].surface: empty and the position is on no known surface");
    dets.push_back({&obs.detections[i], s});
  }
  std::vector<LlmQuery> out;
  for (const auto& o : objects_) {
    int det_s = -1;
    for (const auto& r : dets)
      if (r.d->object_class == o.name) det_s = r.surface;
    auto q = LgbuQueries(o, obs, det_s, dets);
    out.insert(out.end(), q.begin(), q.end());
  }
  return out;
}

void Estimator::ApplyLgbu(const LlmQuery& query, const LlmAnswer& answer) {
  if (query.kind != QueryKind::kLgbu) throw std::invalid_argument("ApplyLgbu: not an LGBU query");
  LgbuLevel level;
  int room = -1;  // surface level: the inspected room (LgbuQueries)
  try {
    const auto ctx = nlohmann::json::parse(query.context);
    const std::string l = ctx.at("level").get<std::string>();
    if (l == "room") level = LgbuLevel::kRoom;
    else if (l == "surface") level = LgbuLevel::kSurface;
    else throw std::invalid_argument("level '" + l + "'");
    if (level == LgbuLevel::kSurface) {
      const std::string name = ctx.at("room").get<std::string>();
      room = known_.RoomIndex(name);
      if (room < 0) throw std::invalid_argument("unknown room '" + name + "'");
    }
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("ApplyLgbu: bad query context: ") + e.what());
  }
  // Reuse the prior alignment (options by text) through a scratch SemanticInputs.
  SemanticInputs scratch;
  LlmQuery as_prior = query;
  as_prior.kind = QueryKind::kPriorRoom;
  StoreAnswer(as_prior, answer, &scratch);
  const std::vector<double>& dist = scratch.room_prior.at(query.object);
  if (spdlog::should_log(spdlog::level::debug)) {
    std::string text;
    for (size_t i = 0; i < dist.size(); ++i)
      text += (i ? ", " : "") + query.options[i] + " " + std::to_string(dist[i]);
    spdlog::debug("estimator: LGBU {} answer for '{}': {}", level == LgbuLevel::kRoom ? "room" : "surface",
                  query.object, text);
  }
  if (level == LgbuLevel::kRoom) return ApplyLgbu(query.object, level, dist);
  // Surface level: the inspected room's surfaces only; other rooms' conditionals stay.
  const auto& ss = room_surfaces_[room];
  if (dist.size() != ss.size())
    throw std::invalid_argument("ApplyLgbu: " + std::to_string(dist.size()) + " values for the " +
                                std::to_string(ss.size()) + " surfaces of room '" +
                                known_.rooms[room].name + "'");
  std::vector<double> p = dist;
  for (double& x : p) x = std::max(x, cfg_.lgbu_floor);
  NormalizeInPlace(&p, "LGBU surface answer");
  auto& o = Obj(query.object);
  for (size_t i = 0; i < ss.size(); ++i) o.surface_given_room[ss[i]] = p[i];
  ++seq_;
}

void Estimator::ApplyLgbu(const std::string& object, LgbuLevel level,
                          const std::vector<double>& dist) {
  auto& o = Obj(object);
  const size_t n = level == LgbuLevel::kRoom ? known_.rooms.size() : known_.surfaces.size();
  if (dist.size() != n)
    throw std::invalid_argument("ApplyLgbu: " + std::to_string(dist.size()) + " values for " +
                                std::to_string(n) + " options");
  std::vector<double> p = dist;
  for (double& x : p) {
    if (!std::isfinite(x) || x < 0.0) throw std::invalid_argument("ApplyLgbu: bad probability");
    x = std::max(x, cfg_.lgbu_floor);
  }
  if (level == LgbuLevel::kRoom) {
    NormalizeInPlace(&p, "LGBU room answer");
    o.room_prob = p;
  } else {
    for (const auto& ss : room_surfaces_) {
      double sum = 0.0;
      for (int s : ss) sum += p[s];
      for (int s : ss) o.surface_given_room[s] = sum > 0.0 ? p[s] / sum : 1.0 / ss.size();
    }
  }
  ++seq_;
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
