#include "coco/housekeep/placement_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "coco/core/util.h"

namespace coco::housekeep {

Normalisation ParseNormalisation(const std::string& s) {
  if (s == "absolute") return Normalisation::kAbsolute;
  if (s == "room_minmax") return Normalisation::kRoomMinMax;
  if (s == "positive") return Normalisation::kPositive;
  if (s == "share") return Normalisation::kShare;
  throw std::invalid_argument("normalisation '" + s +
                              "': expected absolute, room_minmax, positive or share");
}

const char* ToString(Normalisation n) {
  switch (n) {
    case Normalisation::kAbsolute:
      return "absolute";
    case Normalisation::kRoomMinMax:
      return "room_minmax";
    case Normalisation::kPositive:
      return "positive";
    case Normalisation::kShare:
      return "share";
  }
  return "?";
}

IncorrectOrder ParseIncorrectOrder(const std::string& s) {
  if (s == "least_likely") return IncorrectOrder::kRank1LeastLikely;
  if (s == "most_likely") return IncorrectOrder::kRank1MostLikely;
  throw std::invalid_argument("incorrect_rank1 '" + s + "': expected least_likely or most_likely");
}

double AnnotatorScore(int label, int n, IncorrectOrder order, int incorrect_list_length) {
  if (label > 0) return n - (label - 1);
  if (label == 0) return 0.0;
  const int k = -label;
  if (order == IncorrectOrder::kRank1LeastLikely) return -n + (k - 1);
  return -n + (incorrect_list_length - k);
}

namespace {

struct Row {
  std::string object, room, receptacle;
  std::vector<int> labels;
  int line = 0;
};

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else if (c != '\r') {
      cur.push_back(c);
    }
  }
  out.push_back(cur);
  return out;
}

}  // namespace

PlacementModel PlacementModel::Load(const std::string& path, Normalisation norm,
                                    IncorrectOrder order) {
  std::string text;
  if (!core::ReadFile(path, &text))
    throw std::runtime_error(path +
                             ": cannot read the Housekeep rankings CSV (set "
                             "generator.housekeep_csv or pass --housekeep)");
  return Parse(text, path, norm, order);
}

