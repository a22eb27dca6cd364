// The household memory's snapshot form (coco/estimator/memory.h, docs/estimator.md): exact
// (doubles as binary), and every malformed or foreign field an error that names it.
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coco/estimator/memory.h"

namespace coco::estimator {
namespace {

constexpr const char* kMemoryFormat = "coco_household_memory";
constexpr int kMemoryVersion = 1;

std::string At(const std::string& path, const char* key) { return path + "." + key; }

const nlohmann::json& Field(const nlohmann::json& j, const char* key, const std::string& path) {
  if (!j.is_object() || !j.contains(key)) throw std::invalid_argument(At(path, key) + ": missing");
  return j.at(key);
}

}  // namespace

nlohmann::json HouseholdMemory::ToJson() const {
  nlohmann::json j;
  j["format"] = kMemoryFormat;
  j["version"] = kMemoryVersion;
  nlohmann::json surfaces = nlohmann::json::array(), cells = nlohmann::json::array();
  for (size_t s = 0; s < known_.surfaces.size(); ++s) {
    surfaces.push_back(known_.surfaces[s].name);
    cells.push_back({nx_[s], ny_[s]});
  }
  j["surfaces"] = surfaces;
  j["cells"] = cells;
  nlohmann::json es = nlohmann::json::array();
  for (const auto& e : entries_) {
    nlohmann::json je;
    je["kind"] = static_cast<int>(e.kind);
    je["time_s"] = e.time_s;
    je["episode"] = e.episode;
    je["surface"] = e.surface;
    std::vector<uint8_t> bytes(e.coverage.size() * sizeof(double));
    if (!bytes.empty()) std::memcpy(bytes.data(), e.coverage.data(), bytes.size());
    je["coverage"] = nlohmann::json::binary(std::move(bytes));
    nlohmann::json seen = nlohmann::json::array();
    for (const auto& s : e.seen)
      seen.push_back({{"class", s.cls},
                      {"cell", s.cell},
                      {"position", {s.position.x(), s.position.y(), s.position.z()}},
                      {"size", {s.size.x(), s.size.y(), s.size.z()}}});
    je["seen"] = seen;
    es.push_back(je);
  }
  j["entries"] = es;
  return j;
}

void HouseholdMemory::FromJson(const nlohmann::json& j) {
  const std::string root = "memory";
  try {
    if (Field(j, "format", root) != kMemoryFormat)
      throw std::invalid_argument(root + ".format: not '" + std::string(kMemoryFormat) + "'");
    if (Field(j, "version", root) != kMemoryVersion)
      throw std::invalid_argument(root + ".version: " + Field(j, "version", root).dump() +
                                  ", this build reads " + std::to_string(kMemoryVersion));
    const auto& surfaces = Field(j, "surfaces", root);
    const auto& cells = Field(j, "cells", root);
    if (!surfaces.is_array() || surfaces.size() != known_.surfaces.size() || !cells.is_array() ||
        cells.size() != known_.surfaces.size())
      throw std::invalid_argument(root + ".surfaces: " + std::to_string(surfaces.size()) +
                                  " surfaces, the layout has " +
                                  std::to_string(known_.surfaces.size()));
    for (size_t s = 0; s < known_.surfaces.size(); ++s) {
      if (surfaces[s] != known_.surfaces[s].name)
        throw std::invalid_argument(root + ".surfaces[" + std::to_string(s) + "]: '" +
                                    surfaces[s].dump() + "', the layout has '" +
                                    known_.surfaces[s].name + "'");
      if (cells[s] != nlohmann::json({nx_[s], ny_[s]}))
        throw std::invalid_argument(root + ".cells[" + std::to_string(s) + "]: " + cells[s].dump() +
                                    ", this config cuts '" + known_.surfaces[s].name + "' into [" +
                                    std::to_string(nx_[s]) + "," + std::to_string(ny_[s]) + "]");
    }
    std::vector<MemoryEntry> entries;
    const auto& es = Field(j, "entries", root);
    if (!es.is_array()) throw std::invalid_argument(root + ".entries: not a list");
    double t_prev = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < es.size(); ++i) {
      const std::string p = root + ".entries[" + std::to_string(i) + "]";
      const auto& je = es[i];
      MemoryEntry e;
      const int kind = Field(je, "kind", p).get<int>();
      if (kind != 1 && kind != 2) throw std::invalid_argument(p + ".kind: " + std::to_string(kind));
      e.kind = static_cast<MemoryEntry::Kind>(kind);
      e.time_s = Field(je, "time_s", p).get<double>();
      if (!std::isfinite(e.time_s) || e.time_s < t_prev)
        throw std::invalid_argument(p + ".time_s: not finite or earlier than the entry before");
      t_prev = e.time_s;
      e.episode = Field(je, "episode", p).get<std::string>();
      e.surface = Field(je, "surface", p).get<int>();
      if (e.surface < 0 || e.surface >= static_cast<int>(known_.surfaces.size()))
        throw std::invalid_argument(p + ".surface: " + std::to_string(e.surface) + " out of range");
      const auto& cov = Field(je, "coverage", p);
      if (!cov.is_binary()) throw std::invalid_argument(p + ".coverage: not a byte string");
      const auto& bytes = cov.get_binary();
      const size_t want =
          e.kind == MemoryEntry::Kind::kLook ? CellsOf(e.surface) * sizeof(double) : 0;
      if (bytes.size() != want)
        throw std::invalid_argument(p + ".coverage: " + std::to_string(bytes.size()) +
                                    " bytes, surface '" + known_.surfaces[e.surface].name +
                                    "' needs " + std::to_string(want));
      e.coverage.resize(bytes.size() / sizeof(double));
      if (!bytes.empty()) std::memcpy(e.coverage.data(), bytes.data(), bytes.size());
      for (double v : e.coverage)
        if (!(v >= 0.0 && v <= 1.0))
          throw std::invalid_argument(p + ".coverage: value outside [0,1]");
      const auto& seen = Field(je, "seen", p);
      if (!seen.is_array()) throw std::invalid_argument(p + ".seen: not a list");
      for (size_t k = 0; k < seen.size(); ++k) {
        const std::string q = p + ".seen[" + std::to_string(k) + "]";
        MemoryEntry::Seen s;
        s.cls = Field(seen[k], "class", q).get<std::string>();
        s.cell = Field(seen[k], "cell", q).get<int>();
        if (s.cell < first_cell_[e.surface] ||
            s.cell >= first_cell_[e.surface] + CellsOf(e.surface))
          throw std::invalid_argument(q + ".cell: " + std::to_string(s.cell) +
                                      " is not a cell of '" + known_.surfaces[e.surface].name +
                                      "'");
        const auto& pos = Field(seen[k], "position", q);
        if (!pos.is_array() || pos.size() != 3)
          throw std::invalid_argument(q + ".position: not [x, y, z]");
        s.position = {pos[0].get<double>(), pos[1].get<double>(), pos[2].get<double>()};
        if (!s.position.allFinite()) throw std::invalid_argument(q + ".position: not finite");
        if (seen[k].contains("size")) {  // optional: memories written before it had none
          const auto& size = seen[k]["size"];
          if (!size.is_array() || size.size() != 3)
            throw std::invalid_argument(q + ".size: not [x, y, z]");
          s.size = {size[0].get<double>(), size[1].get<double>(), size[2].get<double>()};
          if (!s.size.allFinite() || (s.size.array() < 0.0).any())
            throw std::invalid_argument(q + ".size: not finite and >= 0");
        }
        e.seen.push_back(std::move(s));
      }
      if (e.kind == MemoryEntry::Kind::kPlaced && e.seen.size() != 1)
        throw std::invalid_argument(p + ".seen: a placement names exactly one object");
      entries.push_back(std::move(e));
    }
    entries_ = std::move(entries);
    rate_posterior_.reset();
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(root + ": malformed (" + std::string(e.what()) + ")");
  }
}

}  // namespace coco::estimator
