#include "coco/ros1_bridge/rviz_markers.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace coco::ros1_bridge {
namespace {

using visualization_msgs::Marker;
using visualization_msgs::MarkerArray;

constexpr double kPi = 3.14159265358979323846;

std_msgs::ColorRGBA Rgba(double r, double g, double b, double a) {
  std_msgs::ColorRGBA c;
  c.r = static_cast<float>(r);
  c.g = static_cast<float>(g);
  c.b = static_cast<float>(b);
  c.a = static_cast<float>(a);
  return c;
}

geometry_msgs::Point Pt(const Eigen::Vector3d& p) {
  geometry_msgs::Point q;
  q.x = p.x();
  q.y = p.y();
  q.z = p.z();
  return q;
}

geometry_msgs::Quaternion Yaw(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

Marker Base(const std::string& ns, int id, int32_t type, const std::string& frame,
            const ros::Time& stamp) {
  Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = type;
  m.action = Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = m.scale.y = m.scale.z = 1.0;
  m.color = Rgba(1, 1, 1, 1);
  m.frame_locked = false;
  return m;
}

Marker Text(const std::string& ns, int id, const std::string& text, const Eigen::Vector3d& at,
            double height_m, const std::string& frame, const ros::Time& stamp) {
  Marker m = Base(ns, id, Marker::TEXT_VIEW_FACING, frame, stamp);
  m.pose.position = Pt(at);
  m.scale.x = m.scale.y = m.scale.z = height_m;
  m.text = text;
  m.color = Rgba(0.1, 0.1, 0.1, 1.0);  // dark, on the white background of config/rviz/coco.rviz
  return m;
}

Marker Cube(const std::string& ns, int id, const core::Box& b, const std_msgs::ColorRGBA& c,
            const std::string& frame, const ros::Time& stamp) {
  Marker m = Base(ns, id, Marker::CUBE, frame, stamp);
  m.pose.position = Pt(b.center);
  m.pose.orientation = Yaw(b.yaw);
  m.scale.x = 2.0 * b.half.x();
  m.scale.y = 2.0 * b.half.y();
  m.scale.z = 2.0 * b.half.z();
  m.color = c;
  return m;
}

// Every array starts by clearing what the previous one of the topic left in RViz.
MarkerArray StartArray(const std::string& frame, const ros::Time& stamp) {
  MarkerArray a;
  Marker clear = Base("", 0, Marker::CUBE, frame, stamp);
  clear.action = Marker::DELETEALL;
  a.markers.push_back(clear);
  return a;
}

}  // namespace

std_msgs::ColorRGBA ProbabilityColor(double p) {
  const double t = std::sqrt(std::clamp(std::isfinite(p) ? p : 0.0, 0.0, 1.0));
  // Four linear pieces: blue -> cyan -> green -> yellow -> red.
  const double s = 4.0 * t;
  if (s < 1.0) return Rgba(0.0, s, 1.0, 1.0);
  if (s < 2.0) return Rgba(0.0, 1.0, 2.0 - s, 1.0);
  if (s < 3.0) return Rgba(s - 2.0, 1.0, 0.0, 1.0);
  return Rgba(1.0, 4.0 - s, 0.0, 1.0);
}

std::string PercentText(double p) {
  char buf[32];
  const double pct = 100.0 * p;
  std::snprintf(buf, sizeof(buf), pct < 9.95 ? "%.1f%%" : "%.0f%%", pct);
  return buf;
}

double BarHeight(const RvizConfig& cfg, double p) {
  return cfg.bar_min_height_m + cfg.bar_max_height_m * std::clamp(p, 0.0, 1.0);
}

int MostBelievedSurface(const core::Household& known, const core::ObjectBelief& b) {
  int best = -1;
  double best_p = -1.0;
  for (int s = 0; s < static_cast<int>(known.surfaces.size()); ++s) {
    const double p = b.SurfaceJoint(known, s);
    if (p > best_p) {
      best_p = p;
      best = s;
    }
  }
  return best;
}

const core::ObjectBelief* ObjectToShow(const core::BeliefState& belief,
                                       const std::string& preferred) {
  if (const core::ObjectBelief* o = belief.Find(preferred)) return o;
  return belief.objects.empty() ? nullptr : &belief.objects.front();
}

MarkerArray BeliefMarkers(const core::Household& known, const core::ObjectBelief& b,
                          const RvizConfig& cfg, const std::string& frame, const ros::Time& stamp) {
  MarkerArray a = StartArray(frame, stamp);
  const int n = static_cast<int>(known.surfaces.size());
  double max_joint_weight = 0.0;
  for (int s = 0; s < n; ++s) {
    const core::Surface& surf = known.surfaces[s];
    const double p = b.SurfaceJoint(known, s);
    const double h = BarHeight(cfg, p);
    const double top = surf.box.TopZ();
    Marker bar = Base("bars", s, Marker::CYLINDER, frame, stamp);
    bar.pose.position =
        Pt(Eigen::Vector3d(surf.box.center.x(), surf.box.center.y(), top + 0.5 * h));
    bar.scale.x = bar.scale.y = cfg.bar_diameter_m;
    bar.scale.z = h;
    bar.color = ProbabilityColor(p);
    bar.color.a = 0.9f;
    a.markers.push_back(bar);
    a.markers.push_back(Text("labels", s, surf.name + "\n" + PercentText(p),
                             Eigen::Vector3d(surf.box.center.x(), surf.box.center.y(),
                                             top + h + 1.5 * cfg.text_height_m),
                             cfg.text_height_m, frame, stamp));
    if (s < static_cast<int>(b.particles.size()))
      for (const core::Particle& q : b.particles[s])
        max_joint_weight = std::max(max_joint_weight, p * q.weight);
  }
  Marker pts = Base("particles", 0, Marker::POINTS, frame, stamp);
  pts.scale.x = pts.scale.y = cfg.particle_size_m;
  for (int s = 0; s < n && s < static_cast<int>(b.particles.size()); ++s) {
    const double p = b.SurfaceJoint(known, s);
    for (const core::Particle& q : b.particles[s]) {
      pts.points.push_back(Pt(q.position));
      const double rel = max_joint_weight > 0.0 ? p * q.weight / max_joint_weight : 0.0;
      std_msgs::ColorRGBA c = ProbabilityColor(rel);
      c.a = 0.8f;
      pts.colors.push_back(c);
    }
  }
  a.markers.push_back(pts);
  if (b.found) {
    Marker f = Base("found", 0, Marker::SPHERE, frame, stamp);
    f.pose.position = Pt(b.found_position);
    f.scale.x = f.scale.y = f.scale.z = 1.5 * cfg.detection_size_m;
    f.color = Rgba(0.1, 0.9, 0.1, 0.9);
    a.markers.push_back(f);
  }
  return a;
}

std::vector<geometry_msgs::Point> FrustumLines(const core::CameraPose& pose,
                                               const core::CameraConfig& cam, double range_m) {
  const Eigen::Vector3d f = pose.Forward();
  const Eigen::Vector3d left(-std::sin(pose.yaw), std::cos(pose.yaw), 0.0);
  const Eigen::Vector3d up = f.cross(left);
  const double th = std::tan(0.5 * cam.hfov_deg * kPi / 180.0);
  const double tv = std::tan(0.5 * cam.vfov_deg * kPi / 180.0);
  std::vector<Eigen::Vector3d> corners;
  constexpr int kSigns[4][2] = {{1, 1}, {-1, 1}, {-1, -1}, {1, -1}};  // left, up
  for (const auto& sign : kSigns) {
    const int sl = sign[0], su = sign[1];
    corners.push_back(pose.position + range_m * (f + sl * th * left + su * tv * up));
  }
  std::vector<geometry_msgs::Point> pts;
  for (const auto& c : corners) {
    pts.push_back(Pt(pose.position));
    pts.push_back(Pt(c));
  }
  for (size_t i = 0; i < corners.size(); ++i) {
    pts.push_back(Pt(corners[i]));
    pts.push_back(Pt(corners[(i + 1) % corners.size()]));
  }
  return pts;
}

MarkerArray DetectionMarkers(const core::Observation& o, const std::string& target,
                             const core::CameraConfig& cam, const RvizConfig& cfg,
                             const std::string& frame, const ros::Time& stamp) {
  MarkerArray a = StartArray(frame, stamp);
  for (size_t i = 0; i < o.detections.size(); ++i) {
    const core::Detection& d = o.detections[i];
    const bool is_target = d.object_class == target || d.object_id == target;
    Marker m = Base("detections", static_cast<int>(i), Marker::SPHERE, frame, stamp);
    m.pose.position = Pt(d.position);
    m.scale.x = m.scale.y = m.scale.z = cfg.detection_size_m;
    m.color = is_target ? Rgba(0.1, 0.9, 0.1, 1.0) : Rgba(1.0, 0.55, 0.0, 1.0);
    a.markers.push_back(m);
    char conf[16];
    std::snprintf(conf, sizeof(conf), " %.2f", d.confidence);
    a.markers.push_back(
        Text("detection_labels", static_cast<int>(i), d.object_class + conf,
             d.position + Eigen::Vector3d(0, 0, cfg.detection_size_m + 0.6 * cfg.text_height_m),
             0.8 * cfg.text_height_m, frame, stamp));
  }
  Marker look = Base("look", 0, Marker::LINE_LIST, frame, stamp);
  look.scale.x = 0.01;
  look.color = Rgba(0.7, 0.7, 0.7, 0.8);
  look.points =
      FrustumLines(o.camera, cam, cfg.view_range_m > 0 ? cfg.view_range_m : cam.max_range_m);
  a.markers.push_back(look);
  return a;
}

MarkerArray MemoryMarkers(const core::MemorySummary& mem, const RvizConfig& cfg,
                          const std::string& frame, const ros::Time& stamp) {
  MarkerArray a = StartArray(frame, stamp);
  for (size_t i = 0; i < mem.objects.size(); ++i) {
    const auto& o = mem.objects[i];
    const double p = std::clamp(o.p_there, 0.0, 1.0);
    Marker m = Base("remembered", static_cast<int>(i), Marker::SPHERE, frame, stamp);
    m.pose.position = Pt(o.position);
    m.scale.x = m.scale.y = m.scale.z = cfg.detection_size_m;
    m.color = Rgba(0.8, 0.2, 0.85, 0.15 + 0.85 * p);
    a.markers.push_back(m);
    a.markers.push_back(
        Text("remembered_labels", static_cast<int>(i), o.cls + " " + PercentText(p),
             o.position + Eigen::Vector3d(0, 0, cfg.detection_size_m + 0.6 * cfg.text_height_m),
             0.7 * cfg.text_height_m, frame, stamp));
  }
  return a;
}

nav_msgs::Path PlanPath(const core::Plan& plan, const std::string& frame, const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.frame_id = frame;
  path.header.stamp = stamp;
  for (const core::Action& act : plan.actions) {
    if (!core::SpecOf(act.kind).Has(core::kFlagMovesBase)) continue;
    for (const core::Pose2& w : act.path) {
      if (!path.poses.empty()) {
        const auto& last = path.poses.back().pose;
        if (last.position.x == w.x && last.position.y == w.y &&
            last.orientation.z == std::sin(0.5 * w.yaw) &&
            last.orientation.w == std::cos(0.5 * w.yaw))
          continue;
      }
      geometry_msgs::PoseStamped ps;
      ps.header = path.header;
      ps.pose.position.x = w.x;
      ps.pose.position.y = w.y;
      ps.pose.orientation = Yaw(w.yaw);
      path.poses.push_back(ps);
    }
  }
  return path;
}

std::optional<core::CameraPose> NextDetectView(const core::Plan& plan,
                                               const std::optional<core::RobotState>& robot,
                                               const core::CameraConfig& cam) {
  std::optional<core::Pose2> base;
  if (robot) base = robot->base;
  for (const core::Action& act : plan.actions) {
    const core::ActionSpec& spec = core::SpecOf(act.kind);
    if (spec.Has(core::kFlagMovesBase) && !act.path.empty()) base = act.path.back();
    if (!spec.Has(core::kFlagObserves)) continue;
    const double height =
        act.head_height_m > 0.0 ? act.head_height_m : (robot ? robot->head_height_m : -1.0);
    if (!base || height <= 0.0) return std::nullopt;
    return core::CameraFromRobot(cam, *base, act.head_pan, act.head_tilt, height);
  }
  return std::nullopt;
}

MarkerArray PlanMarkers(const core::Plan& plan, const std::optional<core::RobotState>& robot,
                        const core::CameraConfig& cam, const RvizConfig& cfg,
                        const std::string& frame, const ros::Time& stamp) {
  MarkerArray a = StartArray(frame, stamp);
  if (const auto view = NextDetectView(plan, robot, cam)) {
    const core::Action* detect = nullptr;
    for (const core::Action& act : plan.actions)
      if (core::SpecOf(act.kind).Has(core::kFlagObserves)) {
        detect = &act;
        break;
      }
    Marker fr = Base("view", 0, Marker::LINE_LIST, frame, stamp);
    fr.scale.x = 0.02;
    fr.color = Rgba(1.0, 0.2, 0.8, 1.0);
    fr.points = FrustumLines(*view, cam, cfg.view_range_m > 0 ? cfg.view_range_m : cam.max_range_m);
    a.markers.push_back(fr);
    Marker sight = Base("view", 1, Marker::ARROW, frame, stamp);
    sight.scale.x = 0.02;  // shaft diameter
    sight.scale.y = 0.06;  // head diameter
    sight.scale.z = 0.1;   // head length
    sight.color = fr.color;
    sight.points = {Pt(view->position), Pt(detect->target)};
    a.markers.push_back(sight);
    a.markers.push_back(Text("view_label", 0,
                             "next: detect " + detect->object + " on " + detect->surface + " (" +
                                 PercentText(detect->belief) + ")",
                             view->position + Eigen::Vector3d(0, 0, 0.3), cfg.text_height_m, frame,
                             stamp));
  }
  if (robot) {
    Marker body = Base("robot", 0, Marker::CYLINDER, frame, stamp);
    body.pose.position =
        Pt(Eigen::Vector3d(robot->base.x, robot->base.y, 0.5 * robot->head_height_m));
    body.scale.x = body.scale.y = 0.43;  // the HSR base is 0.43 m across
    body.scale.z = robot->head_height_m;
    body.color = Rgba(0.85, 0.85, 0.9, 0.6);
    a.markers.push_back(body);
    Marker heading = Base("robot", 1, Marker::ARROW, frame, stamp);
    heading.pose.position = Pt(Eigen::Vector3d(robot->base.x, robot->base.y, 0.05));
    heading.pose.orientation = Yaw(robot->base.yaw);
    heading.scale.x = 0.4;
    heading.scale.y = heading.scale.z = 0.06;
    heading.color = Rgba(0.2, 0.2, 0.9, 1.0);
    a.markers.push_back(heading);
  }
  return a;
}

MarkerArray WorldMarkers(const core::Household& known, const RvizConfig& cfg,
                         const std::string& frame, const ros::Time& stamp) {
  MarkerArray a = StartArray(frame, stamp);
  for (size_t r = 0; r < known.rooms.size(); ++r) {
    const core::Rect& b = known.rooms[r].bounds;
    Marker m = Base("rooms", static_cast<int>(r), Marker::LINE_STRIP, frame, stamp);
    m.scale.x = 0.03;
    m.color = Rgba(0.3, 0.3, 0.3, 1.0);
    for (const Eigen::Vector2d& c : {b.min, Eigen::Vector2d(b.max.x(), b.min.y()), b.max,
                                     Eigen::Vector2d(b.min.x(), b.max.y()), b.min})
      m.points.push_back(Pt(Eigen::Vector3d(c.x(), c.y(), 0.01)));
    a.markers.push_back(m);
    const Eigen::Vector2d c = b.Center();
    Marker t = Text("room_names", static_cast<int>(r), known.rooms[r].name,
                    Eigen::Vector3d(c.x(), c.y(), 0.05), 1.5 * cfg.text_height_m, frame, stamp);
    t.color = Rgba(0.4, 0.4, 0.4, 1.0);
    a.markers.push_back(t);
  }
  for (size_t s = 0; s < known.surfaces.size(); ++s)
    a.markers.push_back(Cube("surfaces", static_cast<int>(s), known.surfaces[s].box,
                             Rgba(0.6, 0.45, 0.3, 0.8), frame, stamp));
  for (size_t i = 0; i < known.walls.size(); ++i)
    a.markers.push_back(Cube("walls", static_cast<int>(i), known.walls[i],
                             Rgba(0.5, 0.5, 0.55, 0.15), frame, stamp));
  for (size_t i = 0; i < known.obstacles.size(); ++i)
    a.markers.push_back(Cube("obstacles", static_cast<int>(i), known.obstacles[i],
                             Rgba(0.4, 0.4, 0.4, 0.8), frame, stamp));
  return a;
}

}  // namespace coco::ros1_bridge