PlacementModel PlacementModel::Parse(const std::string& text, const std::string& source,
                                     Normalisation norm, IncorrectOrder order) {
  std::istringstream in(text);
  std::string line;
  // Line 1: object,room,receptacle,<one column per annotator> (a0..a9 in the public data).
  if (!std::getline(in, line))
    throw std::runtime_error(source +
                             ": empty file (expected header "
                             "object,room,receptacle,a0,...)");
  const std::vector<std::string> header = SplitCsv(line);
  if (header.size() < 4 || header[0] != "object" || header[1] != "room" ||
      header[2] != "receptacle")
    throw std::runtime_error(source +
                             ":1: expected header object,room,receptacle,a0,... "
                             "(one column per annotator), got '" +
                             line + "'");
  const int annotators = static_cast<int>(header.size()) - 3;

  int line_no = 1;
  std::vector<Row> rows;
  std::map<std::tuple<std::string, std::string, std::string>, int> first_line;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line == "\r") continue;
    const auto f = SplitCsv(line);
    if (f.size() != header.size())
      throw std::runtime_error(source + ":" + std::to_string(line_no) + ": expected " +
                               std::to_string(header.size()) + " fields, got " +
                               std::to_string(f.size()));
    Row r;
    r.object = f[0];
    r.room = f[1];
    r.receptacle = f[2];
    r.line = line_no;
    r.labels.resize(static_cast<size_t>(annotators));
    for (int a = 0; a < annotators; ++a) {
      const std::string& v = f[3 + a];
      try {
        size_t used = 0;
        r.labels[a] = std::stoi(v, &used);
        if (used != v.size()) throw std::invalid_argument("trailing");
      } catch (const std::exception&) {
        throw std::runtime_error(source + ":" + std::to_string(line_no) + ": annotator " +
                                 header[3 + a] + ": expected an integer rank, got '" + v + "'");
      }
    }
    const auto [it, inserted] =
        first_line.emplace(std::make_tuple(r.object, r.room, r.receptacle), line_no);
    if (!inserted)
      throw std::runtime_error(source + ":" + std::to_string(line_no) + ": duplicate row for (" +
                               r.object + ", " + r.room + ", " + r.receptacle +
                               "), first at line " + std::to_string(it->second));
    rows.push_back(std::move(r));
  }
  if (rows.empty()) throw std::runtime_error(source + ": no data rows");

  PlacementModel m;
  m.norm_ = norm;
  m.annotators_ = annotators;
  for (const auto& r : rows) {
    auto& order_of_room = m.file_order_[r.room];
    if (std::find(order_of_room.begin(), order_of_room.end(), r.receptacle) == order_of_room.end())
      order_of_room.push_back(r.receptacle);
  }

  // Group the rows of one (object, room): N and each annotator's incorrect-list length.
  std::map<std::pair<std::string, std::string>, std::vector<const Row*>> groups;
  for (const auto& r : rows) groups[{r.object, r.room}].push_back(&r);

  for (const auto& [key, group] : groups) {
    const int n = static_cast<int>(group.size());
    std::vector<int> incorrect_len(static_cast<size_t>(annotators), 0);
    for (const Row* r : group)
      for (int a = 0; a < annotators; ++a)
        if (r->labels[a] < 0) ++incorrect_len[a];
    for (const Row* r : group) {
      PlacementEntry e;
      e.n = n;
      for (int a = 0; a < annotators; ++a) {
        int label = r->labels[a];
        // One cell of the public data (clock, dining_room, carpet, a5 = -8 with N = 7) ranks
        // beyond the room's receptacle count; clamp so every score stays in [-N, N].
        if (label > n || -label > n) {
          label = label > 0 ? n : -n;
          ++m.clamped_;
        }
        if (label == 0) ++e.implausible;
        if (label > 0) ++e.correct;
        e.score += AnnotatorScore(label, n, order, incorrect_len[a]);
      }
      e.dropped = 2 * e.implausible > annotators;
      m.data_[r->room][r->receptacle][r->object] = e;
    }
    m.objects_[key.first] = 1;
  }

  // Normalise.
  for (auto& [room, recs] : m.data_) {
    std::map<std::string, std::pair<double, double>> range;  // object -> (min, max) kept S
    if (norm == Normalisation::kRoomMinMax) {
      for (auto& [rec, objs] : recs)
        for (auto& [obj, e] : objs) {
          if (e.dropped) continue;
          auto it = range.find(obj);
          if (it == range.end())
            range[obj] = {e.score, e.score};
          else
            it->second = {std::min(it->second.first, e.score),
                          std::max(it->second.second, e.score)};
        }
    }
    for (auto& [rec, objs] : recs)
      for (auto& [obj, e] : objs) {
        const double an = annotators * static_cast<double>(e.n);  // A N
        if (e.dropped) {
          e.weight = 0.0;
        } else if (norm == Normalisation::kAbsolute) {
          e.weight = (e.score + an) / (2.0 * an);
        } else if (norm == Normalisation::kPositive) {
          e.weight = std::max(e.score, 0.0) / an;
        } else if (norm == Normalisation::kShare) {
          e.weight = static_cast<double>(e.correct) / annotators;
        } else {
          const auto [lo, hi] = range.at(obj);
          e.weight = hi > lo ? (e.score - lo) / (hi - lo) : 1.0;
        }
      }
  }
  for (const auto& [room, recs] : m.data_)
    for (const auto& [rec, objs] : recs) {
      double t = 0.0;
      for (const auto& [obj, e] : objs) t += e.weight;
      m.receptacle_total_[{room, rec}] = t;
    }
  return m;
}

const PlacementEntry* PlacementModel::Find(const std::string& room, const std::string& rec,
                                           const std::string& object) const {
  auto r = data_.find(room);
  if (r == data_.end()) return nullptr;
  auto s = r->second.find(rec);
  if (s == r->second.end()) return nullptr;
  auto o = s->second.find(object);
  if (o == s->second.end()) return nullptr;
  return &o->second;
}

bool PlacementModel::Known(const std::string& object) const { return objects_.count(object) > 0; }

double PlacementModel::Weight(const std::string& room, const std::string& rec,
                              const std::string& object) const {
  const PlacementEntry* e = Find(room, rec, object);
  return e == nullptr ? kUnknownWeight : e->weight;
}

double PlacementModel::PSurfaceGivenRoom(const std::string& room, const std::string& rec,
                                         const std::string& object) const {
  auto r = data_.find(room);
  if (r == data_.end()) return 0.0;
  double total = 0.0;
  for (const auto& [name, objs] : r->second) {
    auto o = objs.find(object);
    if (o == objs.end()) continue;
    total += o->second.weight;
  }
  const PlacementEntry* e = Find(room, rec, object);
  if (e == nullptr || e->dropped) return 0.0;
  if (total <= 0.0) {
    int kept = 0;
    for (const auto& [name, objs] : r->second) {
      auto o = objs.find(object);
      if (o != objs.end() && !o->second.dropped) ++kept;
    }
    return kept > 0 ? 1.0 / kept : 0.0;
  }
  return e->weight / total;
}

std::vector<double> PlacementModel::PlacementDistribution(const core::Household& h,
                                                          const std::string& object) const {
  std::vector<double> p(h.surfaces.size(), 0.0);
  double total = 0.0;
  for (size_t s = 0; s < h.surfaces.size(); ++s) {
    const int room = h.RoomOfSurface(static_cast<int>(s));
    p[s] = Weight(h.rooms.at(room).type, h.surfaces[s].type, object);
    total += p[s];
  }
  if (total > 0.0)
    for (double& v : p) v /= total;
  return p;
}

