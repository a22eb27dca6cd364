#include "streams.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <stdexcept>

namespace coco::planner {

const StreamSpec kStreams[6] = {
    {"sample-poseb", StreamKind::kPoseB, 2, 1},
    {"inverse-visibility", StreamKind::kVisibility, 3, 3},
    {"sample-grasp", StreamKind::kGrasp, 1, 1},
    {"inverse-kinematics", StreamKind::kIk, 4, 1},
    {"sample-place-pose", StreamKind::kPlacePose, 2, 1},
    {"plan-base-motion", StreamKind::kMotion, 2, 1},
};

StreamKind KindOf(const std::string& name) {
  for (const auto& s : kStreams)
    if (name == s.name) return s.kind;
  throw std::invalid_argument("no C++ implementation for stream '" + name + "'");
}

namespace {
double HalfDiagonal(const core::Box& b) { return std::hypot(b.half.x(), b.half.y()); }
// A view that sees almost none of the surface's belief still costs a finite c_a / (bel x
// 1e-3) before the clip, so the planner can rank two such views.
constexpr double kMinViewShare = 1e-3;
}  // namespace

void FetchStreams::OnOptimistic(const StreamDecl& s, const std::vector<int>& in,
                                const std::vector<int>& out) {
  // A configuration within `reach` of the pose object `pose` (a view or a grasp conf).
  const auto conf_near = [this](int conf, int pose, Payload::Role role, double reach) {
    const Payload p = At(pose);
    Payload& q = At(conf);
    q.kind = Payload::kConf;
    q.role = role;
    q.pose = pose;
    q.anchor = p.anchor;
    q.slack = p.slack + reach;
  };
  switch (KindOf(s.name)) {
    case StreamKind::kPoseB:
    case StreamKind::kPlacePose: {
      const core::Box& b = h_.surfaces[At(in[1]).index].box;
      Payload& p = At(out[0]);
      p.kind = Payload::kPoint;
      p.index = At(in[1]).index;
      p.anchor = b.center.head<2>();
      p.slack = HalfDiagonal(b);
      break;
    }
    case StreamKind::kVisibility:
      conf_near(out[2], in[1], Payload::kView, cfg_.vis_max_dist_m);
      At(out[0]).kind = Payload::kHead;
      At(out[1]).kind = Payload::kHead;
      break;
    case StreamKind::kGrasp:
      At(out[0]).kind = Payload::kGrasp;
      break;
    case StreamKind::kIk:
      conf_near(out[0], in[1], Payload::kGraspConf, robot_.reach_m);
      break;
    case StreamKind::kMotion: {
      Payload& t = At(out[0]);
      t.kind = Payload::kTraj;
      t.q1 = in[0];
      t.q2 = in[1];
      break;
    }
  }
}

bool FetchStreams::Evaluate(const StreamDecl& s, const std::vector<int>& in, int call,
                            ObjectTable* objects, std::vector<int>* out) {
  auto add = [&](const std::string& prefix) {
    const int id = objects->Add(prefix + std::to_string(objects->size()));
    out->push_back(id);
    return id;
  };
  core::Rng rng(core::DeriveSeed(seed_, s.name + "/" + objects->name(in.back()) + "/" +
                                            objects->name(in.front()) + "/" +
                                            std::to_string(call)));
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  switch (KindOf(s.name)) {
    case StreamKind::kPoseB: {
      const int si = At(in[1]).index;
      Eigen::Vector3d point;
      if (!BeliefPose(si, call, &rng, &point)) return false;
      Payload& p = At(add("pb"));
      p.kind = Payload::kPoint;
      p.index = si;
      p.point = point;
      p.anchor = point.head<2>();
      return true;
    }
    case StreamKind::kPlacePose: {
      const int si = At(in[1]).index;
      const core::Box& b = h_.surfaces[si].box;
      // The arm cannot reach above arm_max_height_m: no place pose there, whatever the
      // sample (lets the instance be given up after stream_max_failures calls).
      if (call >= cfg_.place_max_samples || b.TopZ() > robot_.arm_max_height_m) return false;
      const double ix = std::max(0.0, b.half.x() - cfg_.place_inset_m);
      const double iy = std::max(0.0, b.half.y() - cfg_.place_inset_m);
      const Eigen::Vector3d local((2 * u01(rng) - 1) * ix, (2 * u01(rng) - 1) * iy, b.half.z());
      Payload& p = At(add("p"));
      p.kind = Payload::kPoint;
      p.index = si;
      p.point = b.ToWorld(local);
      p.anchor = p.point.head<2>();
      return true;
    }
    case StreamKind::kVisibility: {
      const Payload pb = At(in[1]);
      core::Pose2 base;
      Payload head;
      double share = -1.0;
      if (!InverseVisibility(pb, &rng, &base, &head, &share)) return false;
      for (int k = 0; k < 2; ++k) {
        Payload& hq = At(add(k == 0 ? "hq" : "ht"));
        hq.kind = Payload::kHead;
        hq.pan = head.pan;
        hq.tilt = head.tilt;
        hq.height = head.height;
      }
      const int q = add("q");
      SetConf(q, base);
      At(q).role = Payload::kView;
      At(q).pose = in[1];
      At(q).share = share;
      return true;
    }
    case StreamKind::kGrasp: {
      if (call > 0) return false;  // one top grasp (simplified hand)
      At(add("g")).kind = Payload::kGrasp;
      return true;
    }
    case StreamKind::kIk: {
      const Payload p = At(in[1]);
      core::Pose2 base;
      if (!InverseKinematics(p, &rng, &base)) return false;
      const int q = add("q");
      SetConf(q, base);
      At(q).role = Payload::kGraspConf;
      At(q).pose = in[1];
      return true;
    }
    case StreamKind::kMotion: {
      if (in[0] == in[1]) return false;
      const core::Pose2 a = At(in[0]).conf, b = At(in[1]).conf;
      std::vector<core::Pose2> path;
      const MotionStatus st = motion_.Plan(a, b, deadline_, rng(), &path);
      if (st != MotionStatus::kStraight && st != MotionStatus::kGridPath &&
          st != MotionStatus::kPlanned)
        return false;
      Payload& t = At(add("t"));
      t.kind = Payload::kTraj;
      t.path = std::move(path);
      t.q1 = in[0];
      t.q2 = in[1];
      return true;
    }
  }
  return false;
}

// Base motions a determinised fetch plan can use: from the start; from a view pose to a
// grasp pose for the same belief pose (detect, then pick); between grasp poses of two
// different poses (pick, then place). Prunes the O(N^2) motion clique to O(N).
bool FetchStreams::Relevant(const StreamDecl& s, const std::vector<int>& in) {
  if (&s != motion_decl_) {  // pointer test: this runs for every candidate binding
    if (motion_decl_ || KindOf(s.name) != StreamKind::kMotion) return true;
    motion_decl_ = &s;
  }
  if (in[0] == in[1]) return false;
  const Payload& a = At(in[0]);
  const Payload& b = At(in[1]);
  if (a.role == Payload::kStart) return true;
  if (a.role == Payload::kView) return b.role == Payload::kGraspConf && b.pose == a.pose;
  if (a.role == Payload::kGraspConf)
    return b.role == Payload::kGraspConf && b.pose != a.pose && At(b.pose).index == goal_surface;
  return false;
}

double FetchStreams::Cost(const std::string& fn, const std::vector<int>& args) {
  if (fn == "detectcost") {
    // bel(x_r, x_s, x_p0): the surface's belief times the share of it the view sees
    // (detect_cost.view_share; the share InverseVisibility chose the view by). An
    // optimistic view has no share yet (-1) and keeps c_a / bel(x_r, x_s), a lower bound.
    double bel = belief_ ? belief_->SurfaceJoint(h_, At(args[1]).index) : 0.0;
    if (cfg_.detect_cost.view_share && args.size() > 4) {
      const double share = At(args[4]).share;
      if (share >= 0.0) bel *= std::max(share, kMinViewShare);
    }
    return core::DetectCost(bel, cfg_.detect_cost.c_a, cfg_.detect_cost.max);
  }
  if (fn == "movecost") {
    const Payload& t = At(args[0]);
    if (t.q1 == t.q2) return kInfCost;
    if (!t.path.empty()) return 1.0 + core::PathLength(t.path);
    const Payload& a = At(t.q1);
    const Payload& b = At(t.q2);
    return 1.0 + std::max(0.0, geo_->Distance(a.anchor, b.anchor) - a.slack - b.slack);
  }
  throw std::invalid_argument("no C++ implementation for cost function '" + fn + "'");
}

void FetchStreams::SetConf(int id, const core::Pose2& q) {
  Payload& c = At(id);
  c.kind = Payload::kConf;
  c.conf = q;
  c.anchor = q.xy();
  c.slack = 0.0;
}

// The call-th heaviest particle of (target, surface); uniform on the top face when the
// belief carries no particles for that surface.
bool FetchStreams::BeliefPose(int si, int call, core::Rng* rng, Eigen::Vector3d* point) {
  const std::vector<core::Particle>* parts = nullptr;
  if (belief_ && static_cast<int>(belief_->particles.size()) > si) parts = &belief_->particles[si];
  if (parts && !parts->empty()) {
    if (call >= static_cast<int>(parts->size())) return false;
    std::vector<int> order(parts->size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return (*parts)[a].weight > (*parts)[b].weight; });
    *point = (*parts)[order[call]].position;
    return true;
  }
  if (call >= 16) return false;
  const core::Box& b = h_.surfaces[si].box;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  *point = b.ToWorld({u(*rng) * b.half.x(), u(*rng) * b.half.y(), b.half.z()});
  return true;
}

