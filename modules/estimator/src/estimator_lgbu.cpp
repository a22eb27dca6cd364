// Estimator: LGBU, the language-guided belief update baseline (the paper's Sec. IV): the
// questions an observation raises and how the model's answer replaces the belief.
#include "coco/estimator/estimator.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "coco/estimator/models.h"
#include "estimator_detail.h"

namespace coco::estimator {

using detail::NormalizeInPlace;
using nlohmann::json;

std::vector<LlmQuery> Estimator::LgbuQueries(const ObjectState& o, const core::Observation& obs,
                                             int det_s,
                                             const std::vector<ResolvedDetection>& dets) const {
  const int S = static_cast<int>(known_.surfaces.size());
  const int R = static_cast<int>(known_.rooms.size());
  // The inspected location: the surface the detect aimed at, else where the object was
  // found, else the most visible surface.
  int loc = obs.looked_at_surface.empty() ? -1 : known_.SurfaceIndex(obs.looked_at_surface);
  if (loc < 0) loc = det_s;
  if (loc < 0) {
    double best = 0.0;
    for (int s = 0; s < S; ++s)
      if (o.visibility[s] > best) best = o.visibility[s], loc = s;
  }
  const int loc_room = loc >= 0 ? known_.RoomOfSurface(loc) : -1;
  double v_room = 0.0;
  if (loc_room >= 0) {
    for (int s : room_surfaces_[loc_room]) v_room += o.visibility[s];
    v_room /= room_surfaces_[loc_room].size();
  }
  const bool found_here = det_s >= 0 && (loc < 0 || det_s == loc);
  // Two decimals, as ParseLgbuContext prints a belief given as numbers: the precision a
  // language model can use, and an LGBU loop that revisits a belief asks the same prompt (a
  // cache hit) instead of one that differs in the third decimal.
  auto fmt = [](double p) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.2f", p);
    return std::string(buf);
  };
  std::vector<LlmQuery> out;
  for (LgbuLevel level : {LgbuLevel::kRoom, LgbuLevel::kSurface}) {
    const bool room = level == LgbuLevel::kRoom;
    // The surface question is bel(x_s | x_r) of the inspected room, the factor of the
    // hierarchical belief a look at one room informs; with no inspected location there is
    // nothing to ask about surfaces.
    if (!room && loc_room < 0) continue;
    nlohmann::json ctx;
    ctx["object"] = o.name;
    ctx["level"] = room ? "room" : "surface";
    std::vector<std::string> options;
    std::string text;
    if (room) {
      for (int r = 0; r < R; ++r) {
        options.push_back(RoomOption(known_.rooms[r]));
        text += (r ? ", " : "") + options.back() + ": " + fmt(o.room_prob[r]);
      }
    } else {
      ctx["room"] = known_.rooms[loc_room].name;
      for (int s : room_surfaces_[loc_room]) {
        options.push_back(SurfaceOption(known_, s));
        text += (text.empty() ? "" : ", ") + options.back() + ": " + fmt(o.surface_given_room[s]);
      }
    }
    ctx["belief"] = text;  // the gateway's LGBU context (llm/prompts.cpp ParseLgbuContext)
    if (loc < 0) {
      ctx["observation_location"] = "nowhere";
      ctx["visibility"] = 0.0;
    } else {
      ctx["observation_location"] =
          room ? RoomOption(known_.rooms[loc_room]) : SurfaceOption(known_, loc);
      ctx["visibility"] = room ? v_room : o.visibility[loc];
    }
    ctx["result"] = found_here ? "found" : "not found";
    nlohmann::json co = nlohmann::json::array();
    for (const auto& r : dets) {
      if (r.d->object_class == o.name) continue;
      const bool same =
          room ? (loc_room >= 0 && known_.RoomOfSurface(r.surface) == loc_room) : r.surface == loc;
      if (same) co.push_back(r.d->object_class);
    }
    ctx["co_detected"] = co;
    LlmQuery q;
    q.kind = QueryKind::kLgbu;
    q.object = o.name;
    q.options = std::move(options);
    q.context = ctx.dump();
    out.push_back(std::move(q));
  }
  return out;
}

