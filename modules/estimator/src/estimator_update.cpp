// Estimator: the hierarchical Bayes update of one observation (the paper's Sec. III-C): the
// room and surface beliefs with the visibility-aware observation model (Eqs. 5-7) and the
// pose particles of the surface looked at.
#include "coco/estimator/estimator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "coco/estimator/models.h"
#include "estimator_detail.h"

namespace coco::estimator {

namespace {
/// Two sightings of one object within this distance are the same placement [m].
constexpr double kSamePlaceM = 0.3;
// A detection proves that part of its surface was visible even when the particles say
// otherwise (e.g. all of them were removed there by a jittered earlier miss). Eq. 6 needs
// v > 0 for a detection; any positive value gives the same posterior when this is the only
// detection term (v multiplies every hypothesis), so a small floor is used.
constexpr double kMinDetectionVisibility = 1e-3;
}  // namespace

using detail::NormalizeInPlace;
using detail::ObjectOccluder;

std::vector<Estimator::ResolvedDetection> Estimator::ResolveDetections(
    const core::Observation& obs) const {
  std::vector<ResolvedDetection> dets;
  for (size_t i = 0; i < obs.detections.size(); ++i) {
    const int s = ResolveSurface(obs.detections[i]);
    if (s < 0)
      throw std::invalid_argument("observation: detections[" + std::to_string(i) +
                                  "].surface: empty and the position is on no known surface");
    dets.push_back({&obs.detections[i], s});
  }
  return dets;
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
  const std::vector<Resolved> dets = ResolveDetections(obs);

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

  // A remembered occluder (ApplyMemory) gives way to what this look says: its class detected
  // (the detection is the occluder now), or its place in view without it (it was moved).
  bool changed = false;
  for (auto it = detected_.begin(); it != detected_.end();) {
    const auto of_class = [&](const ResolvedDetection& r) {
      return r.d->object_class == it->second.cls;
    };
    if (it->second.remembered && (core::InFrustum(camera_, obs.camera, it->second.box.center) ||
                                  std::any_of(dets.begin(), dets.end(), of_class))) {
      it = detected_.erase(it);
      changed = true;
    } else {
      ++it;
    }
  }
  // Detected objects become dynamic occluders, for this look and later ones.
  if (!dets.empty() || changed) {
    for (const auto& r : dets) {
      const std::string id = r.d->object_id.empty() ? r.d->object_class : r.d->object_id;
      // The detector's extent when it gives one (a 2-D box and depth), else a small cube.
      detected_[id] = {
          ObjectOccluder("detected:" + id, r.d->position, r.d->size, cfg_.detected_object_half_m),
          r.d->object_class};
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
  // Eq. 3, room level: sum of seen particles over the room's surfaces / sum of n_{s,0}.
  // room_visibility mean: every n_{s,0} is N, so v_r is the mean of v_s over the room's
  // surfaces. belief_weighted: n_{s,0} in proportion to bel(x_s | x_r) (this update's prior),
  // so v_r = sum_s bel(x_s | x_r) v_s, the chance the look would have seen the object given
  // it is in the room. With a peaked belief the mean is far too small: a full miss on the
  // surface holding nearly all of a room's mass left the room nearly unchanged and moved the
  // mass to the room's other surfaces, look after look.
  const bool weighted = cfg_.room_visibility == "belief_weighted";
  std::vector<double> vr(R, 0.0);
  for (int r = 0; r < R; ++r) {
    for (int s : room_surfaces_[r])
      vr[r] += (weighted ? o.surface_given_room[s] : 1.0) * o.visibility[s];
    if (!weighted) vr[r] /= room_surfaces_[r].size();
    vr[r] = std::clamp(vr[r], 0.0, 1.0);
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
      spdlog::info(
          "estimator: every particle of '{}' on '{}' vanished; re-initialising "
          "uniformly on the surface",
          o.name, known_.surfaces[s].name);
      f.InitUniform(rng_);
      report->reinitialised.push_back(o.name + "/" + known_.surfaces[s].name);
      continue;
    }
    f.Resample(rng_, jitter);
  }
}

}  // namespace coco::estimator
