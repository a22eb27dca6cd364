#include "coco/planner/geodesic.h"

#include <cmath>
#include <deque>
#include <limits>
#include <queue>

namespace coco::planner {

GeodesicMap::GeodesicMap(const CollisionWorld& world, double cell_m, double radius_m)
    : cell_(cell_m), origin_(world.bounds().min) {
  const Eigen::Vector2d ext = world.bounds().max - world.bounds().min;
  nx_ = std::max(1, static_cast<int>(std::ceil(ext.x() / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(ext.y() / cell_)));
  free_.assign(nx_ * ny_, 0);
  for (int c = 0; c < nx_ * ny_; ++c) free_[c] = world.Free(Center(c), radius_m) ? 1 : 0;
  // Multi-source BFS from the free cells: where an occupied cell's query snaps to.
  nearest_free_.assign(nx_ * ny_, -1);
  std::deque<int> q;
  for (int c = 0; c < nx_ * ny_; ++c)
    if (free_[c]) {
      nearest_free_[c] = c;
      q.push_back(c);
    }
  while (!q.empty()) {
    const int c = q.front();
    q.pop_front();
    const int x = c % nx_, y = c / nx_;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= nx_ || yy >= ny_) continue;
        const int n = yy * nx_ + xx;
        if (nearest_free_[n] >= 0) continue;
        nearest_free_[n] = nearest_free_[c];
        q.push_back(n);
      }
  }
}

int GeodesicMap::Cell(const Eigen::Vector2d& p) const {
  const int x = std::clamp(static_cast<int>((p.x() - origin_.x()) / cell_), 0, nx_ - 1);
  const int y = std::clamp(static_cast<int>((p.y() - origin_.y()) / cell_), 0, ny_ - 1);
  return y * nx_ + x;
}

Eigen::Vector2d GeodesicMap::Center(int c) const {
  return origin_ + cell_ * Eigen::Vector2d((c % nx_) + 0.5, (c / nx_) + 0.5);
}

const std::vector<float>& GeodesicMap::Field(int target) {
  auto it = fields_.find(target);
  if (it != fields_.end()) return it->second;
  std::vector<float> d(nx_ * ny_, std::numeric_limits<float>::infinity());
  using Item = std::pair<float, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  d[target] = 0.0f;
  q.push({0.0f, target});
  const float diag = static_cast<float>(cell_ * std::sqrt(2.0)),
              straight = static_cast<float>(cell_);
  while (!q.empty()) {
    auto [dc, c] = q.top();
    q.pop();
    if (dc > d[c]) continue;
    const int x = c % nx_, y = c / nx_;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (!dx && !dy) continue;
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= nx_ || yy >= ny_) continue;
        const int n = yy * nx_ + xx;
        if (!free_[n]) continue;
        // No corner cutting between two occupied cells.
        if (dx && dy && (!free_[y * nx_ + xx] || !free_[yy * nx_ + x])) continue;
        const float nd = dc + ((dx && dy) ? diag : straight);
        if (nd < d[n]) {
          d[n] = nd;
          q.push({nd, n});
        }
      }
  }
  return fields_.emplace(target, std::move(d)).first->second;
}

double GeodesicMap::Distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double euclid = (a - b).norm();
  const int ca = nearest_free_[Cell(a)], cb = nearest_free_[Cell(b)];
  if (ca < 0 || cb < 0) return euclid;
  const double snap = (a - Center(ca)).norm() + (b - Center(cb)).norm();
  const double grid = Field(cb)[ca];
  if (!std::isfinite(grid)) return euclid;
  // The grid path between cell centres (octile, up to 8% long), plus getting to and from
  // them, less one cell for the centre offsets; never below the straight line.
  return std::max(euclid, grid + snap - cell_);
}

bool GeodesicMap::Path(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                       std::vector<Eigen::Vector2d>* pts) {
  pts->clear();
  const int ca = nearest_free_[Cell(a)], cb = nearest_free_[Cell(b)];
  if (ca < 0 || cb < 0) return false;
  const std::vector<float>& d = Field(cb);
  if (!std::isfinite(d[ca])) return false;
  pts->push_back(a);
  int c = ca;
  while (c != cb) {
    pts->push_back(Center(c));
    const int x = c % nx_, y = c / nx_;
    int next = c;
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int xx = x + dx, yy = y + dy;
        if (xx < 0 || yy < 0 || xx >= nx_ || yy >= ny_) continue;
        const int n = yy * nx_ + xx;
        if (d[n] < d[next]) next = n;
      }
    if (next == c) return false;  // cannot happen on a Dijkstra field; guards the loop
    c = next;
  }
  pts->push_back(Center(cb));
  pts->push_back(b);
  return true;
}

}  // namespace coco::planner
