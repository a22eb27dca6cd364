#include "coco/simulator/simulator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "coco/core/robot_limits.h"

namespace coco::sim {
namespace {

double U01(core::Rng& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// Box-Muller on the project's engine: the same numbers on every platform.
double Gauss(core::Rng& rng) {
  double u1 = U01(rng);
  while (u1 <= 0.0) u1 = U01(rng);
  const double u2 = U01(rng);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * core::kPi * u2);
}

std::string Fmt(double v) {
  std::ostringstream s;
  s.precision(3);
  s << v;
  return s.str();
}

core::ActionResult Fail(const std::string& reason, double duration = 0.0) {
  core::ActionResult r;
  r.outcome = core::ActionOutcome::kFailed;
  r.reason = reason;
  r.duration_s = duration;
  return r;
}

core::ActionResult Ok(double duration) {
  core::ActionResult r;
  r.outcome = core::ActionOutcome::kSucceeded;
  r.duration_s = duration;
  return r;
}

}  // namespace

double FootprintDistance(const core::Box& b, const Eigen::Vector2d& p) {
  const Eigen::Vector3d l = b.ToLocal({p.x(), p.y(), b.center.z()});
  const double dx = std::max(0.0, std::abs(l.x()) - b.half.x());
  const double dy = std::max(0.0, std::abs(l.y()) - b.half.y());
  return std::hypot(dx, dy);
}

double MoveBaseDuration(const TimeModel& t, double start_yaw,
                        const std::vector<core::Pose2>& path) {
  if (path.empty()) return 0.0;
  double turn = std::abs(core::WrapAngle(path[0].yaw - start_yaw));
  for (size_t i = 1; i < path.size(); ++i)
    turn += std::abs(core::WrapAngle(path[i].yaw - path[i - 1].yaw));
  return core::PathLength(path) / t.base_speed_mps + turn / t.turn_rate_radps;
}

double MoveHeadDuration(const TimeModel& t, const core::RobotState& from, double pan1, double tilt1,
                        double height1_m) {
  const double joints = std::max(std::abs(pan1 - from.head_pan), std::abs(tilt1 - from.head_tilt)) /
                        t.head_speed_radps;
  return std::max(joints, std::abs(height1_m - from.head_height_m) / t.lift_speed_mps);
}

Simulator::Simulator(core::Household truth, SimConfig cfg, core::CameraConfig camera,
                     core::RobotConfig robot, uint64_t seed)
    : truth_(std::move(truth)),
      cfg_(cfg),
      camera_(camera),
      robot_(robot),
      rng_(core::DeriveSeed(seed, "sim/detect")) {
  state_.base = truth_.robot_start;
  state_.head_height_m = camera_.min_height_m;  // torso down
  RebuildVisibility();
}

Simulator::~Simulator() = default;

void Simulator::RebuildVisibility() {
  core::Household world = truth_;
  world.objects.clear();
  for (const auto& o : truth_.objects)
    if (o.name != state_.held_object) world.objects.push_back(o);
  vis_ = std::make_unique<visibility::BulletVisibility>(world, camera_,
                                                        visibility::VisibilityOptions{true, 0.01});
}

core::CameraPose Simulator::CameraPose() const { return core::CameraOf(camera_, state_); }

bool Simulator::BaseCollides(const core::Pose2& p, std::string* what) const {
  const Eigen::Vector2d c = p.xy();
  auto hit = [&](const core::Box& b, const std::string& name) {
    if (b.TopZ() <= robot_.drive_over_height_m) return false;  // a carpet: driven over
    if (FootprintDistance(b, c) < robot_.base_radius_m) {
      if (what) *what = name;
      return true;
    }
    return false;
  };
  for (const auto& w : truth_.walls)
    if (hit(w, "wall '" + w.name + "'")) return true;
  for (const auto& s : truth_.surfaces)
    if (hit(s.box, "surface '" + s.name + "'")) return true;
  for (const auto& o : truth_.obstacles)
    if (hit(o, "obstacle '" + o.name + "'")) return true;
  return false;
}

double Simulator::ObjectVisibleFraction(const std::string& name) const {
  const int i = truth_.ObjectIndex(name);
  if (i < 0 || truth_.objects[i].name == state_.held_object) return 0.0;
  return vis_->VisibleFraction(CameraPose(), visibility::ObjectBox(truth_.objects[i]), name);
}

double Simulator::BestViewFraction(const std::string& name) const {
  const int i = truth_.ObjectIndex(name);
  if (i < 0 || truth_.objects[i].name == state_.held_object) return 0.0;
  const core::ObjectPlacement& o = truth_.objects[i];
  const core::Box box = visibility::ObjectBox(o);
  constexpr int kAngles = 32;
  const double heights[] = {camera_.min_height_m, camera_.max_height_m};
  double best = 0.0;
  for (double d : {0.9, 1.3, 1.8, 2.4}) {
    for (int k = 0; k < kAngles; ++k) {
      const double a = 2.0 * core::kPi * k / kAngles;
      const Eigen::Vector2d xy =
          o.position.head<2>() + d * Eigen::Vector2d(std::cos(a), std::sin(a));
      if (truth_.RoomAt(xy) < 0) continue;
      const Eigen::Vector2d to = o.position.head<2>() - xy;
      const core::Pose2 base{xy.x(), xy.y(), std::atan2(to.y(), to.x())};
      if (BaseCollides(base)) continue;
      for (double h : heights) {
        double pan = 0.0, tilt = 0.0;
        core::AimHead(camera_, base, h, o.position, &pan, &tilt);
        if (!core::CheckHeadLimits(robot_, pan, tilt, core::ReasonNumbers::kSignificant).empty())
          continue;
        const core::CameraPose cam = core::CameraFromRobot(camera_, base, pan, tilt, h);
        best = std::max(best, vis_->VisibleFraction(cam, box, o.name));
        if (best >= 1.0) return best;
      }
    }
  }
  return best;
}

int Simulator::FindObject(const std::string& n) const {
  const int i = truth_.ObjectIndex(n);
  if (i >= 0) return i;
  for (size_t k = 0; k < truth_.objects.size(); ++k)
    if (truth_.objects[k].cls == n && truth_.objects[k].name != state_.held_object)
      return static_cast<int>(k);
  return -1;
}

ExecutedAction Simulator::Execute(const core::Action& a) {
  ExecutedAction out;
  switch (a.kind) {
    case core::ActionKind::kMoveBase:
      out.result = MoveBase(a);
      break;
    case core::ActionKind::kMoveHead:
      out.result = MoveHead(a);
      break;
    case core::ActionKind::kDetect: {
      core::Observation obs;
      out.result = Detect(a, &obs);
      out.observation = obs;
      break;
    }
    case core::ActionKind::kPick:
      out.result = Pick(a);
      break;
    case core::ActionKind::kPlace:
      out.result = Place(a);
      break;
    default:  // a row of the action table (coco/core/actions.h) the simulator cannot do
      out.result =
          Fail("no simulator behaviour for action kind " +
               std::to_string(static_cast<int>(a.kind)) + " (" + core::ToString(a.kind) + ")");
  }
  sim_time_s_ += out.result.duration_s;
  if (out.observation) out.observation->time_s = sim_time_s_;
  return out;
}

void Simulator::AdvanceClock(double dt_s) {
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s))
    throw std::invalid_argument("Simulator::AdvanceClock: dt " + std::to_string(dt_s) + " s");
  sim_time_s_ += dt_s;
}

