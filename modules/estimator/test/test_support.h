// Test households and visibility models for the estimator tests.
//
// FractionVisibility makes v_s exact (the first fraction * n points of each query on a surface
// are visible), so posteriors can be checked against numbers worked out by hand.
// AnalyticVisibility is an independent slab-method ray caster (frustum from core::InFrustum,
// segment vs. oriented boxes), used where modules/visibility's BulletVisibility is not built.
#pragma once

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "coco/core/camera.h"
#include "coco/core/household.h"

namespace coco::estimator::test {

inline core::Surface MakeSurface(const std::string& name, const std::string& room, double x,
                                 double y, double hx = 0.35, double hy = 0.35,
                                 double height = 0.7) {
  core::Surface s;
  s.name = name;
  s.type = name;
  s.room = room;
  s.box.name = name;
  s.box.center = Eigen::Vector3d(x, y, 0.5 * height);
  s.box.half = Eigen::Vector3d(hx, hy, 0.5 * height);
  return s;
}

/// The 2-room / 3-surface house of Sec. IV-B: living_room (coffee_table, bench), kitchen
/// (table).
// The room and surface indices of TwoRoomHouse() (the order of h.rooms and h.surfaces).
constexpr int kLiving = 0, kKitchen = 1;
constexpr int kCoffee = 0, kBench = 1, kTable = 2;

inline core::Household TwoRoomHouse() {
  core::Household h;
  h.name = "hsr_apartment_test";
  core::Room lr{"living_room", "living room", {}};
  lr.bounds.min = {0, 0};
  lr.bounds.max = {5, 5};
  core::Room k{"kitchen", "kitchen", {}};
  k.bounds.min = {5, 0};
  k.bounds.max = {10, 5};
  h.rooms = {lr, k};
  h.surfaces = {MakeSurface("coffee_table", "living_room", 2.0, 2.0),
                MakeSurface("bench", "living_room", 2.0, 4.0),
                MakeSurface("table", "kitchen", 7.5, 2.5)};
  h.object_classes = {"apple", "banana", "screwdriver", "cracker_box", "cereal_box"};
  return h;
}

/// v_s = fraction[s] exactly: the first round(fraction * n) points of a query whose first
/// point lies on surface s are visible. The estimator queries one (object, surface) filter
/// at a time, so this fixes each surface's visibility.
class FractionVisibility : public core::VisibilityModel {
 public:
  explicit FractionVisibility(const core::Household& h) : h_(h) {}
  void Set(const std::string& surface, double fraction) { frac_[surface] = fraction; }
  void Clear() { frac_.clear(); }
  void Visible(const core::CameraPose&, const std::vector<Eigen::Vector3d>& pts,
               std::vector<uint8_t>* mask) const override {
    mask->assign(pts.size(), 0);
    if (pts.empty()) return;
    double f = 0.0;
    for (const auto& s : h_.surfaces)
      if (s.box.FootprintContains(pts[0].head<2>(), 1e-6)) {
        auto it = frac_.find(s.name);
        if (it != frac_.end()) f = it->second;
      }
    const size_t n = static_cast<size_t>(std::lround(f * pts.size()));
    for (size_t i = 0; i < n; ++i) (*mask)[i] = 1;
  }
  void SetDynamicOccluders(const std::vector<core::Box>& b) override { dynamic_ = b; }
  std::vector<core::Box> dynamic_;

 private:
  core::Household h_;
  std::map<std::string, double> frac_;
};

/// True iff segment a->b hits the oriented box (slab method in the box frame).
inline bool SegmentHitsBox(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           const core::Box& box) {
  const Eigen::Vector3d la = box.ToLocal(a), lb = box.ToLocal(b);
  const Eigen::Vector3d d = lb - la;
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-12) {
      if (la[i] < -box.half[i] || la[i] > box.half[i]) return false;
      continue;
    }
    double ta = (-box.half[i] - la[i]) / d[i], tb = (box.half[i] - la[i]) / d[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

/// Frustum + ray cast against the layout's surfaces, obstacles, walls and dynamic occluders;
/// the segment stops epsilon short of the point.
class AnalyticVisibility : public core::VisibilityModel {
 public:
  AnalyticVisibility(const core::Household& h, core::CameraConfig cam, double eps = 0.01)
      : cam_(cam), eps_(eps) {
    for (const auto& s : h.surfaces) static_.push_back(s.box);
    for (const auto& o : h.obstacles) static_.push_back(o);
    for (const auto& w : h.walls) static_.push_back(w);
  }
  bool VisiblePoint(const core::CameraPose& pose, const Eigen::Vector3d& p) const {
    if (!core::InFrustum(cam_, pose, p)) return false;
    const Eigen::Vector3d d = p - pose.position;
    const double len = d.norm();
    const Eigen::Vector3d end = pose.position + d * ((len - eps_) / len);
    for (const auto* list : {&static_, &dynamic_})
      for (const auto& b : *list)
        if (SegmentHitsBox(pose.position, end, b)) return false;
    return true;
  }
  void Visible(const core::CameraPose& pose, const std::vector<Eigen::Vector3d>& pts,
               std::vector<uint8_t>* mask) const override {
    mask->resize(pts.size());
    for (size_t i = 0; i < pts.size(); ++i) (*mask)[i] = VisiblePoint(pose, pts[i]) ? 1 : 0;
  }
  void SetDynamicOccluders(const std::vector<core::Box>& b) override { dynamic_ = b; }
  size_t num_dynamic() const { return dynamic_.size(); }

 private:
  core::CameraConfig cam_;
  double eps_;
  std::vector<core::Box> static_, dynamic_;
};

}  // namespace coco::estimator::test
