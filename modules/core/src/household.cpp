#include "coco/core/household.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace coco::core {

int Household::RoomIndex(const std::string& n) const {
  for (size_t i = 0; i < rooms.size(); ++i)
    if (rooms[i].name == n) return static_cast<int>(i);
  return -1;
}

int Household::SurfaceIndex(const std::string& n) const {
  for (size_t i = 0; i < surfaces.size(); ++i)
    if (surfaces[i].name == n) return static_cast<int>(i);
  return -1;
}

int Household::ObjectIndex(const std::string& n) const {
  for (size_t i = 0; i < objects.size(); ++i)
    if (objects[i].name == n) return static_cast<int>(i);
  return -1;
}

int Household::RoomOfSurface(int s) const { return RoomIndex(surfaces.at(s).room); }

std::vector<int> Household::SurfacesInRoom(int room) const {
  std::vector<int> out;
  for (size_t i = 0; i < surfaces.size(); ++i)
    if (surfaces[i].room == rooms.at(room).name) out.push_back(static_cast<int>(i));
  return out;
}

int Household::RoomAt(const Eigen::Vector2d& p) const {
  for (size_t i = 0; i < rooms.size(); ++i)
    if (rooms[i].bounds.Contains(p)) return static_cast<int>(i);
  return -1;
}

Household Household::KnownLayout() const {
  Household h = *this;
  h.objects.clear();
  return h;
}

Rect Household::Bounds() const {
  Rect r;
  if (rooms.empty()) return r;
  r = rooms[0].bounds;
  for (const auto& room : rooms) {
    r.min = r.min.cwiseMin(room.bounds.min);
    r.max = r.max.cwiseMax(room.bounds.max);
  }
  return r;
}

void ValidateHousehold(const Household& h, const std::string& source) {
  auto fail = [&](const std::string& what) { throw ConfigError(source + ": " + what); };
  std::set<std::string> names;
  for (const auto& r : h.rooms) {
    if (r.name.empty()) fail("a room has an empty name");
    if (!names.insert("room:" + r.name).second) fail("duplicate room '" + r.name + "'");
    if (!(r.bounds.max.x() > r.bounds.min.x() && r.bounds.max.y() > r.bounds.min.y()))
      fail("room '" + r.name + "': max must exceed min in x and y");
  }
  for (const auto& s : h.surfaces) {
    if (!names.insert("surface:" + s.name).second) fail("duplicate surface '" + s.name + "'");
    if (h.RoomIndex(s.room) < 0)
      fail("surface '" + s.name + "': room '" + s.room + "' is not defined");
  }
  for (const auto& o : h.objects) {
    if (!names.insert("object:" + o.name).second) fail("duplicate object '" + o.name + "'");
    if (h.SurfaceIndex(o.surface) < 0)
      fail("object '" + o.name + "': surface '" + o.surface + "' is not defined");
  }
  if (!h.task.target.empty()) {
    bool known = false;
    for (const auto& c : h.object_classes) known |= (c == h.task.target);
    if (!known) fail("task.target '" + h.task.target + "' is not in object_classes");
    if (h.SurfaceIndex(h.task.goal_surface) < 0)
      fail("task.goal_surface '" + h.task.goal_surface + "' is not a surface");
  }
  for (const auto& o : h.objects) {
    bool known = false;
    for (const auto& c : h.object_classes) known |= (c == o.cls);
    if (!known) fail("object '" + o.name + "': class '" + o.cls + "' is not in object_classes");
  }
}

namespace {

Eigen::Vector3d Vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

}  // namespace