std::vector<double> PlacementModel::RoomDistribution(const core::Household& h,
                                                     const std::string& object) const {
  const std::vector<double> ps = PlacementDistribution(h, object);
  std::vector<double> pr(h.rooms.size(), 0.0);
  for (size_t s = 0; s < ps.size(); ++s) pr[h.RoomOfSurface(static_cast<int>(s))] += ps[s];
  return pr;
}

std::vector<double> PlacementModel::SurfaceGivenRoomDistribution(const core::Household& h,
                                                                 const std::string& object) const {
  const std::vector<double> ps = PlacementDistribution(h, object);
  const std::vector<double> pr = RoomDistribution(h, object);
  std::vector<double> out(ps.size(), 0.0);
  for (size_t s = 0; s < ps.size(); ++s) {
    const double room = pr[h.RoomOfSurface(static_cast<int>(s))];
    out[s] = room > 0.0 ? ps[s] / room : 0.0;
  }
  return out;
}

namespace {

const std::vector<std::string>& RequireRoom(
    const std::map<std::string, std::vector<std::string>>& file_order, const std::string& room) {
  auto it = file_order.find(room);
  if (it == file_order.end())
    throw std::out_of_range("Housekeep: unknown room type '" + room + "'");
  return it->second;
}

}  // namespace

std::vector<double> PlacementModel::RoomTypeDistribution(
    const std::string& object, const std::vector<std::string>& room_types) const {
  if (!Known(object)) throw std::out_of_range("Housekeep: unknown object '" + object + "'");
  std::vector<double> p(room_types.size(), 0.0);
  double sum = 0.0;
  for (size_t i = 0; i < room_types.size(); ++i) {
    double w = 0.0;
    int kept = 0;
    for (const std::string& rec : RequireRoom(file_order_, room_types[i])) {
      const PlacementEntry* e = Find(room_types[i], rec, object);
      if (e == nullptr || e->dropped) continue;
      w += e->weight;
      ++kept;
    }
    p[i] = kept ? w / kept : 0.0;
    sum += p[i];
  }
  for (double& v : p) v = sum > 0 ? v / sum : 1.0 / p.size();
  return p;
}

std::vector<double> PlacementModel::ReceptacleDistribution(const std::string& object,
                                                           const std::string& room_type) const {
  if (!Known(object)) throw std::out_of_range("Housekeep: unknown object '" + object + "'");
  const auto& recs = RequireRoom(file_order_, room_type);
  std::vector<double> p(recs.size(), 0.0);
  double sum = 0.0;
  for (size_t i = 0; i < recs.size(); ++i) {
    const PlacementEntry* e = Find(room_type, recs[i], object);
    sum += p[i] = e == nullptr ? 0.0 : e->weight;  // a dropped entry's weight is 0
  }
  for (double& v : p) v = sum > 0 ? v / sum : 1.0 / p.size();
  return p;
}

double PlacementModel::AnnotationSimilarity(const std::string& a, const std::string& b) const {
  if (!Known(a)) throw std::out_of_range("Housekeep: unknown object '" + a + "'");
  if (!Known(b)) throw std::out_of_range("Housekeep: unknown object '" + b + "'");
  if (a == b) return 1.0;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  int n = 0;
  for (const auto& [room, recs] : data_)
    for (const auto& [rec, objs] : recs) {
      const auto ia = objs.find(a), ib = objs.find(b);
      if (ia == objs.end() || ib == objs.end()) continue;
      const auto tot = receptacle_total_.find({room, rec});
      const double t = tot == receptacle_total_.end() || tot->second <= 0 ? 1.0 : tot->second;
      const double x = ia->second.weight / t, y = ib->second.weight / t;
      sa += x;
      sb += y;
      saa += x * x;
      sbb += y * y;
      sab += x * y;
      ++n;
    }
  if (n < 2) return 0.0;
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n, cov = sab - sa * sb / n;
  if (va <= 1e-15 || vb <= 1e-15) return 0.0;
  return std::clamp(cov / std::sqrt(va * vb), -1.0, 1.0);
}

std::vector<std::string> PlacementModel::RoomTypes() const {
  std::vector<std::string> out;
  for (const auto& [room, recs] : data_) out.push_back(room);
  return out;
}

std::vector<std::string> PlacementModel::Receptacles(const std::string& room) const {
  std::vector<std::string> out;
  auto r = data_.find(room);
  if (r == data_.end()) return out;
  for (const auto& [rec, objs] : r->second) out.push_back(rec);
  return out;
}

const std::vector<std::string>& PlacementModel::ReceptaclesInFileOrder(
    const std::string& room) const {
  static const std::vector<std::string> kNone;
  auto it = file_order_.find(room);
  return it == file_order_.end() ? kNone : it->second;
}

std::vector<std::string> PlacementModel::Objects() const {
  std::vector<std::string> out;
  for (const auto& [o, one] : objects_) out.push_back(o);
  return out;
}

}  // namespace coco::housekeep
