// The household generator (coco/generator/generator.h): its config, layout specs, the rooms,
// walls and receptacles of a generated household; where objects go is placement.cpp.
#include "coco/generator/generator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "coco/core/util.h"

namespace coco::generator {

SurfaceSize SizeOfSurfaceType(const std::string& type) {
  // Typical furniture sizes [m]: length along the wall, depth, height of the top.
  static const std::map<std::string, SurfaceSize> kSizes = {
      {"table", {1.2, 0.8, 0.75}},        {"coffee_table", {1.0, 0.6, 0.45}},
      {"console_table", {1.2, 0.4, 0.8}}, {"counter", {1.8, 0.6, 0.9}},
      {"bed", {1.8, 0.9, 0.5}},           {"sofa", {1.8, 0.8, 0.45}},
      {"sofa_chair", {0.8, 0.8, 0.45}},   {"chair", {0.5, 0.5, 0.45}},
      {"office_chair", {0.6, 0.6, 0.5}},  {"stool", {0.4, 0.4, 0.6}},
      {"shelf", {1.0, 0.4, 1.2}},         {"bottom_cabinet", {1.0, 0.5, 0.8}},
      {"top_cabinet", {1.0, 0.35, 1.3}},  {"chest", {1.0, 0.5, 0.8}},
      {"carpet", {1.6, 0.9, 0.02}},       {"basket", {0.5, 0.4, 0.4}},
      {"sink", {0.6, 0.5, 0.85}},         {"bathtub", {1.7, 0.75, 0.55}},
      {"toilet", {0.4, 0.7, 0.4}},        {"fridge", {0.8, 0.7, 1.3}},
      {"microwave", {0.5, 0.4, 1.0}},     {"oven", {0.6, 0.6, 0.9}},
      {"stove", {0.6, 0.6, 0.9}},         {"cooktop", {0.6, 0.6, 0.9}},
      {"dishwasher", {0.6, 0.6, 0.85}},   {"coffee_machine", {0.4, 0.4, 1.0}},
      {"washer", {0.6, 0.6, 0.85}},       {"dryer", {0.6, 0.6, 0.85}},
      {"piano", {1.5, 0.6, 1.0}},         {"treadmill", {1.8, 0.8, 0.2}},
      {"loudspeaker", {0.4, 0.4, 1.0}},   {"speaker_system", {0.8, 0.4, 0.8}},
  };
  auto it = kSizes.find(type);
  if (it != kSizes.end()) return it->second;
  return {0.8, 0.6, 0.75};  // unknown type: a small side table
}

void GeneratorConfig::Read(core::ConfigReader& r) {
  r.Get("housekeep_csv", &housekeep_csv);
  r.Get("splits_yaml", &splits_yaml);
  r.GetChoice("normalisation", &normalisation, {"absolute", "room_minmax", "positive", "share"});
  r.GetChoice("incorrect_rank1", &incorrect_rank1, {"least_likely", "most_likely"});
  r.GetChoice("mode", &mode, {"paper", "per_object"});
  r.Get("objects_per_surface", &objects_per_surface, core::Range::Between(1, 8));
  r.GetChoice("target_split", &target_split, housekeep::SplitNames());
  r.GetChoice("object_split", &object_split, housekeep::SplitNames());
  r.Get("object_classes", &object_classes);
  r.Get("target", &target);
  r.Get("obstacles_per_surface", &obstacles_per_surface, core::Range::Between(0, 8));
  r.Get("obstacle_height_m", &obstacle_height_m, core::Range::Positive());
  r.Get("obstacle_thickness_m", &obstacle_thickness_m, core::Range::Positive());
  r.Get("obstacle_length_frac", &obstacle_length_frac, core::Range::Between(0.05, 1.0));
  r.Get("room_size_m", &room_size_m, core::Range::Between(3.5, 20.0));
  r.Get("grid_columns", &grid_columns, core::Range::Between(1, 8));
  r.Get("doorway_m", &doorway_m, core::Range::Between(0.6, 2.0));
  r.Get("wall_thickness_m", &wall_thickness_m, core::Range::Positive());
  r.Get("wall_height_m", &wall_height_m, core::Range::Positive());
  r.Get("wall_gap_m", &wall_gap_m, core::Range::NonNegative());
  r.Get("object_size_m", &object_size_m, core::Range::Between(0.01, 0.5));
  r.Get("object_reach_depth_m", &object_reach_depth_m, core::Range::NonNegative());
  if (Mode() == PlacementMode::kPerObject) {
    if (object_classes.empty()) r.Fail("object_classes", "needs at least one class");
    if (!target.empty() &&
        std::find(object_classes.begin(), object_classes.end(), target) == object_classes.end())
      r.Fail("target", "'" + target + "' must be one of object_classes (mode: per_object)");
  }
}

PlacementMode GeneratorConfig::Mode() const {
  if (mode == "paper") return PlacementMode::kPaper;
  if (mode == "per_object") return PlacementMode::kPerObject;
  throw std::invalid_argument("generator.mode '" + mode + "': expected paper or per_object");
}

GeneratorData LoadGeneratorData(const GeneratorConfig& cfg) {
  GeneratorData d{PlacementModel::Load(cfg.housekeep_csv, ParseNormalisation(cfg.normalisation),
                                       ParseIncorrectOrder(cfg.incorrect_rank1)),
                  std::nullopt};
  if (cfg.Mode() == PlacementMode::kPaper) {
    if (std::string text; !core::ReadFile(cfg.splits_yaml, &text))
      throw std::runtime_error(cfg.splits_yaml +
                               ": cannot read the Housekeep splits (mode paper "
                               "draws the task object from generator.target_split; set "
                               "generator.splits_yaml or pass --splits)");
    d.splits = housekeep::LoadSplits(cfg.splits_yaml);
  }
  return d;
}

LayoutSpec LayoutSpec::Parse(const std::string& s) {
  LayoutSpec l;
  char r = 0, c = 0;
  int used = 0;
  if (std::sscanf(s.c_str(), "%d%c%d%c%n", &l.rooms, &r, &l.surfaces, &c, &used) != 4 || r != 'r' ||
      c != 's' || used != static_cast<int>(s.size()) || l.rooms <= 0 || l.surfaces <= 0 ||
      l.surfaces % l.rooms != 0 || l.surfaces / l.rooms > 4)
    throw std::invalid_argument("layout '" + s +
                                "': expected <R>r<S>s with S a multiple of R and S/R <= 4, "
                                "e.g. 4r8s, 4r16s, 6r12s, 6r24s, 8r16s, 8r32s");
  return l;
}

std::string LayoutSpec::Name() const {
  return std::to_string(rooms) + "r" + std::to_string(surfaces) + "s";
}

namespace {

// k distinct items of `from`, in draw order.
std::vector<std::string> Draw(std::vector<std::string> from, int k, core::Rng& rng) {
  std::vector<std::string> out;
  for (int i = 0; i < k; ++i) {
    const int j = static_cast<int>(Uniform01(rng) * static_cast<double>(from.size()));
    out.push_back(from[j]);
    from.erase(from.begin() + j);
  }
  return out;
}

core::Box WallBox(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const GeneratorConfig& c,
                  const std::string& name) {
  core::Box w;
  w.name = name;
  const double len = (b - a).norm();
  w.center = {0.5 * (a.x() + b.x()), 0.5 * (a.y() + b.y()), 0.5 * c.wall_height_m};
  w.half = {0.5 * len, 0.5 * c.wall_thickness_m, 0.5 * c.wall_height_m};
  w.yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
  return w;
}

// A wall from a to b with a centred doorway (two segments) or without (one).
void AddWall(core::Household* h, const Eigen::Vector2d& a, const Eigen::Vector2d& b, bool doorway,
             const GeneratorConfig& c) {
  const std::string base = "wall_" + std::to_string(h->walls.size());
  if (!doorway) {
    h->walls.push_back(WallBox(a, b, c, base));
    return;
  }
  const Eigen::Vector2d dir = (b - a).normalized();
  const Eigen::Vector2d mid = 0.5 * (a + b);
  h->walls.push_back(WallBox(a, mid - 0.5 * c.doorway_m * dir, c, base + "a"));
  h->walls.push_back(WallBox(mid + 0.5 * c.doorway_m * dir, b, c, base + "b"));
}

}  // namespace

namespace {

bool TryGenerate(const PlacementModel& model, const ObjectSplits* splits,
                 const GeneratorConfig& cfg, const LayoutSpec& spec, bool adversarial,
                 core::Rng& rng, core::Household* out) {
  core::Household h;
  const int per_room = spec.surfaces / spec.rooms;
  std::vector<std::string> eligible;
  for (const auto& rt : model.RoomTypes())
    if (static_cast<int>(model.Receptacles(rt).size()) >= per_room) eligible.push_back(rt);
  if (static_cast<int>(eligible.size()) < spec.rooms)
    throw std::runtime_error("layout " + spec.Name() + ": only " + std::to_string(eligible.size()) +
                             " room types have " + std::to_string(per_room) + " receptacle types");
  const std::vector<std::string> room_types = Draw(eligible, spec.rooms, rng);

  const double L = cfg.room_size_m;
  const int C = cfg.grid_columns;
  const double t = 0.5 * cfg.wall_thickness_m;
  for (int i = 0; i < spec.rooms; ++i) {
    core::Room r;
    r.name = room_types[i];
    r.type = room_types[i];
    const double x0 = (i % C) * L, y0 = (i / C) * L;
    r.bounds.min = {x0, y0};
    r.bounds.max = {x0 + L, y0 + L};
    h.rooms.push_back(r);
  }
  // Walls: each room owns its bottom and left edges (doorway to the neighbour there, outer
  // wall otherwise) and its top/right edges only where no neighbour room exists.
  for (int i = 0; i < spec.rooms; ++i) {
    const int col = i % C, row = i / C;
    const Eigen::Vector2d p00 = h.rooms[i].bounds.min, p11 = h.rooms[i].bounds.max;
    const Eigen::Vector2d p10(p11.x(), p00.y()), p01(p00.x(), p11.y());
    AddWall(&h, p00, p10, row > 0, cfg);
    AddWall(&h, p00, p01, col > 0, cfg);
    if (i + C >= spec.rooms) AddWall(&h, p01, p11, false, cfg);
    if (col == C - 1 || i + 1 >= spec.rooms) AddWall(&h, p10, p11, false, cfg);
  }

  // Surfaces: up to four slots per room in a pinwheel along the walls, clear of the
  // doorways (centred on each wall) and >= 1.9 m apart, leaving the room centre free.
  const double a = 0.22 * L;
  const double max_len = 2.0 * std::min(a - t - 0.05, 0.5 * L - 0.5 * cfg.doorway_m - a);
  const double max_depth = std::min(0.9, 0.5 * L - t - cfg.wall_gap_m - 1.4);
  for (int i = 0; i < spec.rooms; ++i) {
    const auto recs = Draw(model.Receptacles(room_types[i]), per_room, rng);
    const auto slot_names = Draw({"0", "1", "2", "3"}, per_room, rng);
    const double x0 = h.rooms[i].bounds.min.x(), y0 = h.rooms[i].bounds.min.y();
    for (int k = 0; k < per_room; ++k) {
      const SurfaceSize sz = SizeOfSurfaceType(recs[k]);
      const double len = std::min(sz.length_m, max_len);
      const double dep = std::min(sz.depth_m, max_depth);
      const double off = t + cfg.wall_gap_m + 0.5 * dep;  // centre from the wall line
      core::Surface s;
      s.name = room_types[i] + "_" + recs[k];
      s.type = recs[k];
      s.room = room_types[i];
      s.box.name = s.name;
      s.box.half = {0.5 * len, 0.5 * dep, 0.5 * sz.height_m};
      const int slot = slot_names[k][0] - '0';
      switch (slot) {
        case 0:
          s.box.center = {x0 + a, y0 + off, 0};
          s.box.yaw = 0;
          break;
        case 1:
          s.box.center = {x0 + L - off, y0 + a, 0};
          s.box.yaw = 0.5 * core::kPi;
          break;
        case 2:
          s.box.center = {x0 + L - a, y0 + L - off, 0};
          s.box.yaw = 0;
          break;
        default:
          s.box.center = {x0 + off, y0 + L - a, 0};
          s.box.yaw = 0.5 * core::kPi;
          break;
      }
      s.box.center.z() = s.box.half.z();
      h.surfaces.push_back(s);
    }
  }

  // Thin occluders standing on each surface near one of its edges.
  for (const auto& s : h.surfaces) {
    for (int k = 0; k < cfg.obstacles_per_surface; ++k) {
      const int edge = static_cast<int>(Uniform01(rng) * 4.0);
      const bool along_x = edge < 2;  // edges 0/1: parallel to the box x axis
      const double edge_len = 2.0 * (along_x ? s.box.half.x() : s.box.half.y());
      const double across = along_x ? s.box.half.y() : s.box.half.x();
      const double len = cfg.obstacle_length_frac * edge_len;
      const double th = std::min(cfg.obstacle_thickness_m, across);
      const double slide = (Uniform01(rng) - 0.5) * (edge_len - len);
      const double inset = across - 0.5 * th - std::min(0.02, across - 0.5 * th);
      const double sign = (edge % 2 == 0) ? -1.0 : 1.0;
      core::Box b;
      b.name = s.name + "_occluder" + std::to_string(k);
      const Eigen::Vector3d local = along_x ? Eigen::Vector3d(slide, sign * inset, 0)
                                            : Eigen::Vector3d(sign * inset, slide, 0);
      b.center = s.box.ToWorld(local);
      b.center.z() = s.box.TopZ() + 0.5 * cfg.obstacle_height_m;
      b.half = along_x ? Eigen::Vector3d(0.5 * len, 0.5 * th, 0.5 * cfg.obstacle_height_m)
                       : Eigen::Vector3d(0.5 * th, 0.5 * len, 0.5 * cfg.obstacle_height_m);
      b.yaw = s.box.yaw;
      h.obstacles.push_back(b);
    }
  }

  const std::string target = PlaceObjects(model, splits, cfg, adversarial, rng, &h);
  if (target.empty()) return false;
  // Task: bring the target to another surface.
  const int ti = h.ObjectIndex(target);
  std::vector<double> goal_w(h.surfaces.size(), 1.0);
  goal_w[h.SurfaceIndex(h.objects[ti].surface)] = 0.0;
  h.task.target = target;
  h.task.goal_surface = h.surfaces[SampleIndex(goal_w, rng)].name;
  h.robot_start = {h.rooms[0].bounds.Center().x(), h.rooms[0].bounds.Center().y(), 0.0};
  *out = std::move(h);
  return true;
}

}  // namespace

core::Household Generate(const PlacementModel& model, const GeneratorConfig& cfg,
                         const LayoutSpec& spec, uint64_t seed, bool adversarial) {
  return Generate(model, nullptr, cfg, spec, seed, adversarial);
}

core::Household Generate(const PlacementModel& model, const ObjectSplits* splits,
                         const GeneratorConfig& cfg, const LayoutSpec& spec, uint64_t seed,
                         bool adversarial) {
  const bool paper = cfg.Mode() == PlacementMode::kPaper;
  if (paper && !splits && cfg.target.empty())
    throw std::invalid_argument(
        "generator: mode paper needs the Housekeep splits "
        "(generator.splits_yaml) to draw the task object");
  if (paper && !cfg.target.empty() && !model.Known(cfg.target))
    throw std::invalid_argument("generator.target '" + cfg.target +
                                "' is not a Housekeep object class");
  for (int attempt = 0; attempt < 100; ++attempt) {
    core::Rng rng(
        core::DeriveSeed(seed, "generator/" + spec.Name() + "/" + std::to_string(attempt)));
    core::Household h;
    if (TryGenerate(model, splits, cfg, spec, adversarial, rng, &h)) {
      h.name = "housekeep_" + spec.Name() + "_" + std::to_string(seed) +
               (adversarial ? "_adversarial" : "");
      h.seed = seed;
      core::ValidateHousehold(h, h.name);
      return h;
    }
  }
  throw std::runtime_error("generator: no valid task (target '" +
                           (cfg.target.empty() ? cfg.target_split + " split" : cfg.target) +
                           "' placed exactly once) in 100 households of layout " + spec.Name());
}

}  // namespace coco::generator
