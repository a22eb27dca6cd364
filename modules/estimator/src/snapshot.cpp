// Estimator::Snapshot / Restore: the whole state as CBOR (nlohmann::json::to_cbor).
// Particle coordinates and weights are stored as CBOR byte strings of host-order IEEE-754
// doubles (exact, compact); everything else as plain JSON values. Format in docs/estimator.md.
#include <cstring>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coco/estimator/estimator.h"

namespace coco::estimator {

namespace {

constexpr const char* kFormat = "coco_estimator_snapshot";
constexpr int kVersion = 1;

nlohmann::json Blob(const std::vector<double>& v) {
  std::vector<uint8_t> bytes(v.size() * sizeof(double));
  if (!v.empty()) std::memcpy(bytes.data(), v.data(), bytes.size());
  return nlohmann::json::binary(std::move(bytes));
}

std::vector<double> Unblob(const nlohmann::json& j, size_t n, const std::string& what) {
  const auto& b = j.get_binary();
  if (b.size() != n * sizeof(double))
    throw std::invalid_argument("snapshot: " + what + " has " + std::to_string(b.size()) +
                                " bytes, expected " + std::to_string(n * sizeof(double)));
  std::vector<double> v(n);
  if (n) std::memcpy(v.data(), b.data(), b.size());
  return v;
}

nlohmann::json Vec3(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }
Eigen::Vector3d Vec3(const nlohmann::json& j) {
  return {j.at(0).get<double>(), j.at(1).get<double>(), j.at(2).get<double>()};
}

}  // namespace

std::string Estimator::Snapshot() const {
  const std::vector<uint8_t> bytes = nlohmann::json::to_cbor(SnapshotJson());
  return std::string(bytes.begin(), bytes.end());
}

void Estimator::Restore(const std::string& snapshot) {
  nlohmann::json j;
  try {
    j = nlohmann::json::from_cbor(std::vector<uint8_t>(snapshot.begin(), snapshot.end()));
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("snapshot: not CBOR: ") + e.what());
  }
  RestoreJson(j);
}

nlohmann::json Estimator::SnapshotJson() const {
  nlohmann::json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  nlohmann::json rooms = nlohmann::json::array(), surfaces = nlohmann::json::array();
  for (const auto& r : known_.rooms) rooms.push_back(r.name);
  for (const auto& s : known_.surfaces) surfaces.push_back(s.name);
  j["rooms"] = rooms;
  j["surfaces"] = surfaces;
  j["method"] = method_.name;
  j["num_particles"] = cfg_.num_particles;
  j["seq"] = seq_;
  j["last_command_id"] = last_command_id_;
  j["applied_commands"] = applied_commands_;
  std::ostringstream rng;
  rng << rng_;
  j["rng"] = rng.str();
  j["task_objects"] = task_names_;
  j["tag"] = tag_;
  nlohmann::json in;
  in["room_prior"] = inputs_.room_prior;
  in["surface_prior"] = inputs_.surface_prior;
  nlohmann::json sims = nlohmann::json::array();
  for (const auto& [k, v] : inputs_.similarity) sims.push_back({k.first, k.second, v});
  in["similarity"] = sims;
  in["toggle"] = inputs_.toggle;
  j["inputs"] = in;
  nlohmann::json det = nlohmann::json::array();
  for (const auto& [id, d] : detected_)
    det.push_back({{"id", id},
                   {"name", d.box.name},
                   {"center", Vec3(d.box.center)},
                   {"half", Vec3(d.box.half)},
                   {"yaw", d.box.yaw},
                   {"class", d.cls},
                   {"remembered", d.remembered}});
  j["detected"] = det;
  nlohmann::json objs = nlohmann::json::array();
  for (const auto& o : objects_) {
    nlohmann::json jo;
    jo["name"] = o.name;
    jo["room_prob"] = o.room_prob;
    jo["surface_given_room"] = o.surface_given_room;
    jo["visibility"] = o.visibility;
    jo["found"] = o.found;
    jo["found_position"] = Vec3(o.found_position);
    jo["found_surface"] = o.found_surface;
    nlohmann::json fs = nlohmann::json::array();
    for (const auto& f : o.filters) {
      const size_t n = f.positions().size();
      std::vector<double> x(n), y(n), z(n);
      for (size_t i = 0; i < n; ++i) {
        x[i] = f.positions()[i].x();
        y[i] = f.positions()[i].y();
        z[i] = f.positions()[i].z();
      }
      fs.push_back({{"x", Blob(x)}, {"y", Blob(y)}, {"z", Blob(z)}, {"w", Blob(f.weights())}});
    }
    jo["filters"] = fs;
    objs.push_back(jo);
  }
  j["objects"] = objs;
  return j;
}

