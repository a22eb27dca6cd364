#include "coco/estimator/semantic_inputs.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace coco::estimator {

std::optional<double> SemanticInputs::Similarity(const std::string& task,
                                                 const std::string& cls) const {
  auto it = similarity.find({task, cls});
  if (it != similarity.end()) return it->second;
  it = similarity.find({cls, task});
  if (it != similarity.end()) return it->second;
  return std::nullopt;
}

bool SemanticInputs::Spread(const std::string& cls, double threshold) const {
  auto it = toggle.find(cls);
  return it != toggle.end() && it->second > threshold;
}

std::string DisplayName(const std::string& name) {
  std::string s = name;
  std::replace(s.begin(), s.end(), '_', ' ');
  return s;
}

std::string RoomOption(const core::Room& room) { return DisplayName(room.name); }

std::string SurfaceOption(const core::Household& h, int s) {
  const auto& surf = h.surfaces.at(s);
  // What the surface is (its type: "coffee table"), not its unique name
  // ("living_room_coffee_table" in generated households, whose first word would be the room
  // for every option of that room); the name if another surface of the room shares the type.
  std::string what = surf.type.empty() ? surf.name : surf.type;
  for (size_t k = 0; k < h.surfaces.size(); ++k)
    if (static_cast<int>(k) != s && h.surfaces[k].room == surf.room &&
        (h.surfaces[k].type.empty() ? h.surfaces[k].name : h.surfaces[k].type) == what)
      what = surf.name;
  return DisplayName(what) + " in " + DisplayName(surf.room);
}

std::vector<LlmQuery> RequiredQueries(const core::Household& known,
                                      const std::vector<std::string>& task_objects,
                                      const MethodSpec& m,
                                      const std::vector<std::string>& extra_classes) {
  std::vector<LlmQuery> out;
  if (m.prior == PriorSource::kLlm) {
    std::vector<std::string> rooms, surfaces;
    for (const auto& r : known.rooms) rooms.push_back(RoomOption(r));
    for (int s = 0; s < static_cast<int>(known.surfaces.size()); ++s)
      surfaces.push_back(SurfaceOption(known, s));
    for (const auto& k : task_objects) {
      out.push_back({QueryKind::kPriorRoom, k, "", rooms, ""});
      out.push_back({QueryKind::kPriorSurface, k, "", surfaces, ""});
    }
  }
  if (m.colocation) {
    std::vector<std::string> classes;
    std::set<std::string> seen;
    for (const auto* list : {&known.object_classes, &extra_classes})
      for (const auto& c : *list)
        if (seen.insert(c).second) classes.push_back(c);
    for (const auto& c : classes) {
      bool is_task = std::find(task_objects.begin(), task_objects.end(), c) != task_objects.end();
      for (const auto& k : task_objects)
        if (c != k) out.push_back({QueryKind::kSimilarity, k, c, {}, ""});
      if (!is_task || task_objects.size() > 1) out.push_back({QueryKind::kToggle, c, "", {}, ""});
    }
  }
  return out;
}

bool Answered(const SemanticInputs& in, const LlmQuery& q) {
  switch (q.kind) {
    case QueryKind::kPriorRoom:
      return in.room_prior.count(q.object) > 0;
    case QueryKind::kPriorSurface:
      return in.surface_prior.count(q.object) > 0;
    case QueryKind::kSimilarity:
      return in.Similarity(q.object, q.other_object).has_value();
    case QueryKind::kToggle:
      return in.toggle.count(q.object) > 0;
    case QueryKind::kLgbu:
      return false;
    case QueryKind::kEmbedding:
      return false;  // never asked by the estimator
  }
  return false;
}

std::vector<LlmQuery> Missing(const std::vector<LlmQuery>& required, const SemanticInputs& in) {
  std::vector<LlmQuery> out;
  for (const auto& q : required)
    if (!Answered(in, q)) out.push_back(q);
  return out;
}

namespace {
std::vector<double> Align(const LlmQuery& q, const LlmAnswer& a) {
  const std::string what = std::string(ToString(q.kind)) + " answer for '" + q.object + "'";
  if (a.options.empty()) {
    if (a.distribution.size() != q.options.size())
      throw std::invalid_argument(what + ": " + std::to_string(a.distribution.size()) +
                                  " probabilities for " + std::to_string(q.options.size()) +
                                  " options");
    for (double p : a.distribution)
      if (!std::isfinite(p) || p < 0.0) throw std::invalid_argument(what + ": bad probability");
    return a.distribution;
  }
  if (a.options.size() != a.distribution.size())
    throw std::invalid_argument(what + ": options and distribution differ in size");
  std::vector<double> out(q.options.size(), 0.0);
  std::vector<bool> got(q.options.size(), false);
  for (size_t i = 0; i < a.options.size(); ++i) {
    auto it = std::find(q.options.begin(), q.options.end(), a.options[i]);
    if (it == q.options.end())
      throw std::invalid_argument(what + ": unknown option '" + a.options[i] + "'");
    const double p = a.distribution[i];
    if (!std::isfinite(p) || p < 0.0) throw std::invalid_argument(what + ": bad probability");
    const size_t j = static_cast<size_t>(it - q.options.begin());
    out[j] = p;
    got[j] = true;
  }
  for (size_t j = 0; j < got.size(); ++j)
    if (!got[j]) throw std::invalid_argument(what + ": option '" + q.options[j] + "' missing");
  return out;
}
}  // namespace

void StoreAnswer(const LlmQuery& q, const LlmAnswer& a, SemanticInputs* in) {
  switch (q.kind) {
    case QueryKind::kPriorRoom:
      in->room_prior[q.object] = Align(q, a);
      return;
    case QueryKind::kPriorSurface:
      in->surface_prior[q.object] = Align(q, a);
      return;
    case QueryKind::kSimilarity:
      if (!std::isfinite(a.value) || a.value < -1.0 - 1e-9 || a.value > 1.0 + 1e-9)
        throw std::invalid_argument("SIMILARITY answer for '" + q.object + "', '" + q.other_object +
                                    "': value outside [-1,1]");
      in->similarity[{q.object, q.other_object}] = std::clamp(a.value, -1.0, 1.0);
      return;
    case QueryKind::kToggle:
      if (!std::isfinite(a.value) || a.value < 0.0 || a.value > 1.0)
        throw std::invalid_argument("TOGGLE answer for '" + q.object + "': value outside [0,1]");
      in->toggle[q.object] = a.value;
      return;
    case QueryKind::kLgbu:
      throw std::invalid_argument("LGBU answers go to Estimator::ApplyLgbu, not StoreAnswer");
    case QueryKind::kEmbedding:
      throw std::invalid_argument("the estimator asks no EMBEDDING questions");
  }
  throw std::invalid_argument("unknown query kind");
}

}  // namespace coco::estimator
