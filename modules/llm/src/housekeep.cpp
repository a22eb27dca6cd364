#include "coco/llm/housekeep.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace coco::llm {
namespace {

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream ss(line);
  while (std::getline(ss, cur, ',')) out.push_back(cur);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  for (auto& s : out)
    if (!s.empty() && s.back() == '\r') s.pop_back();
  return out;
}

}  // namespace

const char* ToString(HumanNorm n) { return n == HumanNorm::kRange ? "range" : "positive"; }

HousekeepData HousekeepData::Load(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read Housekeep file '" + path + "' (--housekeep)");
  HousekeepData d;
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty file");
  const auto header = SplitCsv(line);
  if (header.size() < 4 || header[0] != "object" || header[1] != "room" || header[2] != "receptacle")
    throw std::runtime_error(path + ":1: expected header object,room,receptacle,a0,...");
  d.annotators_ = static_cast<int>(header.size()) - 3;
  // Raw labels first: the score needs N, the receptacle count of the room's data point.
  struct Row {
    std::string object, room, receptacle;
    std::vector<int> labels;
  };
  std::vector<Row> rows;
  std::set<std::string> objects, rooms;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    auto f = SplitCsv(line);
    if (f.size() != header.size())
      throw std::runtime_error(path + ":" + std::to_string(lineno) + ": expected " +
                               std::to_string(header.size()) + " fields, got " +
                               std::to_string(f.size()));
    Row r{f[0], f[1], f[2], {}};
    for (size_t i = 3; i < f.size(); ++i) {
      try {
        size_t used = 0;
        r.labels.push_back(std::stoi(f[i], &used));
        if (used != f[i].size()) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(lineno) + ": column " +
                                 header[i] + ": not an integer: '" + f[i] + "'");
      }
    }
    objects.insert(r.object);
    rooms.insert(r.room);
    auto& recs = d.receptacles_[r.room];
    if (std::find(recs.begin(), recs.end(), r.receptacle) == recs.end())
      recs.push_back(r.receptacle);
    rows.push_back(std::move(r));
  }
  d.objects_.assign(objects.begin(), objects.end());
  d.rooms_.assign(rooms.begin(), rooms.end());
  for (const Row& r : rows) {
    const int n = static_cast<int>(d.receptacles_[r.room].size());
    HousekeepCell& c = d.cells_[r.object][r.room][r.receptacle];
    for (int v : r.labels) {
      if (v > 0) c.score += n - (v - 1);
      else if (v < 0) c.score -= n - (-v - 1);
      else ++c.implausible;
    }
  }
  return d;
}

const std::vector<std::string>& HousekeepData::receptacles(const std::string& room) const {
  auto it = receptacles_.find(room);
  if (it == receptacles_.end()) throw std::out_of_range("Housekeep: unknown room '" + room + "'");
  return it->second;
}

const HousekeepCell& HousekeepData::cell(const std::string& object, const std::string& room,
                                         const std::string& receptacle) const {
  auto o = cells_.find(object);
  if (o == cells_.end()) throw std::out_of_range("Housekeep: unknown object '" + object + "'");
  auto r = o->second.find(room);
  if (r == o->second.end()) throw std::out_of_range("Housekeep: unknown room '" + room + "'");
  auto c = r->second.find(receptacle);
  if (c == r->second.end())
    throw std::out_of_range("Housekeep: no receptacle '" + receptacle + "' in '" + room + "'");
  return c->second;
}

bool HousekeepData::Dropped(const std::string& object, const std::string& room,
                            const std::string& receptacle) const {
  return 2 * cell(object, room, receptacle).implausible > annotators_;
}

double HousekeepData::Weight(const std::string& object, const std::string& room,
                             const std::string& receptacle, HumanNorm norm) const {
  if (Dropped(object, room, receptacle)) return 0.0;
  const double s = cell(object, room, receptacle).score;
  const double an = double(annotators_) * double(receptacles(room).size());
  if (norm == HumanNorm::kRange) return (s + an) / (2 * an);
  return std::max(s, 0.0) / an;
}

std::vector<double> HousekeepData::RoomDistribution(const std::string& object,
                                                    const std::vector<std::string>& rooms,
                                                    HumanNorm norm) const {
  std::vector<double> p(rooms.size(), 0.0);
  double sum = 0;
  for (size_t i = 0; i < rooms.size(); ++i) {
    double w = 0;
    int kept = 0;
    for (const std::string& rec : receptacles(rooms[i])) {
      if (Dropped(object, rooms[i], rec)) continue;
      w += Weight(object, rooms[i], rec, norm);
      ++kept;
    }
    p[i] = kept ? w / kept : 0.0;
    sum += p[i];
  }
  for (double& v : p) v = sum > 0 ? v / sum : 1.0 / p.size();
  return p;
}

std::vector<double> HousekeepData::SurfaceDistribution(const std::string& object,
                                                       const std::string& room,
                                                       HumanNorm norm) const {
  const auto& recs = receptacles(room);
  std::vector<double> p(recs.size(), 0.0);
  double sum = 0;
  for (size_t i = 0; i < recs.size(); ++i) sum += p[i] = Weight(object, room, recs[i], norm);
  for (double& v : p) v = sum > 0 ? v / sum : 1.0 / p.size();
  return p;
}

double Top1Agreement(const std::vector<double>& h, const std::vector<double>& p) {
  if (h.empty() || h.size() != p.size()) return 0;
  const size_t ip = std::max_element(p.begin(), p.end()) - p.begin();
  const double hmax = *std::max_element(h.begin(), h.end());
  return h[ip] >= hmax - 1e-12 ? 1.0 : 0.0;
}

double ExpectedLogLikelihood(const std::vector<double>& h, const std::vector<double>& p) {
  double s = 0;
  for (size_t i = 0; i < h.size() && i < p.size(); ++i)
    if (h[i] > 0) s += h[i] * std::log(p[i]);
  return s;
}

double KlDivergence(const std::vector<double>& h, const std::vector<double>& p) {
  double s = 0;
  for (size_t i = 0; i < h.size() && i < p.size(); ++i)
    if (h[i] > 0) s += h[i] * std::log(h[i] / p[i]);
  return s;
}

}  // namespace coco::llm
