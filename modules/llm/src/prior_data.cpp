#include "coco/llm/prior_data.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include "coco/core/util.h"
#include "coco/housekeep/splits.h"
#include "coco/llm/prompts.h"

namespace coco::llm {

struct PriorData::Rates {
  std::map<std::string, double> room;  // room type -> mean room weight over the objects
  std::map<std::pair<std::string, std::string>, double> receptacle;  // (room, rec) -> mean w
};

std::string DataName(const std::string& humanised) {
  std::string s = humanised;
  std::replace(s.begin(), s.end(), ' ', '_');
  return s;
}

std::shared_ptr<const PriorData> PriorData::Load(const std::string& csv_path,
                                                 const std::string& splits_path,
                                                 const std::string& split,
                                                 const std::string& normalisation) {
  auto model = std::make_shared<const housekeep::PlacementModel>(housekeep::PlacementModel::Load(
      csv_path, housekeep::ParseNormalisation(normalisation)));
  const housekeep::ObjectSplits splits = housekeep::LoadSplits(splits_path);
  auto d = std::make_shared<PriorData>(*model, splits.Get(split));
  d->owned_ = model;  // keep the model alive with the data
  return d;
}

PriorData::PriorData(const housekeep::PlacementModel& model, std::vector<std::string> objects)
    : objects_(std::move(objects)), model_(&model) {
  objects_.erase(std::remove_if(objects_.begin(), objects_.end(),
                                [&](const std::string& o) { return !model.Known(o); }),
                 objects_.end());
  if (objects_.empty()) throw std::invalid_argument("PriorData: none of the objects is in the data");
  auto r = std::make_shared<Rates>();
  const double n = static_cast<double>(objects_.size());
  for (const std::string& room : model.RoomTypes()) {
    double room_sum = 0.0;
    for (const std::string& o : objects_) {
      double w = 0.0;
      int kept = 0;
      for (const std::string& rec : model.ReceptaclesInFileOrder(room)) {
        const auto* e = model.Find(room, rec, o);
        if (!e || e->dropped) continue;
        w += e->weight;
        ++kept;
      }
      room_sum += kept ? w / kept : 0.0;
    }
    r->room[room] = room_sum / n;
    for (const std::string& rec : model.ReceptaclesInFileOrder(room)) {
      double s = 0.0;
      for (const std::string& o : objects_) {
        const auto* e = model.Find(room, rec, o);
        s += e ? e->weight : 0.0;  // dropped entries weigh 0
      }
      r->receptacle[{room, rec}] = s / n;
    }
  }
  rates_ = r;
}

namespace {

// Known values as given; unknown ones (< 0) the mean of the known; normalised (uniform if all
// are unknown or zero).
std::vector<double> FillAndNormalise(std::vector<double> v) {
  double sum = 0.0;
  int known = 0;
  for (double x : v)
    if (x >= 0.0) {
      sum += x;
      ++known;
    }
  const double mean = known ? sum / known : 1.0;
  double total = 0.0;
  for (double& x : v) total += (x = x >= 0.0 ? x : mean);
  if (!(total > 0.0)) return std::vector<double>(v.size(), 1.0 / static_cast<double>(v.size()));
  for (double& x : v) x /= total;
  return v;
}

}  // namespace

std::vector<double> PriorData::RoomBaseRate(const std::vector<std::string>& options) const {
  std::vector<double> v;
  for (const auto& o : options) {
    const auto it = rates().room.find(DataName(o));
    v.push_back(it == rates().room.end() ? -1.0 : it->second);
  }
  return FillAndNormalise(v);
}

std::vector<double> PriorData::SurfaceBaseRate(const std::vector<std::string>& options) const {
  std::vector<double> v;
  for (const auto& o : options) {
    std::string surface, room;
    double x = -1.0;
    if (SplitSurfaceOption(o, &surface, &room)) {
      const auto it = rates().receptacle.find({DataName(room), DataName(surface)});
      if (it != rates().receptacle.end()) x = it->second;
    }
    v.push_back(x);
  }
  return FillAndNormalise(v);
}

std::vector<PriorData::Example> PriorData::Examples(const std::string& room, int k, uint64_t seed,
                                                    const std::string& exclude) const {
  std::vector<Example> out;
  if (k <= 0) return out;
  std::vector<std::string> order = objects_;
  core::Rng rng(core::DeriveSeed(seed, "prior-examples/" + room));
  std::shuffle(order.begin(), order.end(), rng);
  const std::string room_type = DataName(room);
  const std::vector<std::string> room_types = model_->RoomTypes();
  for (const std::string& o : order) {
    if (static_cast<int>(out.size()) >= k) break;
    if (o == exclude || o == DataName(exclude)) continue;
    std::string best;
    double best_w = 0.0;
    if (room.empty()) {  // room prior: the object's human-preferred room type
      const std::vector<double> p = model_->RoomTypeDistribution(o, room_types);
      for (size_t i = 0; i < p.size(); ++i)
        if (p[i] > best_w) best_w = p[i], best = room_types[i];
    } else {  // surface prior in `room`: the object's human-preferred receptacle there
      for (const std::string& rec : model_->ReceptaclesInFileOrder(room_type)) {
        const auto* e = model_->Find(room_type, rec, o);
        if (e && e->weight > best_w) best_w = e->weight, best = rec;
      }
    }
    if (!best.empty()) out.push_back({o, Humanize(best)});
  }
  return out;
}

std::vector<double> ProductPrior(const std::vector<double>& model, const std::vector<double>& base,
                                 double alpha, double beta) {
  if (model.size() != base.size())
    throw std::invalid_argument("ProductPrior: model and base rate differ in size");
  std::vector<double> logp(model.size());
  double mx = -INFINITY;
  for (size_t i = 0; i < model.size(); ++i) {
    logp[i] = alpha * std::log(std::max(model[i], 1e-12)) + beta * std::log(std::max(base[i], 1e-12));
    mx = std::max(mx, logp[i]);
  }
  double total = 0.0;
  std::vector<double> p(model.size());
  for (size_t i = 0; i < p.size(); ++i) total += p[i] = std::exp(logp[i] - mx);
  for (double& x : p) x /= total;
  return p;
}

}  // namespace coco::llm