Household ParseLayout(ConfigReader& r) {
  Household h;
  r.Get("name", &h.name, Presence::kRequired);
  r.Get("seed", &h.seed);
  std::vector<double> start = {0, 0, 0};
  r.Get("robot_start", &start, 3);
  h.robot_start = {start[0], start[1], start[2]};
  r.Get("object_classes", &h.object_classes);
  if (auto t = r.OptionalSection("task")) {
    t->Get("target", &h.task.target, Presence::kRequired);
    t->Get("goal_surface", &h.task.goal_surface, Presence::kRequired);
    t->Finish();
  }
  for (auto& rr : r.List("rooms", Presence::kRequired)) {
    Room room;
    std::vector<double> mn, mx;
    rr.Get("name", &room.name, Presence::kRequired);
    room.type = room.name;
    rr.Get("type", &room.type);
    rr.Get("min", &mn, 2, Presence::kRequired);
    rr.Get("max", &mx, 2, Presence::kRequired);
    room.bounds.min = {mn[0], mn[1]};
    room.bounds.max = {mx[0], mx[1]};
    rr.Finish();
    h.rooms.push_back(room);
  }
  for (auto& sr : r.List("surfaces", Presence::kRequired)) {
    Surface s;
    std::vector<double> c, size;
    sr.Get("name", &s.name, Presence::kRequired);
    s.type = s.name;
    sr.Get("type", &s.type);
    sr.Get("room", &s.room, Presence::kRequired);
    sr.Get("center", &c, 2, Presence::kRequired);
    sr.Get("size", &size, 3, Presence::kRequired, Range::Positive());
    sr.Get("yaw", &s.box.yaw);
    sr.Finish();
    s.box.name = s.name;
    s.box.half = 0.5 * Vec3(size);
    s.box.center = {c[0], c[1], s.box.half.z()};
    h.surfaces.push_back(s);
  }
  for (auto& wr : r.List("walls")) {
    std::vector<double> a, b;
    double thickness = 0.1, height = 2.0;
    Box w;
    wr.Get("name", &w.name);
    wr.Get("from", &a, 2, Presence::kRequired);
    wr.Get("to", &b, 2, Presence::kRequired);
    wr.Get("thickness", &thickness, Range::Positive());
    wr.Get("height", &height, Range::Positive());
    wr.Finish();
    const Eigen::Vector2d pa(a[0], a[1]), pb(b[0], b[1]);
    const double len = (pb - pa).norm();
    if (len <= 0.0) wr.Fail("to", "wall has zero length");
    if (w.name.empty()) w.name = "wall_" + std::to_string(h.walls.size());
    w.center = {0.5 * (pa.x() + pb.x()), 0.5 * (pa.y() + pb.y()), 0.5 * height};
    w.half = {0.5 * len, 0.5 * thickness, 0.5 * height};
    w.yaw = std::atan2(pb.y() - pa.y(), pb.x() - pa.x());
    h.walls.push_back(w);
  }
  for (auto& orr : r.List("obstacles")) {
    Box b;
    std::vector<double> c, size;
    orr.Get("name", &b.name, Presence::kRequired);
    orr.Get("center", &c, 3, Presence::kRequired);
    orr.Get("size", &size, 3, Presence::kRequired, Range::Positive());
    orr.Get("yaw", &b.yaw);
    orr.Finish();
    b.center = Vec3(c);
    b.half = 0.5 * Vec3(size);
    h.obstacles.push_back(b);
  }
  for (auto& orr : r.List("objects")) {
    ObjectPlacement o;
    std::vector<double> p, size = {0.08, 0.08, 0.08};
    orr.Get("name", &o.name, Presence::kRequired);
    o.cls = o.name;
    orr.Get("class", &o.cls);
    orr.Get("surface", &o.surface, Presence::kRequired);
    orr.Get("position", &p, 3, Presence::kRequired);
    orr.Get("size", &size, 3, Presence::kOptional, Range::Positive());
    orr.Finish();
    o.position = Vec3(p);
    o.half = 0.5 * Vec3(size);
    h.objects.push_back(o);
  }
  r.Finish();
  ValidateHousehold(h, r.source());
  return h;
}

Household LoadLayout(const std::string& path) {
  ConfigReader r = ConfigReader::FromFile(path);
  return ParseLayout(r);
}

namespace {

YAML::Node Seq(std::initializer_list<double> v) {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  for (double x : v) n.push_back(x);
  return n;
}

}  // namespace

std::string LayoutToYaml(const Household& h) {
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  YAML::Node root(YAML::NodeType::Map);
  root["name"] = h.name;
  root["seed"] = h.seed;
  root["robot_start"] = Seq({h.robot_start.x, h.robot_start.y, h.robot_start.yaw});
  YAML::Node classes(YAML::NodeType::Sequence);
  classes.SetStyle(YAML::EmitterStyle::Flow);
  for (const auto& c : h.object_classes) classes.push_back(c);
  root["object_classes"] = classes;
  if (!h.task.target.empty()) {
    root["task"]["target"] = h.task.target;
    root["task"]["goal_surface"] = h.task.goal_surface;
  }
  for (const auto& r : h.rooms) {
    YAML::Node n;
    n["name"] = r.name;
    n["type"] = r.type;
    n["min"] = Seq({r.bounds.min.x(), r.bounds.min.y()});
    n["max"] = Seq({r.bounds.max.x(), r.bounds.max.y()});
    root["rooms"].push_back(n);
  }
  for (const auto& s : h.surfaces) {
    YAML::Node n;
    n["name"] = s.name;
    n["type"] = s.type;
    n["room"] = s.room;
    n["center"] = Seq({s.box.center.x(), s.box.center.y()});
    n["yaw"] = s.box.yaw;
    n["size"] = Seq({2 * s.box.half.x(), 2 * s.box.half.y(), 2 * s.box.half.z()});
    root["surfaces"].push_back(n);
  }
  for (const auto& w : h.walls) {
    const double c = std::cos(w.yaw), s = std::sin(w.yaw);
    YAML::Node n;
    n["name"] = w.name;
    n["from"] = Seq({w.center.x() - c * w.half.x(), w.center.y() - s * w.half.x()});
    n["to"] = Seq({w.center.x() + c * w.half.x(), w.center.y() + s * w.half.x()});
    n["thickness"] = 2 * w.half.y();
    n["height"] = 2 * w.half.z();
    root["walls"].push_back(n);
  }
  for (const auto& b : h.obstacles) {
    YAML::Node n;
    n["name"] = b.name;
    n["center"] = Seq({b.center.x(), b.center.y(), b.center.z()});
    n["size"] = Seq({2 * b.half.x(), 2 * b.half.y(), 2 * b.half.z()});
    n["yaw"] = b.yaw;
    root["obstacles"].push_back(n);
  }
  for (const auto& o : h.objects) {
    YAML::Node n;
    n["name"] = o.name;
    n["class"] = o.cls;
    n["surface"] = o.surface;
    n["position"] = Seq({o.position.x(), o.position.y(), o.position.z()});
    n["size"] = Seq({2 * o.half.x(), 2 * o.half.y(), 2 * o.half.z()});
    root["objects"].push_back(n);
  }
  out << root;
  return std::string(out.c_str()) + "\n";
}

void SaveLayout(const Household& h, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw ConfigError(path + ": cannot write file");
    f << "# CoCo-TAMP household layout (format: docs/layout-format.md)\n" << LayoutToYaml(h);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) throw ConfigError(path + ": cannot rename");
}

}  // namespace coco::core