void Simulator::SetObjects(std::vector<core::ObjectPlacement> objects) {
  for (const auto& o : objects)
    if (truth_.SurfaceIndex(o.surface) < 0 && o.name != state_.held_object)
      throw std::invalid_argument("Simulator::SetObjects: '" + o.name + "' on unknown surface '" +
                                  o.surface + "'");
  truth_.objects = std::move(objects);
  RebuildVisibility();
}

ExecutedAction Simulator::ExecuteOnce(int64_t id, const core::Action& a, bool* repeated) {
  auto it = done_.find(id);
  if (it != done_.end()) {
    if (repeated) *repeated = true;
    return it->second;
  }
  if (repeated) *repeated = false;
  ExecutedAction r = Execute(a);
  if (r.observation) r.observation->command_id = id;
  done_[id] = r;
  return r;
}

core::ActionResult Simulator::MoveBase(const core::Action& a) {
  if (a.path.empty()) return Fail("move_base: empty path");
  const double off = (a.path.front().xy() - state_.base.xy()).norm();
  if (off > cfg_.path_start_tolerance_m)
    return Fail("move_base: path starts " + Fmt(off) + " m from the robot (tolerance " +
                Fmt(cfg_.path_start_tolerance_m) + " m)");
  // Check every interpolated point (every path_step_m) of robot -> path[0] -> ... -> goal.
  std::vector<core::Pose2> pts = {state_.base};
  pts.insert(pts.end(), a.path.begin(), a.path.end());
  for (size_t i = 1; i < pts.size(); ++i) {
    const Eigen::Vector2d p0 = pts[i - 1].xy(), p1 = pts[i].xy();
    const double len = (p1 - p0).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / cfg_.path_step_m)));
    for (int k = (i == 1 ? 0 : 1); k <= n; ++k) {
      const Eigen::Vector2d p = p0 + (p1 - p0) * (static_cast<double>(k) / n);
      std::string what;
      if (BaseCollides({p.x(), p.y(), 0.0}, &what))
        return Fail("move_base: base collides with " + what + " at (" + Fmt(p.x()) + ", " +
                    Fmt(p.y()) + ") on segment " + std::to_string(i - 1));
    }
  }
  const double d = MoveBaseDuration(cfg_.time, state_.base.yaw, a.path);
  state_.base = a.path.back();
  state_.base.yaw = core::WrapAngle(state_.base.yaw);
  return Ok(d);
}

