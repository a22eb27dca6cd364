#include "coco/visibility/bullet_visibility.h"

#include <btBulletCollisionCommon.h>

#include <cmath>
#include <stdexcept>

namespace coco::visibility {
namespace {

btVector3 Bt(const Eigen::Vector3d& v) {
  return {static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()), static_cast<btScalar>(v.z())};
}

// Exact segment-vs-oriented-box test (slab method, double precision) for one broadphase
// candidate. Bullet's convex ray cast (GJK) is approximate to several millimetres, which is
// too coarse for points resting on a surface top, so Bullet does the culling (dynamic AABB
// tree) and this does the narrow phase.
struct BoxData {
  Eigen::Vector3d center, half;
  double c = 1.0, s = 0.0;  // cos/sin of yaw
};

bool SegmentHitsBox(const BoxData& b, const Eigen::Vector3d& a, const Eigen::Vector3d& e) {
  auto local = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d d = p - b.center;
    return Eigen::Vector3d(b.c * d.x() + b.s * d.y(), -b.s * d.x() + b.c * d.y(), d.z());
  };
  const Eigen::Vector3d p0 = local(a), dir = local(e) - p0;
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(dir[k]) < 1e-15) {
      if (std::abs(p0[k]) > b.half[k]) return false;
      continue;
    }
    double ta = (-b.half[k] - p0[k]) / dir[k], tb = (b.half[k] - p0[k]) / dir[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

// Any hit occludes: the first exact hit is recorded and every later candidate is skipped.
// Bullet calls needsCollision() once per broadphase candidate; returning false keeps its own
// (approximate) narrow phase from running.
struct ExactRayCallback : public btCollisionWorld::RayResultCallback {
  const btCollisionObject* ignore = nullptr;
  Eigen::Vector3d from, to;
  mutable bool hit = false;
  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (hit) return false;
    const auto* obj = static_cast<const btCollisionObject*>(proxy->m_clientObject);
    if (obj == ignore) return false;
    const auto* box = static_cast<const BoxData*>(obj->getUserPointer());
    if (box != nullptr && SegmentHitsBox(*box, from, to)) hit = true;
    return false;
  }
  btScalar addSingleResult(btCollisionWorld::LocalRayResult&, bool) override { return 1; }
};

}  // namespace

struct BulletVisibility::World {
  struct Entry {
    std::string name;
    std::unique_ptr<BoxData> data;
    std::unique_ptr<btBoxShape> shape;
    std::unique_ptr<btCollisionObject> object;
  };
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};
  std::vector<Entry> statics;
  std::vector<Entry> dynamics;

  ~World() {
    for (auto& e : dynamics) world.removeCollisionObject(e.object.get());
    for (auto& e : statics) world.removeCollisionObject(e.object.get());
  }

  Entry Make(const core::Box& b) {
    if (!(b.half.x() > 0 && b.half.y() > 0 && b.half.z() > 0))
      throw std::invalid_argument("visibility: box '" + b.name + "' needs positive half extents");
    Entry e;
    e.name = b.name;
    e.shape = std::make_unique<btBoxShape>(Bt(b.half));
    // Only the AABB of the shape is used (broadphase); it equals the box for a btBoxShape.
    e.shape->setMargin(0.001f);
    e.object = std::make_unique<btCollisionObject>();
    btTransform t;
    t.setIdentity();
    t.setOrigin(Bt(b.center));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(b.yaw)));
    e.object->setWorldTransform(t);
    e.object->setCollisionShape(e.shape.get());
    e.object->setCollisionFlags(btCollisionObject::CF_STATIC_OBJECT);
    e.data = std::make_unique<BoxData>();
    e.data->center = b.center;
    e.data->half = b.half;
    e.data->c = std::cos(b.yaw);
    e.data->s = std::sin(b.yaw);
    e.object->setUserPointer(e.data.get());
    world.addCollisionObject(e.object.get());
    return e;
  }

  const btCollisionObject* Find(const std::string& name) const {
    if (name.empty()) return nullptr;
    for (const auto& e : statics)
      if (e.name == name) return e.object.get();
    for (const auto& e : dynamics)
      if (e.name == name) return e.object.get();
    return nullptr;
  }
};

