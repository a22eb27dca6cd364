#include "coco/llm/calibration.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <stdexcept>

#include "coco/core/config.h"
#include "coco/llm/prompts.h"
#include "coco/llm/scoring.h"

namespace coco::llm {

namespace {

constexpr double kTiny = 1e-12;  // zeros in the model's or the base rate's answer

// The calibrated distribution from precomputed logs (the fit evaluates this many times).
void ApplyLogs(const LevelCalibration& c, const std::vector<double>& lm,
               const std::vector<double>& lb, double floor, std::vector<double>* p) {
  const size_t n = lm.size();
  p->resize(n);
  double mx = -INFINITY;
  for (size_t i = 0; i < n; ++i) {
    double v = c.model_exponent * lm[i];
    if (c.base_rate_exponent != 0.0) v += c.base_rate_exponent * lb[i];
    (*p)[i] = v;
    mx = std::max(mx, v);
  }
  double total = 0.0;
  for (double& v : *p) total += v = std::exp(v - mx);
  const double w = c.uniform_weight, u = 1.0 / static_cast<double>(n);
  double sum = 0.0;
  for (double& v : *p) {
    v = (1.0 - w) * v / total + w * u;
    if (!(v >= floor)) v = floor;
    sum += v;
  }
  for (double& v : *p) v /= sum;
}

std::vector<double> Logs(const std::vector<double>& v) {
  std::vector<double> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = std::log(std::max(v[i], kTiny));
  return out;
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}

}  // namespace

void LevelCalibration::Read(core::ConfigReader& r) {
  r.Get("model_exponent", &model_exponent, core::Range::Between(0.0, 100.0),
        core::Presence::kRequired);
  r.Get("base_rate_exponent", &base_rate_exponent, core::Range::Between(-100.0, 100.0),
        core::Presence::kRequired);
  r.Get("uniform_weight", &uniform_weight, core::Range::Between(0.0, 0.999),
        core::Presence::kRequired);
}

std::vector<double> LevelCalibration::Apply(const std::vector<double>& model,
                                            const std::vector<double>& base, double floor) const {
  if (model.empty()) return {};
  if (base_rate_exponent != 0.0 && base.size() != model.size())
    throw std::invalid_argument("LevelCalibration::Apply: " + std::to_string(model.size()) +
                                " model probabilities, " + std::to_string(base.size()) +
                                " base rates");
  std::vector<double> p;
  ApplyLogs(*this, Logs(model), base_rate_exponent != 0.0 ? Logs(base) : std::vector<double>{},
            floor, &p);
  return p;
}

void CalibrationProvenance::Read(core::ConfigReader& r) {
  r.GetChoice("world", &world, {"benchmark", "housekeep", "synthetic"});
  r.Get("split", &split);
  r.Get("model", &model);
  r.Get("command", &command);
  r.Get("room_questions", &room_questions, core::Range::NonNegative());
  r.Get("surface_questions", &surface_questions, core::Range::NonNegative());
  r.Get("room_ll", &room_ll);
  r.Get("room_ll_model", &room_ll_model);
  r.Get("room_ll_uniform", &room_ll_uniform);
  r.Get("surface_ll", &surface_ll);
  r.Get("surface_ll_model", &surface_ll_model);
  r.Get("surface_ll_uniform", &surface_ll_uniform);
}

void PriorCalibration::Read(core::ConfigReader& r) {
  {
    core::ConfigReader s = r.Section("room");
    room.Read(s);
    s.Finish();
  }
  {
    core::ConfigReader s = r.Section("surface");
    surface.Read(s);
    s.Finish();
  }
  r.Get("shrink", &shrink, core::Range::Unit());
  r.Get("shrink_note", &shrink_note);
  core::ReadSection(r, "fit", &fit);
}

std::vector<double> PriorCalibration::Apply(bool is_room, const std::vector<double>& model,
                                            const std::vector<double>& base, double floor) const {
  std::vector<double> p = (is_room ? room : surface).Apply(model, base, floor);
  const double n = static_cast<double>(p.size());
  if (shrink >= 1.0) return std::vector<double>(p.size(), 1.0 / n);
  if (shrink <= 0.0) return p;
  for (double& v : p) v = (1.0 - shrink) * v + shrink / n;
  return FloorNormalise(std::move(p), floor);
}

PriorCalibration ParsePriorCalibration(const std::string& yaml_text, const std::string& source) {
  core::ConfigReader r = core::ConfigReader::FromString(yaml_text, source);
  PriorCalibration c;
  c.Read(r);
  r.Finish();
  return c;
}

bool IsFitSplit(const std::string& split) { return split == "train" || split == "val"; }

PriorCalibration LoadPriorCalibration(const std::string& path, const std::string& expected_model) {
  core::ConfigReader r = core::ConfigReader::FromFile(path);
  PriorCalibration c;
  c.Read(r);
  r.Finish();
  if (expected_model.empty()) return c;
  core::ConfigReader f = r.Section("fit");
  if (!IsFitSplit(c.fit.split))
    f.Fail("split", "the calibration was fitted on '" + c.fit.split +
                        "'; a calibration is fitted on train or val data only, never on the "
                        "objects that are reported (test, or all, which holds them)");
  if (c.fit.model != expected_model)
    f.Fail("model", "the calibration was fitted for '" + c.fit.model + "', but the config asks " +
                        "'" + expected_model +
                        "' (llm.model, llm.prior_mode, llm.prior_examples): " +
                        "fit one for this model (coco_bench --fit-calibration, coco_prior_eval " +
                        "--fit-calibration) or point prior.calibration at its file");
  return c;
}

std::string CalibrationModelTag(const std::string& model, const std::string& prior_mode,
                                int prior_examples) {
  return model + " (" + prior_mode + ", examples " + std::to_string(prior_examples) + ")";
}

std::string PriorCalibrationToYaml(const PriorCalibration& c) {
  std::ostringstream o;
  auto level = [&](const char* name, const LevelCalibration& l) {
    o << name << ":\n"
      << "  model_exponent: " << Num(l.model_exponent) << "        # a: 0 ignores the model\n"
      << "  base_rate_exponent: " << Num(l.base_rate_exponent)
      << "    # b: < 0 divides by the train-split base rate\n"
      << "  uniform_weight: " << Num(l.uniform_weight) << "        # w: share of uniform\n";
  };
  auto quoted = [](const std::string& s) {
    std::string q = "\"";
    for (char ch : s) q += ch == '"' ? std::string("\\\"") : std::string(1, ch);
    return q + "\"";
  };
  o << "# Prior calibration (docs/priors.md): p ~ model^a base^b within a group of options,\n"
       "# mixed with uniform by w. Written by the fitting tool; `fit` says on what.\n";
  level("room", c.room);
  level("surface", c.surface);
  o << "shrink: " << Num(c.shrink)
    << "   # lambda: final mix with uniform, chosen on val episodes\n"
    << "shrink_note: " << quoted(c.shrink_note.empty() ? "not chosen yet (0)" : c.shrink_note)
    << "\n";
  const CalibrationProvenance& f = c.fit;
  o << "fit:\n"
    << "  world: " << (f.world.empty() ? "synthetic" : f.world) << "\n"
    << "  split: " << quoted(f.split) << "\n"
    << "  model: " << quoted(f.model) << "\n"
    << "  command: " << quoted(f.command) << "\n"
    << "  room_questions: " << f.room_questions << "\n"
    << "  surface_questions: " << f.surface_questions << "\n"
    << "  # mean log-likelihood of the true location per question [nats]\n"
    << "  room_ll: " << Num(f.room_ll) << "\n"
    << "  room_ll_model: " << Num(f.room_ll_model) << "\n"
    << "  room_ll_uniform: " << Num(f.room_ll_uniform) << "\n"
    << "  surface_ll: " << Num(f.surface_ll) << "\n"
    << "  surface_ll_model: " << Num(f.surface_ll_model) << "\n"
    << "  surface_ll_uniform: " << Num(f.surface_ll_uniform) << "\n";
  return o.str();
}

std::vector<std::vector<size_t>> OptionGroups(const std::vector<std::string>& options,
                                              bool by_room) {
  std::vector<std::vector<size_t>> groups;
  if (options.empty()) return groups;
  if (!by_room) {
    groups.emplace_back();
    for (size_t i = 0; i < options.size(); ++i) groups[0].push_back(i);
    return groups;
  }
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < options.size(); ++i) {
    std::string surface, room;
    if (!SplitSurfaceOption(options[i], &surface, &room)) room.clear();  // one "no room" group
    auto [it, fresh] = index.emplace(room, groups.size());
    if (fresh) groups.emplace_back();
    groups[it->second].push_back(i);
  }
  return groups;
}

