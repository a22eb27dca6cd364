// The household model: rooms, surfaces, walls, obstacles, object classes, and (for the
// simulator only) the true object placements. Loaded from and written to a layout YAML.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "coco/core/config.h"
#include "coco/core/geometry.h"

namespace coco::core {

struct Room {
  std::string name;  ///< unique, e.g. "kitchen"
  std::string type;  ///< Housekeep room type, e.g. "kitchen"
  Rect bounds;       ///< footprint [m], map frame
};

struct Surface {
  std::string name;  ///< unique, e.g. "table"
  std::string type;  ///< Housekeep receptacle type, e.g. "table"
  std::string room;  ///< containing room name
  Box box;           ///< solid box; objects rest on its top face
};

/// A true object placement. Only the simulator (and tests) may read these.
struct ObjectPlacement {
  std::string name;                                    ///< instance name, unique, e.g. "apple"
  std::string cls;                                     ///< object class, e.g. "apple"
  std::string surface;                                 ///< surface it rests on
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< centre [m], map frame
  Eigen::Vector3d half = Eigen::Vector3d(0.04, 0.04, 0.04);  ///< half extents [m]
};

/// A fetch task: bring `target` (object class) to `goal_surface`.
struct Task {
  std::string target;
  std::string goal_surface;
};

struct Household {
  std::string name;
  std::vector<Room> rooms;
  std::vector<Surface> surfaces;
  std::vector<Box> walls;      ///< wall segments as boxes
  std::vector<Box> obstacles;  ///< known static occluders (on surfaces or on the floor)
  std::vector<std::string> object_classes;  ///< classes that may be detected here
  std::vector<ObjectPlacement> objects;     ///< ground truth (absent in a known layout)
  Task task;
  Pose2 robot_start;
  uint64_t seed = 0;  ///< generator seed that produced it (0 for hand-written)

  int RoomIndex(const std::string& name) const;     ///< -1 if absent
  int SurfaceIndex(const std::string& name) const;  ///< -1 if absent
  int ObjectIndex(const std::string& name) const;   ///< -1 if absent
  /// Room index of surface s.
  int RoomOfSurface(int s) const;
  std::vector<int> SurfacesInRoom(int room) const;
  /// Room whose footprint contains p, -1 if none.
  int RoomAt(const Eigen::Vector2d& p) const;
  /// Everything a robot is told in advance: the layout without object placements.
  Household KnownLayout() const;
  /// Bounding rectangle of all rooms.
  Rect Bounds() const;
};

/// Checks names are unique and references resolve; throws ConfigError naming `source`.
void ValidateHousehold(const Household& h, const std::string& source);

/// Parses a layout file (format: docs/layout-format.md). Throws ConfigError.
Household LoadLayout(const std::string& path);
Household ParseLayout(ConfigReader& r);
/// Writes a layout YAML that LoadLayout reads back identically.
std::string LayoutToYaml(const Household& h);
void SaveLayout(const Household& h, const std::string& path);

}  // namespace coco::core
