#include "coco/llm/prior_data.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/housekeep/splits.h"
#include "coco/llm/prompts.h"

namespace coco::llm {

struct PriorData::Tables {
  std::map<std::string, double> room;  // room type -> mean room weight over the objects
  std::map<std::pair<std::string, std::string>, double> receptacle;  // (room, rec) -> mean w
  // What Examples() answers for an object: its human-preferred room type ("" = none) and its
  // human-preferred receptacle of each room type (room types with none left out).
  struct Answers {
    std::string room;
    std::map<std::string, std::string> receptacle;
  };
  std::map<std::string, Answers> answers;  // object -> its answers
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
  const housekeep::PlacementModel model =
      housekeep::PlacementModel::Load(csv_path, housekeep::ParseNormalisation(normalisation));
  const housekeep::ObjectSplits splits = housekeep::LoadSplits(splits_path);
  auto d = std::make_shared<PriorData>(model, splits.Get(split));
  d->provenance_ = {csv_path, splits_path, split, d->provenance_.normalisation, ""};
  return d;
}

PriorData::PriorData(const housekeep::PlacementModel& model, std::vector<std::string> objects)
    : objects_(std::move(objects)) {
  objects_.erase(std::remove_if(objects_.begin(), objects_.end(),
                                [&](const std::string& o) { return !model.Known(o); }),
                 objects_.end());
  if (objects_.empty())
    throw std::invalid_argument("PriorData: none of the objects is in the data");
  provenance_.normalisation = housekeep::ToString(model.normalisation());
  auto t = std::make_shared<Tables>();
  const double n = static_cast<double>(objects_.size());
  const std::vector<std::string> room_types = model.RoomTypes();
  for (const std::string& room : room_types) {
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
    t->room[room] = room_sum / n;
    for (const std::string& rec : model.ReceptaclesInFileOrder(room)) {
      double s = 0.0;
      for (const std::string& o : objects_) {
        const auto* e = model.Find(room, rec, o);
        s += e ? e->weight : 0.0;  // dropped entries weigh 0
      }
      t->receptacle[{room, rec}] = s / n;
    }
  }
  // The examples' answers: the first strict maximum, over the room types in sorted order (the
  // room prior) and over a room's receptacles in file order (the surface prior); weight 0 is
  // no answer.
  for (const std::string& o : objects_) {
    Tables::Answers& a = t->answers[o];
    const std::vector<double> p = model.RoomTypeDistribution(o, room_types);
    double best_w = 0.0;
    for (size_t i = 0; i < p.size(); ++i)
      if (p[i] > best_w) best_w = p[i], a.room = room_types[i];
    for (const std::string& room : room_types) {
      std::string best;
      best_w = 0.0;
      for (const std::string& rec : model.ReceptaclesInFileOrder(room)) {
        const auto* e = model.Find(room, rec, o);
        if (e && e->weight > best_w) best_w = e->weight, best = rec;
      }
      if (!best.empty()) a.receptacle[room] = best;
    }
  }
  tables_ = t;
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
    const auto it = tables().room.find(DataName(o));
    v.push_back(it == tables().room.end() ? -1.0 : it->second);
  }
  return FillAndNormalise(v);
}