void Estimator::RestoreJson(const nlohmann::json& j) {
  try {
    if (j.at("format") != kFormat || j.at("version") != kVersion)
      throw std::invalid_argument("snapshot: not a coco_estimator_snapshot version 1");
    std::vector<std::string> rooms, surfaces;
    for (const auto& r : known_.rooms) rooms.push_back(r.name);
    for (const auto& s : known_.surfaces) surfaces.push_back(s.name);
    if (j.at("rooms").get<std::vector<std::string>>() != rooms ||
        j.at("surfaces").get<std::vector<std::string>>() != surfaces)
      throw std::invalid_argument("snapshot: taken for another household (rooms/surfaces differ)");
    if (j.at("method").get<std::string>() != method_.name)
      throw std::invalid_argument("snapshot: method '" + j.at("method").get<std::string>() +
                                  "', estimator runs '" + method_.name + "'");
    if (j.at("num_particles").get<int>() != cfg_.num_particles)
      throw std::invalid_argument("snapshot: num_particles differs from estimator.num_particles");

    SemanticInputs in;
    const auto& ji = j.at("inputs");
    in.room_prior = ji.at("room_prior").get<std::map<std::string, std::vector<double>>>();
    in.surface_prior = ji.at("surface_prior").get<std::map<std::string, std::vector<double>>>();
    for (const auto& s : ji.at("similarity"))
      in.similarity[{s.at(0).get<std::string>(), s.at(1).get<std::string>()}] =
          s.at(2).get<double>();
    in.toggle = ji.at("toggle").get<std::map<std::string, double>>();

    std::vector<ObjectState> objs;
    const size_t S = surfaces.size();
    for (const auto& jo : j.at("objects")) {
      ObjectState o;
      o.name = jo.at("name").get<std::string>();
      o.room_prob = jo.at("room_prob").get<std::vector<double>>();
      o.surface_given_room = jo.at("surface_given_room").get<std::vector<double>>();
      o.visibility = jo.at("visibility").get<std::vector<double>>();
      if (o.room_prob.size() != rooms.size() || o.surface_given_room.size() != S ||
          o.visibility.size() != S)
        throw std::invalid_argument("snapshot: object '" + o.name + "' has wrong sizes");
      o.found = jo.at("found").get<bool>();
      o.found_position = Vec3(jo.at("found_position"));
      o.found_surface = jo.at("found_surface").get<int>();
      const auto& fs = jo.at("filters");
      if (fs.size() != S) throw std::invalid_argument("snapshot: wrong number of filters");
      const size_t n = static_cast<size_t>(cfg_.num_particles);
      for (size_t s = 0; s < S; ++s) {
        const std::string what = o.name + "/" + surfaces[s];
        auto x = Unblob(fs[s].at("x"), n, what + ".x");
        auto y = Unblob(fs[s].at("y"), n, what + ".y");
        auto z = Unblob(fs[s].at("z"), n, what + ".z");
        auto w = Unblob(fs[s].at("w"), n, what + ".w");
        std::vector<Eigen::Vector3d> p(n);
        for (size_t i = 0; i < n; ++i) p[i] = {x[i], y[i], z[i]};
        SurfaceParticleFilter f(known_.surfaces[s].box, cfg_.num_particles, cfg_.particle_height_m);
        f.Set(std::move(p), std::move(w));
        o.filters.push_back(std::move(f));
      }
      objs.push_back(std::move(o));
    }
    std::map<std::string, DetectedObject> det;
    for (const auto& d : j.at("detected")) {
      core::Box b;
      b.name = d.at("name").get<std::string>();
      b.center = Vec3(d.at("center"));
      b.half = Vec3(d.at("half"));
      b.yaw = d.at("yaw").get<double>();
      const std::string id = d.at("id").get<std::string>();
      // "class" since the occluder export, "remembered" since the memory's occluders
      det[id] = {b, d.value("class", id), d.value("remembered", false)};
    }
    core::Rng rng;
    std::istringstream rs(j.at("rng").get<std::string>());
    rs >> rng;
    if (!rs) throw std::invalid_argument("snapshot: bad rng state");

    // Commit only after everything parsed.
    objects_ = std::move(objs);
    task_names_ = j.at("task_objects").get<std::vector<std::string>>();
    tag_ = j.at("tag").get<std::string>();
    inputs_ = std::move(in);
    detected_ = std::move(det);
    applied_commands_ = j.at("applied_commands").get<std::set<int64_t>>();
    seq_ = j.at("seq").get<int64_t>();
    last_command_id_ = j.at("last_command_id").get<int64_t>();
    rng_ = rng;
    RefreshOccluders();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("snapshot: malformed: ") + e.what());
  }
}

}  // namespace coco::estimator