// Where the object may be on surface si, as weighted points for judging a view: the
// belief's particles there, else a 5 x 5 grid on the top face.
const std::vector<core::Particle>& FetchStreams::Probes(int si) {
  auto it = probes_.find(si);
  if (it != probes_.end()) return it->second;
  std::vector<core::Particle>& out = probes_[si];
  if (belief_ && static_cast<int>(belief_->particles.size()) > si) out = belief_->particles[si];
  if (out.empty()) {
    const core::Box& b = h_.surfaces[si].box;
    for (int i = 0; i < 5; ++i)
      for (int j = 0; j < 5; ++j)
        out.push_back({b.ToWorld({(i / 2.0 - 1.0) * 0.8 * b.half.x(),
                                  (j / 2.0 - 1.0) * 0.8 * b.half.y(), b.half.z()}),
                       1.0});
  }
  return out;
}

// Share of the probes' weight visible from `cp` (frustum + ray casts when a model is given).
double FetchStreams::Coverage(const core::CameraPose& cp,
                              const std::vector<core::Particle>& probes) {
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(probes.size());
  for (const auto& p : probes) pts.push_back(p.position);
  std::vector<uint8_t> mask(pts.size(), 0);
  if (vis_) {
    vis_->Visible(cp, pts, &mask);
  } else {
    for (size_t i = 0; i < pts.size(); ++i) mask[i] = core::InFrustum(cam_, cp, pts[i]) ? 1 : 0;
  }
  double seen = 0.0, total = 0.0;
  for (size_t i = 0; i < probes.size(); ++i) {
    total += probes[i].weight;
    if (mask[i]) seen += probes[i].weight;
  }
  return total > 0.0 ? seen / total : 0.0;
}

