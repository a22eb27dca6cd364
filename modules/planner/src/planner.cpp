#include "coco/planner/planner.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <map>
#include <numeric>
#include <random>
#include <stdexcept>

#include "coco/core/util.h"
#include "coco/planner/focused.h"

namespace coco::planner {

void PlannerConfig::Read(core::ConfigReader& r) {
  r.Get("domain_file", &domain_file);
  r.Get("stream_file", &stream_file);
  r.GetChoice("heuristic", &heuristic, {"hff", "hadd", "hmax", "blind"});
  r.Get("search_weight", &search_weight);
  r.Get("default_time_budget_s", &default_time_budget_s, core::Range::Positive());
  r.Get("vis_min_dist_m", &vis_min_dist_m, core::Range::NonNegative());
  r.Get("vis_max_dist_m", &vis_max_dist_m, core::Range::Positive());
  r.Get("vis_attempts", &vis_attempts, core::Range::Between(1, 1e6));
  r.Get("view_heights", &view_heights, core::Range::Between(1, 20));
  r.Get("view_height_min_gain", &view_height_min_gain, core::Range::Unit());
  r.Get("ik_attempts", &ik_attempts, core::Range::Between(1, 1e6));
  r.Get("place_inset_m", &place_inset_m, core::Range::NonNegative());
  r.Get("place_max_samples", &place_max_samples, core::Range::Between(1, 1e6));
  r.Get("clearance_m", &clearance_m, core::Range::NonNegative());
  r.Get("collision_step_m", &collision_step_m, core::Range::Positive());
  r.Get("robot_height_m", &robot_height_m, core::Range::Positive());
  r.GetChoice("motion_planner", &motion_planner, {"rrtconnect", "prm"});
  r.Get("motion_time_s", &motion_time_s, core::Range::Positive());
  r.Get("ompl_seed", &ompl_seed, core::Range::NonNegative());
  r.Get("max_optimistic_level", &max_optimistic_level, core::Range::Between(1, 10));
  r.Get("stream_max_failures", &stream_max_failures, core::Range::Between(1, 1000));
  r.Get("stream_max_fruitless", &stream_max_fruitless, core::Range::Between(0, 1000));
  r.Get("max_iterations", &max_iterations, core::Range::Between(1, 100000));
  r.Get("cost_slack", &cost_slack, core::Range::NonNegative());
  r.Get("geodesic_cell_m", &geodesic_cell_m, core::Range::Between(0.02, 5.0));
  r.Get("sample_candidates", &sample_candidates, core::Range::Between(1, 1000));
  r.Get("grid_paths", &grid_paths);
  r.Get("belief_wait_s", &belief_wait_s, core::Range::NonNegative());
  r.Get("world_wait_s", &world_wait_s, core::Range::NonNegative());
  if (vis_max_dist_m <= vis_min_dist_m) r.Fail("vis_max_dist_m", "must exceed vis_min_dist_m");
}


namespace {

enum class StreamKind { kPoseB, kVisibility, kGrasp, kIk, kPlacePose, kMotion };

struct StreamSpec {
  const char* name;
  StreamKind kind;
  size_t inputs, outputs;
};
constexpr StreamSpec kStreams[] = {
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

// What an object stands for. Optimistic objects carry only an anchor for cost bounds.
struct Payload {
  enum Kind { kNone, kItem, kSurface, kRoom, kPoint, kConf, kHead, kGrasp, kTraj } kind = kNone;
  int index = -1;                 // surface / room index; surface of a point
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  core::Pose2 conf;
  double pan = 0.0, tilt = 0.0, height = 0.0;  // head: joints [rad], camera height [m]
  std::vector<core::Pose2> path;
  Eigen::Vector2d anchor = Eigen::Vector2d::Zero();  // the value is within `slack` of it [m]
  double slack = 0.0;
  int q1 = -1, q2 = -1;  // trajectory end confs
  enum Role { kNoRole, kStart, kView, kGraspConf } role = kNoRole;  // confs
  int pose = -1;         // view / grasp confs: the pose object they were made for
};

double HalfDiagonal(const core::Box& b) { return std::hypot(b.half.x(), b.half.y()); }

class Evaluator : public StreamEvaluator {
 public:
  Evaluator(const core::Household& h, const PlannerConfig& cfg, const core::CameraConfig& cam,
            const core::RobotConfig& robot, const core::VisibilityModel* vis,
            const CollisionWorld& world, const BaseMotionPlanner& motion, GeodesicMap* geo,
            const core::ObjectBelief* belief, const core::Pose2& start, uint64_t seed,
            double deadline_s)
      : h_(h), cfg_(cfg), cam_(cam), robot_(robot), vis_(vis), world_(world), motion_(motion),
        geo_(geo), belief_(belief), start_(start.xy()), seed_(seed), deadline_(deadline_s) {}

  std::deque<Payload> payload;  // deque: At() may grow it while references are held
  int goal_surface = -1;

  Payload& At(int id) {
    if (static_cast<int>(payload.size()) <= id) payload.resize(id + 1);
    return payload[id];
  }

  void OnOptimistic(const StreamDecl& s, const std::vector<int>& in,
                    const std::vector<int>& out) override {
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
      case StreamKind::kVisibility: {
        const Payload pb = At(in[1]);
        Payload& q = At(out[2]);
        q.kind = Payload::kConf;
        q.role = Payload::kView;
        q.pose = in[1];
        q.anchor = pb.anchor;
        q.slack = pb.slack + cfg_.vis_max_dist_m;
        At(out[0]).kind = Payload::kHead;
        At(out[1]).kind = Payload::kHead;
        break;
      }
      case StreamKind::kGrasp: At(out[0]).kind = Payload::kGrasp; break;
      case StreamKind::kIk: {
        const Payload p = At(in[1]);
        Payload& q = At(out[0]);
        q.kind = Payload::kConf;
        q.role = Payload::kGraspConf;
        q.pose = in[1];
        q.anchor = p.anchor;
        q.slack = p.slack + robot_.reach_m;
        break;
      }
      case StreamKind::kMotion: {
        Payload& t = At(out[0]);
        t.kind = Payload::kTraj;
        t.q1 = in[0];
        t.q2 = in[1];
        break;
      }
    }
  }

  bool Evaluate(const StreamDecl& s, const std::vector<int>& in, int call, ObjectTable* objects,
                std::vector<int>* out) override {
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
        if (!InverseVisibility(pb, &rng, &base, &head)) return false;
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
  bool Relevant(const StreamDecl& s, const std::vector<int>& in) override {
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

  double Cost(const std::string& fn, const std::vector<int>& args) override {
    if (fn == "detectcost") {
      const double bel = belief_ ? belief_->SurfaceJoint(h_, At(args[1]).index) : 0.0;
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

  void SetConf(int id, const core::Pose2& q) {
    Payload& c = At(id);
    c.kind = Payload::kConf;
    c.conf = q;
    c.anchor = q.xy();
    c.slack = 0.0;
  }

 private:
  // The call-th heaviest particle of (target, surface); uniform on the top face when the
  // belief carries no particles for that surface.
  bool BeliefPose(int si, int call, core::Rng* rng, Eigen::Vector3d* point) {
    const std::vector<core::Particle>* parts = nullptr;
    if (belief_ && static_cast<int>(belief_->particles.size()) > si) parts = &belief_->particles[si];
    if (parts && !parts->empty()) {
      if (call >= static_cast<int>(parts->size())) return false;
      std::vector<int> order(parts->size());
      std::iota(order.begin(), order.end(), 0);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        return (*parts)[a].weight > (*parts)[b].weight;
      });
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
  const std::vector<core::Particle>& Probes(int si) {
    auto it = probes_.find(si);
    if (it != probes_.end()) return it->second;
    std::vector<core::Particle>& out = probes_[si];
    if (belief_ && static_cast<int>(belief_->particles.size()) > si)
      out = belief_->particles[si];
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
  double Coverage(const core::CameraPose& cp, const std::vector<core::Particle>& probes) {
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
  bool InverseVisibility(const Payload& pb, core::Rng* rng, core::Pose2* base, Payload* head) {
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
    for (int i = 0; i < cfg_.vis_attempts &&
                    static_cast<int>(found.size()) < cfg_.sample_candidates;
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
                                   : cam_.min_height_m + (cam_.max_height_m - cam_.min_height_m) *
                                                             k / static_cast<double>(nh - 1);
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
    return true;
  }

  // The arm reaches over furniture and clutter but not through a wall: true iff the
  // straight reach from the base centre to the point crosses a wall footprint (2 cm steps).
  bool ArmCrossesWall(const Eigen::Vector2d& from, const Eigen::Vector2d& to) const {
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
  bool InverseKinematics(const Payload& p, core::Rng* rng, core::Pose2* base) {
    if (p.index >= 0 && h_.surfaces[p.index].box.TopZ() > robot_.arm_max_height_m) return false;
    const double radius = robot_.base_radius_m + cfg_.clearance_m;
    const double rmin = std::max(robot_.min_reach_m, 0.0);
    std::uniform_real_distribution<double> ur(rmin, robot_.reach_m);
    std::uniform_real_distribution<double> ua(-core::kPi, core::kPi);
    // Of the first sample_candidates valid samples keep the one nearest (by path) to where
    // the robot goes next: the goal surface for a pick, the robot's start for a place.
    const Eigen::Vector2d toward = (p.index >= 0 && p.index != goal_surface)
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

  const core::Household& h_;
  const PlannerConfig& cfg_;
  const core::CameraConfig& cam_;
  const core::RobotConfig& robot_;
  const core::VisibilityModel* vis_;
  const CollisionWorld& world_;
  const BaseMotionPlanner& motion_;
  GeodesicMap* geo_;
  const StreamDecl* motion_decl_ = nullptr;
  const core::ObjectBelief* belief_;
  std::map<int, std::vector<core::Particle>> probes_;  // Probes() per surface, this solve
  Eigen::Vector2d start_;
  uint64_t seed_;
  double deadline_;
};

Heuristic ParseHeuristic(const std::string& s) {
  if (s == "hadd") return Heuristic::kHAdd;
  if (s == "hmax") return Heuristic::kHMax;
  if (s == "blind") return Heuristic::kBlind;
  return Heuristic::kHff;
}

void CheckSchema(const Domain& d, const std::string& name, size_t params) {
  for (const auto& a : d.actions)
    if (a.name == name) {
      if (a.params.size() != params)
        throw PddlError(d.source + ": action '" + name + "' must have " + std::to_string(params) +
                        " parameters (the planner reads them by position)");
      return;
    }
  throw PddlError(d.source + ": the planner needs action '" + name + "'");
}

}  // namespace

Planner::Planner(const core::Household& known, const PlannerConfig& config,
                 const core::CameraConfig& camera, const core::RobotConfig& robot,
                 core::VisibilityModel* visibility)
    : known_(known), cfg_(config), cam_(camera), robot_(robot), vis_(visibility) {
  domain_ = LoadDomain(cfg_.domain_file);
  streams_ = LoadStreams(cfg_.stream_file, &domain_);
  CheckSchema(domain_, "move_base", 3);
  CheckSchema(domain_, "detect", 7);
  CheckSchema(domain_, "pick", 5);
  CheckSchema(domain_, "place", 5);
  for (const char* f : {"detectcost", "movecost"})
    if (!domain_.functions.count(f))
      throw PddlError(domain_.source + ": the planner needs function '" + f + "'");
  for (const auto& spec : kStreams) {
    const StreamDecl* s = streams_.Find(spec.name);
    if (!s) throw PddlError(cfg_.stream_file + ": the planner needs stream '" + spec.name + "'");
    if (s->inputs.size() != spec.inputs || s->outputs.size() != spec.outputs)
      throw PddlError(cfg_.stream_file + ": stream '" + spec.name + "' must have " +
                      std::to_string(spec.inputs) + " inputs and " + std::to_string(spec.outputs) +
                      " outputs (the planner reads them by position)");
  }
  for (const auto& s : streams_.streams) KindOf(s.name);
  heuristic_ = ParseHeuristic(cfg_.heuristic);
  world_ = std::make_unique<CollisionWorld>(known_, cfg_.robot_height_m, robot_.drive_over_height_m);
  MotionOptions mo;
  mo.radius_m = robot_.base_radius_m + cfg_.clearance_m;
  mo.footprint_radius_m = robot_.base_radius_m;
  mo.step_m = cfg_.collision_step_m;
  mo.planner = cfg_.motion_planner;
  mo.max_time_s = cfg_.motion_time_s;
  geodesic_ = std::make_unique<GeodesicMap>(*world_, cfg_.geodesic_cell_m, robot_.base_radius_m);
  motion_ = std::make_unique<BaseMotionPlanner>(*world_, mo,
                                                cfg_.grid_paths ? geodesic_.get() : nullptr);
  SeedOmplOnce(static_cast<uint64_t>(cfg_.ompl_seed));
}

Planner::~Planner() = default;

PlanResult Planner::Solve(const PlanRequest& req, const core::BeliefState& belief) {
  const double t0 = core::MonotonicSeconds();
  PlanResult res;
  auto invalid = [&](const std::string& why) {
    res.status = PlanStatus::kInvalidInput;
    res.reason = why;
    res.planning_time_s = core::MonotonicSeconds() - t0;
    return res;
  };
  const core::Household& h = known_;
  // Views must look past the objects seen so far (the estimator's occluders): a view whose
  // line of sight a cereal box blocked is not proposed again.
  if (vis_) vis_->SetDynamicOccluders(belief.occluders);
  const int goal_s = h.SurfaceIndex(req.goal_surface);
  if (goal_s < 0) return invalid("goal surface '" + req.goal_surface + "' is not in the layout");
  if (req.target_object.empty()) return invalid("no target object");
  const bool holding = !req.robot.held_object.empty();
  if (holding && req.robot.held_object != req.target_object)
    return invalid("robot holds '" + req.robot.held_object + "', not the target '" +
                   req.target_object + "'");
  const core::ObjectBelief* bel = belief.Find(req.target_object);
  if (!holding) {
    if (!bel) return invalid("belief has no entry for target '" + req.target_object + "'");
    if (bel->room_prob.size() != h.rooms.size() ||
        bel->surface_given_room.size() != h.surfaces.size())
      return invalid("belief for '" + req.target_object + "' has " +
                     std::to_string(bel->room_prob.size()) + " rooms and " +
                     std::to_string(bel->surface_given_room.size()) +
                     " surfaces; the layout has " + std::to_string(h.rooms.size()) + " and " +
                     std::to_string(h.surfaces.size()));
    if (!bel->particles.empty() && bel->particles.size() != h.surfaces.size())
      return invalid("belief particles for '" + req.target_object + "' are not one list per surface");
    if (bel->found && (bel->found_surface < 0 ||
                       bel->found_surface >= static_cast<int>(h.surfaces.size())))
      return invalid("belief says found but found_surface is out of range");
  }
  const Eigen::Vector2d start = req.robot.base.xy();
  if (!world_->Free(start, robot_.base_radius_m))
    return invalid("robot start (" + std::to_string(start.x()) + ", " + std::to_string(start.y()) +
                   ") is in collision or outside the household");

  const double budget = req.time_budget_s > 0 ? req.time_budget_s : cfg_.default_time_budget_s;
  const double deadline = t0 + budget;
  const int64_t ompl_before = motion_->num_ompl_calls();
  Evaluator ev(h, cfg_, cam_, robot_, vis_, *world_, *motion_, geodesic_.get(), bel,
               req.robot.base, req.seed, deadline);
  ev.goal_surface = goal_s;
  ObjectTable objects;
  std::vector<Fact> init;
  const int item = objects.Add("item");
  ev.At(item).kind = Payload::kItem;
  init.push_back({"isitem", {item}});
  std::vector<int> room_obj, surf_obj;
  for (size_t r = 0; r < h.rooms.size(); ++r) {
    room_obj.push_back(objects.Add("r" + std::to_string(r)));
    ev.At(room_obj.back()).kind = Payload::kRoom;
    ev.At(room_obj.back()).index = static_cast<int>(r);
    init.push_back({"isroom", {room_obj.back()}});
  }
  for (size_t s = 0; s < h.surfaces.size(); ++s) {
    surf_obj.push_back(objects.Add("s" + std::to_string(s)));
    ev.At(surf_obj.back()).kind = Payload::kSurface;
    ev.At(surf_obj.back()).index = static_cast<int>(s);
    init.push_back({"issurf", {surf_obj.back()}});
    init.push_back({"inroom", {surf_obj.back(), room_obj[h.RoomOfSurface(static_cast<int>(s))]}});
  }
  const int q0 = objects.Add("q_start");
  ev.SetConf(q0, req.robot.base);
  ev.At(q0).role = Payload::kStart;
  init.push_back({"bconf", {q0}});
  init.push_back({"atbconf", {q0}});
  init.push_back({"placeable", {item, surf_obj[goal_s]}});
  if (holding) {
    const int g0 = objects.Add("g_held");
    ev.At(g0).kind = Payload::kGrasp;
    init.push_back({"grasp", {item, g0}});
    init.push_back({"holding", {item, g0}});
    init.push_back({"found", {item}});
  } else {
    init.push_back({"handempty", {}});
    if (bel->found) {
      const int pf = objects.Add("p_found");
      Payload& p = ev.At(pf);
      p.kind = Payload::kPoint;
      p.index = bel->found_surface;
      p.point = bel->found_position;
      p.anchor = p.point.head<2>();
      const int sf = surf_obj[bel->found_surface];
      init.push_back({"found", {item}});
      init.push_back({"pose", {item, pf, sf}});
      init.push_back({"atposeb", {item, pf}});
      init.push_back({"supported", {item, pf, sf}});
      init.push_back({"at", {item, sf}});
    } else {
      for (size_t s = 0; s < h.surfaces.size(); ++s)
        if (bel->SurfaceJoint(h, static_cast<int>(s)) > 0.0)
          init.push_back({"searchable", {item, surf_obj[s]}});
    }
  }
  const std::vector<Fact> goal{{"at", {item, surf_obj[goal_s]}}};

  FocusedOptions fo;
  fo.search.heuristic = heuristic_;
  fo.search.weight = cfg_.search_weight;
  fo.max_level = cfg_.max_optimistic_level;
  fo.max_failures = cfg_.stream_max_failures;
  fo.max_fruitless = cfg_.stream_max_fruitless;
  fo.max_iterations = cfg_.max_iterations;
  fo.cost_slack = cfg_.cost_slack;
  fo.deadline_s = deadline;
  FocusedSolver solver(domain_, streams_, &objects, &ev);
  const FocusedResult fr = solver.Solve(init, goal, fo);
  res.iterations = fr.iterations;
  res.stream_calls = fr.stream_calls;
  res.stream_failures = fr.stream_failures;
  res.ompl_calls = motion_->num_ompl_calls() - ompl_before;
  if (fr.status != SearchStatus::kSolved) {
    res.status = fr.status == SearchStatus::kTimeout ? PlanStatus::kTimeout : PlanStatus::kNoPlan;
    res.reason = fr.reason;
    res.planning_time_s = core::MonotonicSeconds() - t0;
    return res;
  }
  res.status = PlanStatus::kSolved;
  res.reason = fr.reason;  // "" or why the search stopped early with its best plan
  res.total_cost = fr.cost;
  for (const auto& step : fr.plan) {
    const std::string& name = domain_.actions[step.schema].name;
    const auto& a = step.args;
    core::Action act;
    act.cost = step.cost;
    auto set_place = [&](int point_obj, int surf) {
      act.object = req.target_object;
      const int si = ev.At(surf).index;
      act.surface = h.surfaces[si].name;
      act.room = h.surfaces[si].room;
      act.target = ev.At(point_obj).point;
    };
    if (name == "move_base") {
      act.kind = core::ActionKind::kMoveBase;
      act.path = ev.At(a[2]).path;
    } else if (name == "detect") {
      act.kind = core::ActionKind::kDetect;
      set_place(a[3], a[1]);
      act.head_pan = ev.At(a[5]).pan;
      act.head_tilt = ev.At(a[5]).tilt;
      act.head_height_m = ev.At(a[5]).height;
      // The bel(x_r, x_s) the cost was charged for (core::DetectCost), reported by the executor.
      act.belief = bel ? bel->SurfaceJoint(h, ev.At(a[1]).index) : 0.0;
    } else if (name == "pick") {
      act.kind = core::ActionKind::kPick;
      set_place(a[1], a[2]);
    } else {
      act.kind = core::ActionKind::kPlace;
      set_place(a[1], a[2]);
    }
    res.actions.push_back(std::move(act));
  }
  res.planning_time_s = core::MonotonicSeconds() - t0;
  return res;
}

}  // namespace coco::planner