std::vector<LlmQuery> Estimator::BuildLgbuQueries(const core::Observation& obs) const {
  const std::string bad = ValidateObservation(known_, obs);
  if (!bad.empty()) throw std::invalid_argument("observation: " + bad);
  const std::vector<ResolvedDetection> dets = ResolveDetections(obs);
  std::vector<LlmQuery> out;
  for (const auto& o : objects_) {
    int det_s = -1;
    for (const auto& r : dets)
      if (r.d->object_class == o.name) det_s = r.surface;
    auto q = LgbuQueries(o, obs, det_s, dets);
    out.insert(out.end(), q.begin(), q.end());
  }
  return out;
}

void Estimator::ApplyLgbu(const LlmQuery& query, const LlmAnswer& answer) {
  if (query.kind != QueryKind::kLgbu) throw std::invalid_argument("ApplyLgbu: not an LGBU query");
  LgbuLevel level;
  int room = -1;  // surface level: the inspected room (LgbuQueries)
  try {
    const auto ctx = nlohmann::json::parse(query.context);
    const std::string l = ctx.at("level").get<std::string>();
    if (l == "room")
      level = LgbuLevel::kRoom;
    else if (l == "surface")
      level = LgbuLevel::kSurface;
    else
      throw std::invalid_argument("level '" + l + "'");
    if (level == LgbuLevel::kSurface) {
      const std::string name = ctx.at("room").get<std::string>();
      room = known_.RoomIndex(name);
      if (room < 0) throw std::invalid_argument("unknown room '" + name + "'");
    }
  } catch (const std::exception& e) {
    throw std::invalid_argument(std::string("ApplyLgbu: bad query context: ") + e.what());
  }
  // Reuse the prior alignment (options by text) through a scratch SemanticInputs.
  SemanticInputs scratch;
  LlmQuery as_prior = query;
  as_prior.kind = QueryKind::kPriorRoom;
  StoreAnswer(as_prior, answer, &scratch);
  const std::vector<double>& dist = scratch.room_prior.at(query.object);
  if (spdlog::should_log(spdlog::level::debug)) {
    std::string text;
    for (size_t i = 0; i < dist.size(); ++i)
      text += (i ? ", " : "") + query.options[i] + " " + std::to_string(dist[i]);
    spdlog::debug("estimator: LGBU {} answer for '{}': {}",
                  level == LgbuLevel::kRoom ? "room" : "surface", query.object, text);
  }
  if (level == LgbuLevel::kRoom) return ApplyLgbu(query.object, level, dist);
  // Surface level: the inspected room's surfaces only; other rooms' conditionals stay.
  const auto& ss = room_surfaces_[room];
  if (dist.size() != ss.size())
    throw std::invalid_argument("ApplyLgbu: " + std::to_string(dist.size()) + " values for the " +
                                std::to_string(ss.size()) + " surfaces of room '" +
                                known_.rooms[room].name + "'");
  std::vector<double> p = dist;
  for (double& x : p) x = std::max(x, cfg_.lgbu_floor);
  NormalizeInPlace(&p, "LGBU surface answer");
  auto& o = Obj(query.object);
  for (size_t i = 0; i < ss.size(); ++i) o.surface_given_room[ss[i]] = p[i];
  ++seq_;
}

void Estimator::ApplyLgbu(const std::string& object, LgbuLevel level,
                          const std::vector<double>& dist) {
  auto& o = Obj(object);
  const size_t n = level == LgbuLevel::kRoom ? known_.rooms.size() : known_.surfaces.size();
  if (dist.size() != n)
    throw std::invalid_argument("ApplyLgbu: " + std::to_string(dist.size()) + " values for " +
                                std::to_string(n) + " options");
  std::vector<double> p = dist;
  for (double& x : p) {
    if (!std::isfinite(x) || x < 0.0) throw std::invalid_argument("ApplyLgbu: bad probability");
    x = std::max(x, cfg_.lgbu_floor);
  }
  if (level == LgbuLevel::kRoom) {
    NormalizeInPlace(&p, "LGBU room answer");
    o.room_prob = p;
  } else {
    for (const auto& ss : room_surfaces_) {
      double sum = 0.0;
      for (int s : ss) sum += p[s];
      for (int s : ss) o.surface_given_room[s] = sum > 0.0 ? p[s] / sum : 1.0 / ss.size();
    }
  }
  ++seq_;
}

}  // namespace coco::estimator