BulletVisibility::BulletVisibility(const core::Household& h, const core::CameraConfig& camera,
                                   VisibilityOptions options)
    : world_(std::make_unique<World>()), camera_(camera), options_(options) {
  for (const auto& w : h.walls) world_->statics.push_back(world_->Make(w));
  for (const auto& s : h.surfaces) {
    core::Box b = s.box;
    if (b.name.empty()) b.name = s.name;
    world_->statics.push_back(world_->Make(b));
  }
  for (const auto& o : h.obstacles) world_->statics.push_back(world_->Make(o));
  if (options_.include_objects)
    for (const auto& o : h.objects) world_->statics.push_back(world_->Make(ObjectBox(o)));
  world_->world.updateAabbs();
}

BulletVisibility::~BulletVisibility() = default;

void BulletVisibility::SetDynamicOccluders(const std::vector<core::Box>& boxes) {
  for (auto& e : world_->dynamics) world_->world.removeCollisionObject(e.object.get());
  world_->dynamics.clear();
  for (const auto& b : boxes) world_->dynamics.push_back(world_->Make(b));
  world_->world.updateAabbs();
}

int BulletVisibility::num_static() const { return static_cast<int>(world_->statics.size()); }
int BulletVisibility::num_dynamic() const { return static_cast<int>(world_->dynamics.size()); }

void BulletVisibility::Visible(const core::CameraPose& pose,
                               const std::vector<Eigen::Vector3d>& points,
                               std::vector<uint8_t>* mask) const {
  VisibleIgnoring(pose, points, "", mask);
}

void BulletVisibility::VisibleIgnoring(const core::CameraPose& pose,
                                       const std::vector<Eigen::Vector3d>& points,
                                       const std::string& ignore,
                                       std::vector<uint8_t>* mask) const {
  mask->assign(points.size(), 0);
  const btCollisionObject* skip = world_->Find(ignore);
  const btVector3 from = Bt(pose.position);
  VisibilityStats st;
  st.tested = static_cast<int64_t>(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d& p = points[i];
    if (!core::InFrustum(camera_, pose, p)) continue;
    ++st.in_frustum;
    const Eigen::Vector3d d = p - pose.position;
    const double len = d.norm();
    if (len <= options_.epsilon_m) {  // only with min_range_m < epsilon: nothing in between
      (*mask)[i] = 1;
      ++st.visible;
      continue;
    }
    const Eigen::Vector3d end = pose.position + d * ((len - options_.epsilon_m) / len);
    ExactRayCallback cb;
    cb.ignore = skip;
    cb.from = pose.position;
    cb.to = end;
    world_->world.rayTest(from, Bt(end), cb);
    if (!cb.hit) {
      (*mask)[i] = 1;
      ++st.visible;
    }
  }
  stats_ = st;
}

bool BulletVisibility::SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                    const std::string& ignore) const {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  if (len <= options_.epsilon_m) return true;
  ExactRayCallback cb;
  cb.ignore = world_->Find(ignore);
  cb.from = a;
  cb.to = a + d * ((len - options_.epsilon_m) / len);
  world_->world.rayTest(Bt(cb.from), Bt(cb.to), cb);
  return !cb.hit;
}

double BulletVisibility::VisibleFraction(const core::CameraPose& pose, const core::Box& box,
                                         const std::string& ignore) const {
  const std::vector<Eigen::Vector3d> pts = BoxSamplePoints(box);
  std::vector<uint8_t> mask;
  VisibleIgnoring(pose, pts, ignore, &mask);
  int n = 0;
  for (uint8_t m : mask) n += m;
  return static_cast<double>(n) / static_cast<double>(pts.size());
}

std::vector<Eigen::Vector3d> BoxSamplePoints(const core::Box& box, double shrink) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(15);
  const Eigen::Vector3d h = box.half * shrink;
  for (int sx : {-1, 1})
    for (int sy : {-1, 1})
      for (int sz : {-1, 1}) out.push_back(box.ToWorld({sx * h.x(), sy * h.y(), sz * h.z()}));
  out.push_back(box.center);
  for (int axis = 0; axis < 3; ++axis)
    for (int s : {-1, 1}) {
      Eigen::Vector3d l = Eigen::Vector3d::Zero();
      l[axis] = s * h[axis];
      out.push_back(box.ToWorld(l));
    }
  return out;
}

core::Box ObjectBox(const core::ObjectPlacement& o) {
  core::Box b;
  b.name = o.name;
  b.center = o.position;
  b.half = o.half;
  b.yaw = 0.0;
  return b;
}

std::function<std::unique_ptr<core::VisibilityModel>(const core::Household&)> Factory(
    const core::CameraConfig& camera) {
  return [camera](const core::Household& known) -> std::unique_ptr<core::VisibilityModel> {
    return std::make_unique<BulletVisibility>(known, camera);
  };
}

}  // namespace coco::visibility