// A base pose on the ring around the belief pose, facing it, and a head configuration
// (pan, tilt, camera height) that sees it. The height is chosen per base pose: the one whose
// view covers the largest share of the surface's belief, the lowest unless a higher one
// gains view_height_min_gain (a 1.3 m shelf top is invisible from a 1.0 m head).
bool FetchStreams::InverseVisibility(const Payload& pb, core::Rng* rng, core::Pose2* base,
                                     Payload* head, double* share_out) {
  std::uniform_real_distribution<double> ur(cfg_.vis_min_dist_m, cfg_.vis_max_dist_m);
  std::uniform_real_distribution<double> ua(-core::kPi, core::kPi);
  const int surface_room = h_.RoomOfSurface(pb.index);
  const double radius = robot_.base_radius_m + cfg_.clearance_m;
  const int nh = std::max(1, cfg_.view_heights);
  const std::vector<core::Particle>* probes = pb.index >= 0 ? &Probes(pb.index) : nullptr;
  // Of the first sample_candidates valid samples keep the one that sees most of the
  // surface's belief; among those within view_height_min_gain of it, the nearest (by path)
  // to the robot, which shortens the first move.
  struct Candidate {
    core::Pose2 base;
    Payload head;
    double share = 0.0, distance = 0.0;
  };
  std::vector<Candidate> found;
  for (int i = 0; i < cfg_.vis_attempts && static_cast<int>(found.size()) < cfg_.sample_candidates;
       ++i) {
    const double r = ur(*rng), th = ua(*rng);
    const Eigen::Vector2d xy = pb.point.head<2>() + r * Eigen::Vector2d(std::cos(th), std::sin(th));
    const Eigen::Vector2d d = pb.point.head<2>() - xy;
    core::Pose2 q{xy.x(), xy.y(), std::atan2(d.y(), d.x())};
    const int room = h_.RoomAt(xy);
    if (room < 0) continue;
    // Without a ray-cast model, walls are the occluders: look from the surface's room.
    if (!vis_ && room != surface_room) continue;
    if (!world_.Free(xy, radius)) continue;
    Payload view;
    double view_share = -1.0;
    for (int k = 0; k < nh; ++k) {
      const double hgt = nh == 1 ? cam_.min_height_m
                                 : cam_.min_height_m + (cam_.max_height_m - cam_.min_height_m) * k /
                                                           static_cast<double>(nh - 1);
      double p = 0, t = 0;
      core::AimHead(cam_, q, hgt, pb.point, &p, &t);
      if (p < robot_.pan_min_rad || p > robot_.pan_max_rad || t < robot_.tilt_min_rad ||
          t > robot_.tilt_max_rad)
        continue;
      const core::CameraPose cp = core::CameraFromRobot(cam_, q, p, t, hgt);
      if (!core::InFrustum(cam_, cp, pb.point)) continue;
      if (vis_) {
        std::vector<uint8_t> mask;
        vis_->Visible(cp, {pb.point}, &mask);
        if (mask.empty() || !mask[0]) continue;
      }
      const double share = probes ? Coverage(cp, *probes) : 0.0;
      if (view_share < 0.0 || share >= view_share + cfg_.view_height_min_gain) {
        view_share = share;
        view.pan = p;
        view.tilt = t;
        view.height = hgt;
      }
    }
    if (view_share < 0.0) continue;  // no height sees the belief pose from here
    found.push_back({q, view, view_share, geo_->Distance(xy, start_)});
  }
  if (found.empty()) return false;
  double top = 0.0;
  for (const auto& c : found) top = std::max(top, c.share);
  const Candidate* best = nullptr;
  for (const auto& c : found)
    if (c.share >= top - cfg_.view_height_min_gain && (!best || c.distance < best->distance))
      best = &c;
  *base = best->base;
  *head = best->head;
  if (share_out) *share_out = probes ? best->share : -1.0;
  return true;
}