LevelFit FitLevel(const std::vector<CalibrationItem>& items, double floor) {
  if (items.empty()) throw std::invalid_argument("FitLevel: no questions");
  struct Pre {
    std::vector<double> lm, lb, ref, ev;
  };
  std::vector<Pre> pre;
  for (size_t k = 0; k < items.size(); ++k) {
    const CalibrationItem& it = items[k];
    if (it.model.empty() || it.model.size() != it.base.size() ||
        it.model.size() != it.reference.size() ||
        (!it.evidence.empty() && it.evidence.size() != it.model.size()))
      throw std::invalid_argument(
          "FitLevel: question " + std::to_string(k) + " has model/base/reference of sizes " +
          std::to_string(it.model.size()) + "/" + std::to_string(it.base.size()) + "/" +
          std::to_string(it.reference.size()));
    double rs = 0.0;
    for (double v : it.reference) rs += v;
    if (!(rs > 0.0)) continue;  // nothing to explain (e.g. implausible everywhere)
    std::vector<double> ref = it.reference;
    for (double& v : ref) v /= rs;
    pre.push_back({Logs(it.model), Logs(it.base), std::move(ref), it.evidence});
  }
  if (pre.empty()) throw std::invalid_argument("FitLevel: every reference is all zero");
  std::vector<double> p;
  auto ll = [&](const LevelCalibration& c) {
    double s = 0.0;
    for (const Pre& q : pre) {
      ApplyLogs(c, q.lm, q.lb, floor, &p);
      if (!q.ev.empty()) {
        for (size_t i = 0; i < p.size(); ++i) p[i] *= q.ev[i];
        p = FloorNormalise(std::move(p), floor);
      }
      for (size_t i = 0; i < p.size(); ++i)
        if (q.ref[i] > 0.0) s += q.ref[i] * std::log(p[i]);
    }
    return s;
  };
  const double kAMax = 8.0, kBMax = 4.0, kWMax = 0.95;
  LevelCalibration best{1.0, 0.0, 0.0};
  double best_ll = ll(best);
  for (int ai = 0; ai <= 16; ++ai)  // a coarse grid, then a local search from its best point
    for (int bi = -8; bi <= 8; ++bi)
      for (int wi = 0; wi <= 9; ++wi) {
        const LevelCalibration c{0.5 * ai, 0.5 * bi, 0.1 * wi};
        const double v = ll(c);
        if (v > best_ll + 1e-12) best_ll = v, best = c;
      }
  // Pattern search: try +-step on each coordinate, halve the step when nothing improves.
  for (double step = 0.25; step >= 0.001; step /= 2) {
    bool moved = true;
    while (moved) {
      moved = false;
      for (int d = 0; d < 3; ++d)
        for (int sign : {-1, 1}) {
          LevelCalibration c = best;
          double& x = d == 0 ? c.model_exponent : d == 1 ? c.base_rate_exponent : c.uniform_weight;
          const double lo = d == 1 ? -kBMax : 0.0, hi = d == 0 ? kAMax : d == 1 ? kBMax : kWMax;
          x = std::clamp(x + sign * step, lo, hi);
          const double v = ll(c);
          if (v > best_ll + 1e-12) {
            best_ll = v, best = c;
            moved = true;
          }
        }
    }
  }
  auto round3 = [](double v) { return std::round(v * 1000.0) / 1000.0; };
  best.model_exponent = round3(best.model_exponent);
  best.base_rate_exponent = round3(best.base_rate_exponent);
  best.uniform_weight = round3(best.uniform_weight);
  LevelFit f;
  f.cal = best;
  f.questions = static_cast<int>(pre.size());
  const double n = static_cast<double>(pre.size());
  f.ll = ll(best) / n;
  f.ll_model = ll(LevelCalibration{1.0, 0.0, 0.0}) / n;
  f.ll_uniform = ll(LevelCalibration{0.0, 0.0, 0.0}) / n;
  return f;
}

PriorCalibration FromFits(const LevelFit& room, const LevelFit& surface,
                          CalibrationProvenance fit) {
  PriorCalibration c;
  c.room = room.cal;
  c.surface = surface.cal;
  fit.room_questions = room.questions;
  fit.surface_questions = surface.questions;
  fit.room_ll = room.ll;
  fit.room_ll_model = room.ll_model;
  fit.room_ll_uniform = room.ll_uniform;
  fit.surface_ll = surface.ll;
  fit.surface_ll_model = surface.ll_model;
  fit.surface_ll_uniform = surface.ll_uniform;
  c.fit = std::move(fit);
  return c;
}

}  // namespace coco::llm