core::ActionResult Simulator::MoveHead(const core::Action& a) {
  constexpr auto kNumbers = core::ReasonNumbers::kSignificant;
  if (const std::string why = core::CheckHeadLimits(robot_, a.head_pan, a.head_tilt, kNumbers);
      !why.empty())
    return Fail("move_head: " + why);
  const double height = a.head_height_m > 0.0 ? a.head_height_m : state_.head_height_m;
  if (const std::string why = core::CheckHeadHeight(camera_, height, kNumbers); !why.empty())
    return Fail("move_head: " + why);
  const double d = MoveHeadDuration(cfg_.time, state_, a.head_pan, a.head_tilt, height);
  state_.head_pan = a.head_pan;
  state_.head_tilt = a.head_tilt;
  state_.head_height_m = height;
  return Ok(d);
}

core::ActionResult Simulator::Detect(const core::Action& a, core::Observation* obs) {
  const core::ActionResult head = MoveHead(a);
  if (head.outcome != core::ActionOutcome::kSucceeded) return Fail("detect: " + head.reason);
  const double duration = head.duration_s + cfg_.time.detect_dwell_s;
  obs->robot = state_;
  obs->camera = CameraPose();
  obs->looked_at_surface = a.surface;
  for (const auto& o : truth_.objects) {
    if (o.name == state_.held_object) continue;
    const double f = vis_->VisibleFraction(obs->camera, visibility::ObjectBox(o), o.name);
    if (f < cfg_.detect_min_visible_fraction) continue;
    if (cfg_.p_false_negative > 0.0 && U01(rng_) < cfg_.p_false_negative) continue;
    core::Detection d;
    d.object_class = o.cls;
    d.object_id = o.name;
    d.confidence = f;
    d.position = o.position;
    d.size = 2.0 * o.half;  // what a 2-D box and depth give (axis-aligned extent)
    if (cfg_.detect_pose_sigma_m > 0.0)
      for (int k = 0; k < 3; ++k) d.position[k] += cfg_.detect_pose_sigma_m * Gauss(rng_);
    d.surface = o.surface;
    obs->detections.push_back(d);
  }
  if (cfg_.p_false_positive > 0.0 && U01(rng_) < cfg_.p_false_positive) {
    // A spurious detection of a class not seen, on the looked-at surface (or 2 m ahead).
    std::vector<std::string> unseen;
    for (const auto& c : truth_.object_classes) {
      bool seen = false;
      for (const auto& d : obs->detections) seen |= d.object_class == c;
      if (!seen) unseen.push_back(c);
    }
    if (!unseen.empty()) {
      core::Detection d;
      d.object_class = unseen[static_cast<size_t>(U01(rng_) * unseen.size())];
      d.object_id = d.object_class;
      d.confidence = 0.5;
      const int s = truth_.SurfaceIndex(a.surface);
      if (s >= 0) {
        const core::Box& b = truth_.surfaces[s].box;
        d.position =
            b.ToWorld({(2 * U01(rng_) - 1) * b.half.x(), (2 * U01(rng_) - 1) * b.half.y(), 0.0});
        d.position.z() = b.TopZ() + 0.04;
        d.surface = a.surface;
      } else {
        d.position = obs->camera.position + 2.0 * obs->camera.Forward();
      }
      obs->detections.push_back(d);
    }
  }
  // The look itself succeeded; whether the target was among the detections is the
  // observation's news, not an action failure (a miss is evidence for the estimator).
  return Ok(duration);
}