// The arm reaches over furniture and clutter but not through a wall: true iff the
// straight reach from the base centre to the point crosses a wall footprint (2 cm steps).
bool FetchStreams::ArmCrossesWall(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
  const double len = (to - from).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / 0.02)));
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d q = from + (to - from) * (static_cast<double>(i) / n);
    for (const auto& w : h_.walls)
      if (w.FootprintContains(q)) return true;
  }
  return false;
}

// Simplified HSR arm: reachable iff the point is within [min_reach, reach] of the base
// centre horizontally, the reach crosses no wall, and the surface top is at most
// arm_max_height.
bool FetchStreams::InverseKinematics(const Payload& p, core::Rng* rng, core::Pose2* base) {
  if (p.index >= 0 && h_.surfaces[p.index].box.TopZ() > robot_.arm_max_height_m) return false;
  const double radius = robot_.base_radius_m + cfg_.clearance_m;
  const double rmin = std::max(robot_.min_reach_m, 0.0);
  std::uniform_real_distribution<double> ur(rmin, robot_.reach_m);
  std::uniform_real_distribution<double> ua(-core::kPi, core::kPi);
  // Of the first sample_candidates valid samples keep the one nearest (by path) to where
  // the robot goes next: the goal surface for a pick, the robot's start for a place.
  const Eigen::Vector2d toward =
      (p.index >= 0 && p.index != goal_surface)
          ? Eigen::Vector2d(h_.surfaces[goal_surface].box.center.head<2>())
          : start_;
  int found = 0;
  double best = kInfCost;
  for (int i = 0; i < cfg_.ik_attempts && found < cfg_.sample_candidates; ++i) {
    const double r = ur(*rng), th = ua(*rng);
    const Eigen::Vector2d xy = p.point.head<2>() + r * Eigen::Vector2d(std::cos(th), std::sin(th));
    if (h_.RoomAt(xy) < 0) continue;
    if (!world_.Free(xy, radius)) continue;
    if (ArmCrossesWall(xy, p.point.head<2>())) continue;
    ++found;
    const double score = geo_->Distance(xy, toward);
    if (score < best) {
      best = score;
      const Eigen::Vector2d d = p.point.head<2>() - xy;
      *base = {xy.x(), xy.y(), std::atan2(d.y(), d.x())};
    }
  }
  return found > 0;
}

}  // namespace coco::planner