std::vector<double> PriorData::SurfaceBaseRate(const std::vector<std::string>& options) const {
  std::vector<double> v;
  for (const auto& o : options) {
    std::string surface, room;
    double x = -1.0;
    if (SplitSurfaceOption(o, &surface, &room)) {
      const auto it = tables().receptacle.find({DataName(room), DataName(surface)});
      if (it != tables().receptacle.end()) x = it->second;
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
  for (const std::string& o : order) {
    if (static_cast<int>(out.size()) >= k) break;
    if (o == exclude || o == DataName(exclude)) continue;
    const Tables::Answers& a = tables().answers.at(o);
    std::string best;
    if (room.empty()) {  // room prior: the object's human-preferred room type
      best = a.room;
    } else {  // surface prior in `room`: the object's human-preferred receptacle there
      const auto it = a.receptacle.find(room_type);
      if (it != a.receptacle.end()) best = it->second;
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
    logp[i] =
        alpha * std::log(std::max(model[i], 1e-12)) + beta * std::log(std::max(base[i], 1e-12));
    mx = std::max(mx, logp[i]);
  }
  double total = 0.0;
  std::vector<double> p(model.size());
  for (size_t i = 0; i < p.size(); ++i) total += p[i] = std::exp(logp[i] - mx);
  for (double& x : p) x /= total;
  return p;
}

// --- The derived file (docs/llm.md "The derived prior data (deployments)") ---

namespace {

// A double as text that strtod reads back bit for bit.
std::string PriorDataNumber(double v) {
  char b[40];
  std::snprintf(b, sizeof(b), "%.17g", v);
  return b;
}

// A YAML scalar for a name or a path: plain when it is a simple identifier YAML reads as that
// string, double-quoted (escaped) otherwise.
std::string PriorDataScalar(const std::string& s) {
  static const char* const kReserved[] = {"null", "true", "false", "yes", "no",
                                          "on",   "off",  "y",     "n"};
  bool plain = !s.empty() && std::isalpha(static_cast<unsigned char>(s[0]));
  for (char ch : s) plain = plain && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  for (const char* r : kReserved) plain = plain && lower != r;
  if (plain) return s;
  std::string q = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') {
      q += '\\';
      q += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char b[8];
      std::snprintf(b, sizeof(b), "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(ch)));
      q += b;
    } else {
      q += ch;
    }
  }
  return q + "\"";
}

}  // namespace

std::string PriorData::ToYaml(const PriorDataProvenance& provenance) const {
  PriorDataProvenance p = provenance;
  if (p.normalisation.empty()) p.normalisation = provenance_.normalisation;
  if (p.normalisation != provenance_.normalisation)
    throw std::invalid_argument("PriorData::ToYaml: provenance.normalisation '" + p.normalisation +
                                "' differs from the data's '" + provenance_.normalisation + "'");
  const Tables& t = tables();
  std::ostringstream o;
  o << "# Derived prior data (docs/llm.md, \"The derived prior data (deployments)\"): all that\n"
       "# coco::llm::PriorData takes from the Housekeep annotations of one split (the base rates\n"
       "# and the few-shot examples' answers), so a deployment ships this file instead of them\n"
       "# (llm.prior_data_file). Written by coco_prior_data; derive it again, do not edit it.\n"
    << "format_version: " << kFormatVersion << "\n"
    << "provenance:\n"
    << "  csv: " << PriorDataScalar(p.csv) << "\n"
    << "  splits: " << PriorDataScalar(p.splits) << "\n"
    << "  split: " << PriorDataScalar(p.split) << "\n"
    << "  normalisation: " << PriorDataScalar(p.normalisation) << "\n"
    << "  command: " << PriorDataScalar(p.command) << "\n"
    << "# The split's objects the data know, in this order (the examples are drawn by shuffling "
       "it).\n"
    << "objects:\n";
  for (const std::string& obj : objects_) o << "  - " << PriorDataScalar(obj) << "\n";
  o << "# Room type -> mean over the objects of the room's mean weight over its kept receptacles.\n"
       "room_rates:\n";
  for (const auto& [room, v] : t.room)
    o << "  " << PriorDataScalar(room) << ": " << PriorDataNumber(v) << "\n";
  o << "# Room type -> receptacle type -> mean over the objects of the placement weight.\n"
       "receptacle_rates:\n";
  std::string last_room;
  bool first = true;
  for (const auto& [key, v] : t.receptacle) {
    if (first || key.first != last_room) o << "  " << PriorDataScalar(key.first) << ":\n";
    first = false;
    last_room = key.first;
    o << "    " << PriorDataScalar(key.second) << ": " << PriorDataNumber(v) << "\n";
  }
  o << "# Object -> its human-preferred room type (\"\" = none) and, per room type, its\n"
       "# human-preferred receptacle there (room types without one left out): the examples' "
       "answers.\n"
       "examples:\n";
  for (const auto& [obj, a] : t.answers) {
    o << "  " << PriorDataScalar(obj) << ":\n    room: " << PriorDataScalar(a.room)
      << "\n    receptacles: {";
    bool sep = false;
    for (const auto& [room, rec] : a.receptacle) {
      o << (sep ? ", " : "") << PriorDataScalar(room) << ": " << PriorDataScalar(rec);
      sep = true;
    }
    o << "}\n";
  }
  return o.str();
}

void PriorData::Save(const std::string& path, const PriorDataProvenance& provenance) const {
  core::WriteFileAtomic(path, ToYaml(provenance));
}

std::shared_ptr<const PriorData> PriorData::LoadDerived(const std::string& path,
                                                        const std::string& expected_split,
                                                        const std::string& expected_normalisation) {
  std::string text;
  if (!core::ReadFile(path, &text))
    throw core::ConfigError(path + ": cannot read the derived prior data file");
  return ParseDerived(text, path, expected_split, expected_normalisation);
}

std::shared_ptr<const PriorData> PriorData::ParseDerived(
    const std::string& yaml_text, const std::string& source, const std::string& expected_split,
    const std::string& expected_normalisation) {
  using core::Presence;
  const auto kRequired = Presence::kRequired;
  core::ConfigReader r = core::ConfigReader::FromString(yaml_text, source);
  int version = 0;
  r.Get("format_version", &version, core::Range::Between(0, 1e9), kRequired);
  if (version != kFormatVersion)
    r.Fail("format_version", "this build reads version " + std::to_string(kFormatVersion) +
                                 ", the file is version " + std::to_string(version) +
                                 ": derive it again with coco_prior_data");
  std::shared_ptr<PriorData> d(new PriorData());
  PriorDataProvenance& p = d->provenance_;
  {
    core::ConfigReader s = r.Section("provenance");
    s.Get("csv", &p.csv, kRequired);
    s.Get("splits", &p.splits, kRequired);
    s.GetChoice("split", &p.split, {"train", "val", "test", "all"}, kRequired);
    s.GetChoice("normalisation", &p.normalisation, {"absolute", "room_minmax", "positive", "share"},
                kRequired);
    s.Get("command", &p.command, kRequired);
    s.Finish();
    if (!expected_split.empty() && p.split != expected_split)
      s.Fail("split", "the file was derived from split '" + p.split +
                          "', but llm.prior_data_split "
                          "is '" +
                          expected_split + "': derive it again (coco_prior_data)");
    if (!expected_normalisation.empty() && p.normalisation != expected_normalisation)
      s.Fail("normalisation", "the file was derived with normalisation '" + p.normalisation +
                                  "', but llm.prior_data_normalisation is '" +
                                  expected_normalisation + "': derive it again (coco_prior_data)");
  }
  r.Get("objects", &d->objects_, kRequired);
  if (d->objects_.empty()) r.Fail("objects", "empty: the data hold no object");
  auto t = std::make_shared<Tables>();
  {
    core::ConfigReader s = r.Section("room_rates");
    for (const std::string& room : s.Keys())
      s.Get(room, &t->room[room], core::Range::Unit(), kRequired);
    if (t->room.empty()) r.Fail("room_rates", "empty: the data hold no room type");
  }
  {
    core::ConfigReader s = r.Section("receptacle_rates");
    for (const std::string& room : s.Keys()) {
      if (!t->room.count(room)) s.Fail(room, "not a room type of room_rates");
      core::ConfigReader rs = s.Section(room);
      for (const std::string& rec : rs.Keys())
        rs.Get(rec, &t->receptacle[{room, rec}], core::Range::Unit(), kRequired);
    }
  }
  {
    core::ConfigReader s = r.Section("examples");
    for (const std::string& obj : d->objects_) {
      core::ConfigReader e = s.Section(obj);
      Tables::Answers& a = t->answers[obj];
      e.Get("room", &a.room, kRequired);
      if (!a.room.empty() && !t->room.count(a.room))
        e.Fail("room", "not a room type of room_rates");
      core::ConfigReader rs = e.Section("receptacles");
      for (const std::string& room : rs.Keys()) {
        std::string& rec = a.receptacle[room];
        rs.Get(room, &rec, kRequired);
        if (!t->receptacle.count({room, rec}))
          rs.Fail(room, "'" + rec + "' in '" + room + "' is not a pair of receptacle_rates");
      }
      rs.Finish();
      e.Finish();
    }
    s.Finish();  // an object that is not in `objects`
  }
  r.Finish();
  d->tables_ = t;
  return d;
}

std::shared_ptr<const PriorData> LoadPriorData(const LlmConfig& cfg) {
  if (cfg.prior_data_file.empty())
    return PriorData::Load(cfg.prior_data_csv, cfg.prior_data_splits, cfg.prior_data_split,
                           cfg.prior_data_normalisation);
  std::string text;
  if (!core::ReadFile(cfg.prior_data_file, &text))
    throw core::ConfigError("llm.prior_data_file: cannot read '" + cfg.prior_data_file + "'");
  return PriorData::ParseDerived(text, cfg.prior_data_file, cfg.prior_data_split,
                                 cfg.prior_data_normalisation);
}

}  // namespace coco::llm