core::ActionResult Simulator::Pick(const core::Action& a) {
  const double d = cfg_.time.pick_s;
  if (!state_.held_object.empty())
    return Fail("pick: hand is not empty (holding '" + state_.held_object + "')");
  // The task names a class; with several objects of it (pillow, pillow_2), pick the one on
  // the looked-at surface, nearest to where the detect saw it (a.target), else any of them.
  int i = -1;
  if (!a.surface.empty()) {
    double best = 0.0;
    for (size_t k = 0; k < truth_.objects.size(); ++k) {
      const core::ObjectPlacement& c = truth_.objects[k];
      if (c.surface != a.surface || (c.name != a.object && c.cls != a.object)) continue;
      const double dd = (c.position - a.target).squaredNorm();
      if (i < 0 || dd < best) i = static_cast<int>(k), best = dd;
    }
  }
  if (i < 0) i = FindObject(a.object);
  if (i < 0) return Fail("pick: no object '" + a.object + "' in the world");
  const core::ObjectPlacement& o = truth_.objects[i];
  if (!a.surface.empty() && o.surface != a.surface)
    return Fail("pick: '" + a.object + "' is not on '" + a.surface + "'", d);
  const double dist = (o.position.head<2>() - state_.base.xy()).norm();
  if (dist > robot_.reach_m || dist < robot_.min_reach_m)
    return Fail("pick: '" + a.object + "' is " + Fmt(dist) + " m from the base (reach " +
                    Fmt(robot_.min_reach_m) + "-" + Fmt(robot_.reach_m) + " m)",
                d);
  if (o.position.z() - o.half.z() > robot_.arm_max_height_m)
    return Fail("pick: '" + a.object + "' is above the arm's reach", d);
  // A top grasp: the hand travels out from the base at some height, then down onto the
  // object. It reaches over clutter when it can: the lowest travel height (5 cm steps, from
  // just above the object upwards) whose two segments hit nothing is used. A
  // wall or a tall obstacle in between makes the pick fail. (The reach limit above is on
  // the object itself; the hand may pass up to kMaxLiftM above it.)
  constexpr double kMaxLiftM = 0.45;
  const Eigen::Vector3d top = o.position + Eigen::Vector3d(0, 0, o.half.z());
  bool clear = false;
  for (double h = top.z() + 0.05; h <= top.z() + kMaxLiftM + 1e-9 && !clear; h += 0.05) {
    const Eigen::Vector3d out(state_.base.x, state_.base.y, h), over(top.x(), top.y(), h);
    clear = vis_->SegmentClear(out, over, o.name) && vis_->SegmentClear(over, top, o.name);
  }
  if (!clear) {
    return Fail("pick: no clear top-grasp path to '" + a.object + "' at (" + Fmt(top.x()) + ", " +
                    Fmt(top.y()) + ", " + Fmt(top.z()) + ") from the base at (" +
                    Fmt(state_.base.x) + ", " + Fmt(state_.base.y) + ")",
                d);
  }
  state_.held_object = o.name;
  truth_.objects[i].surface = "";
  truth_.objects[i].position = {state_.base.x, state_.base.y, robot_.arm_max_height_m};
  RebuildVisibility();
  return Ok(d);
}

core::ActionResult Simulator::Place(const core::Action& a) {
  const double d = cfg_.time.place_s;
  if (state_.held_object.empty()) return Fail("place: nothing is held");
  const int s = truth_.SurfaceIndex(a.surface);
  if (s < 0) return Fail("place: no surface '" + a.surface + "'");
  const int i = truth_.ObjectIndex(state_.held_object);
  core::ObjectPlacement& o = truth_.objects.at(i);
  if (!a.object.empty() && a.object != o.name && a.object != o.cls)
    return Fail("place: holding '" + o.name + "', not '" + a.object + "'");
  const core::Box& b = truth_.surfaces[s].box;
  const double margin = -std::min(o.half.x(), 0.5 * std::min(b.half.x(), b.half.y()));
  if (!b.FootprintContains(a.target.head<2>(), margin))
    return Fail("place: target (" + Fmt(a.target.x()) + ", " + Fmt(a.target.y()) +
                    ") is not on the top of '" + a.surface + "'",
                d);
  if (std::abs(a.target.z() - b.TopZ()) > cfg_.place_height_tolerance_m)
    return Fail("place: target z " + Fmt(a.target.z()) + " m is not at the top of '" + a.surface +
                    "' (" + Fmt(b.TopZ()) + " m)",
                d);
  if (b.TopZ() > robot_.arm_max_height_m)
    return Fail("place: the top of '" + a.surface + "' is above the arm's reach", d);
  const double dist = (a.target.head<2>() - state_.base.xy()).norm();
  if (dist > robot_.reach_m || dist < robot_.min_reach_m)
    return Fail("place: target is " + Fmt(dist) + " m from the base (reach " +
                    Fmt(robot_.min_reach_m) + "-" + Fmt(robot_.reach_m) + " m)",
                d);
  o.surface = a.surface;
  o.position = {a.target.x(), a.target.y(), b.TopZ() + o.half.z()};
  state_.held_object.clear();
  RebuildVisibility();
  return Ok(d);
}

}  // namespace coco::sim
