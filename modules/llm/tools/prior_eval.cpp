// coco_prior_eval: how much of the Housekeep annotators' knowledge a prior recovers, on the
// objects of one split (test by default: never the objects the base rate and the few-shot
// examples are learned from). docs/priors.md is its output.
//
//   coco_prior_eval --housekeep ../shared/housekeep/housekeep_rankings.csv      # the default
//   coco_prior_eval ... --candidates config/priors/candidates.yaml --out docs/priors.md
//   coco_prior_eval ... --split val --fit-calibration config/priors/gemma_housekeep.yaml
//
// Questions: per object one room prior over all Housekeep room types, and surface priors over
// the receptacles of `--surface-rooms` rooms (a seeded subset of the rooms with >= 2
// receptacles), written "receptacle in room". Reference: the human distribution with the
// generator's weights (--human-normalisation, default positive: w = max(S, 0) / (10 N)).
// Metrics: gain share = (LL(prior) - LL(uniform)) / (LL(human) - LL(uniform)), where LL is the
// expected log-likelihood of a human placement summed over the questions (1 = as good as the
// annotators themselves, 0 = uniform); top-1 agreement; KL(human || prior).
// stdout: the report (the configured default's lines `surface_gain_share: X`,
// `room_gain_share: Y`); stderr: progress.
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/housekeep/metrics.h"
#include "coco/housekeep/placement_model.h"
#include "coco/housekeep/splits.h"
#include "coco/llm/calibration.h"
#include "coco/llm/config.h"
#include "coco/llm/gateway.h"
#include "coco/llm/prior_data.h"
#include "coco/llm/prompts.h"
#include "coco/llm/scoring.h"

namespace {

using namespace coco::llm;
using coco::housekeep::PlacementModel;

struct Question {
  PriorKind kind;
  std::string object;
  std::vector<std::string> options;
  std::vector<double> human;
};

struct Acc {
  double top1 = 0, ll = 0, kl = 0, ll_u = 0, ll_h = 0;
  int n = 0;
  void Add(const std::vector<double>& h, const std::vector<double>& p) {
    const std::vector<double> u(h.size(), 1.0 / h.size());
    top1 += coco::housekeep::Top1Agreement(h, p);
    ll += coco::housekeep::ExpectedLogLikelihood(h, p);
    kl += coco::housekeep::KlDivergence(h, p);
    ll_u += coco::housekeep::ExpectedLogLikelihood(h, u);
    ll_h += coco::housekeep::ExpectedLogLikelihood(h, h);
    ++n;
  }
  double Share() const { return (ll - ll_u) / (ll_h - ll_u); }
};

struct Result {
  Acc room, surface;
  double cold_s = 0, warm_s = 0;  // seconds per question: first and second pass
  int64_t http_calls = 0;
  int fallbacks = 0;
  std::string first_fallback;
};

std::string Fmt(double v, int prec = 2) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.*f", prec, v);
  return b;
}

// Both passes of one prior over every question.
Result Evaluate(Gateway& gw, const std::vector<Question>& qs, const std::string& label) {
  Result res;
  const auto s0 = gw.stats();
  for (int pass = 0; pass < 2; ++pass) {
    const double t0 = coco::core::MonotonicSeconds();
    for (size_t i = 0; i < qs.size(); ++i) {
      const Question& q = qs[i];
      const Reply r = gw.Prior(q.kind, q.object, q.options);
      if (pass == 0) {
        if (!r.ok()) {
          ++res.fallbacks;
          if (res.first_fallback.empty()) res.first_fallback = q.object + ": " + r.reason;
        }
        (q.kind == PriorKind::kRoom ? res.room : res.surface).Add(q.human, r.distribution);
        if ((i + 1) % 200 == 0)
          std::fprintf(stderr, "[prior_eval] %s: %zu/%zu questions, %.0f s\n", label.c_str(), i + 1,
                       qs.size(), coco::core::MonotonicSeconds() - t0);
      }
    }
    const double per = (coco::core::MonotonicSeconds() - t0) / std::max<size_t>(1, qs.size());
    (pass == 0 ? res.cold_s : res.warm_s) = per;
    if (pass == 0) res.http_calls = gw.stats().http_calls - s0.http_calls;
  }
  return res;
}

std::string Lines(const Result& r, const LlmConfig& cfg) {
  std::ostringstream o;
  o << "room_gain_share: " << Fmt(r.room.Share()) << "\n"
    << "room_top1: " << Fmt(r.room.top1 / std::max(1, r.room.n)) << "\n"
    << "room_kl: " << Fmt(r.room.kl / std::max(1, r.room.n), 3) << "\n"
    << "surface_gain_share: " << Fmt(r.surface.Share()) << "\n"
    << "surface_top1: " << Fmt(r.surface.top1 / std::max(1, r.surface.n)) << "\n"
    << "surface_kl: " << Fmt(r.surface.kl / std::max(1, r.surface.n), 3) << "\n"
    << "seconds_per_question: " << Fmt(r.cold_s, 3) << " first pass (" << r.http_calls
    << " HTTP calls), " << Fmt(r.warm_s, 4) << " cached\n"
    << "fallbacks: " << r.fallbacks
    << (r.first_fallback.empty() ? "" : " (first: " + r.first_fallback + ")") << "\n"
    << "prior: source " << cfg.prior.source << ", model " << cfg.model << " (" << cfg.prior_mode
    << ", examples " << cfg.prior_examples << ", content-free calibration "
    << (cfg.cloze_calibrate ? 1 : 0) << ", temperature " << cfg.cloze_temperature << ")";
  if (cfg.prior.source == "calibrated")
    o << ", calibration " << cfg.prior.calibration();
  else if (cfg.prior.source == "model_x_base_rate")
    o << ", weights room [" << cfg.prior.room_weights[0] << ", " << cfg.prior.room_weights[1]
      << "] surface [" << cfg.prior.surface_weights[0] << ", " << cfg.prior.surface_weights[1]
      << "]";
  o << "\n";
  return o.str();
}

// One CSV row per prior (--csv): the numbers of the Markdown table.
std::string CsvRow(const std::string& name, const Result& r) {
  std::ostringstream o;
  std::string q = "\"";
  for (char c : name) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  q += "\"";
  o << q << "," << r.surface.Share() << "," << r.surface.top1 / std::max(1, r.surface.n) << ","
    << r.surface.kl / std::max(1, r.surface.n) << "," << r.room.Share() << ","
    << r.room.top1 / std::max(1, r.room.n) << "," << r.room.kl / std::max(1, r.room.n) << ","
    << r.surface.n << "," << r.room.n << "," << r.cold_s << "," << r.warm_s << "," << r.http_calls
    << "," << r.fallbacks << "\n";
  return o.str();
}
const char* kCsvHeader =
    "prior,surface_gain_share,surface_top1,surface_kl,room_gain_share,room_top1,room_kl,"
    "surface_questions,room_questions,s_per_question_first,s_per_question_cached,http_calls,"
    "fallbacks\n";

std::string TableRow(const std::string& name, const Result& r) {
  std::ostringstream o;
  o << "| " << name << " | " << Fmt(r.surface.Share()) << " | "
    << Fmt(r.surface.top1 / std::max(1, r.surface.n)) << " | "
    << Fmt(r.surface.kl / std::max(1, r.surface.n), 3) << " | " << Fmt(r.room.Share()) << " | "
    << Fmt(r.room.top1 / std::max(1, r.room.n)) << " | "
    << Fmt(r.room.kl / std::max(1, r.room.n), 3) << " | " << Fmt(r.cold_s, 3) << " | "
    << Fmt(r.warm_s, 4) << " | " << r.http_calls << " | " << r.fallbacks << " |\n";
  return o.str();
}

// Fits the calibration (coco/llm/calibration.h) of the model's answer on these questions,
// against the annotators' distribution; writes it to `out` and returns a report.
std::string FitCalibration(Gateway& model_gw, const PriorData& data,
                           const std::vector<Question>& qs, const std::string& split,
                           const std::string& out, const std::string& command) {
  std::vector<CalibrationItem> rooms, surfaces;
  int fallbacks = 0;
  for (const auto& q : qs) {
    const Reply r = model_gw.ModelPrior(q.kind, q.object, q.options);
    fallbacks += r.ok() ? 0 : 1;
    CalibrationItem it{
        r.distribution,
        q.kind == PriorKind::kRoom ? data.RoomBaseRate(q.options) : data.SurfaceBaseRate(q.options),
        q.human,
        {}};
    (q.kind == PriorKind::kRoom ? rooms : surfaces).push_back(std::move(it));
  }
  const LlmConfig& mc = model_gw.config();
  const LevelFit fr = FitLevel(rooms, mc.prob_floor);
  const LevelFit fs = FitLevel(surfaces, mc.prob_floor);
  CalibrationProvenance prov;
  prov.world = "housekeep";
  prov.split = split;
  prov.model = CalibrationModelTag(mc.model, mc.prior_mode, mc.prior_examples);
  prov.command = command;
  coco::core::WriteFileAtomic(out, PriorCalibrationToYaml(FromFits(fr, fs, prov)));
  std::ostringstream o;
  auto line = [&](const char* name, const LevelFit& f) {
    o << "fitted_" << name << ": model_exponent " << Fmt(f.cal.model_exponent, 3)
      << ", base_rate_exponent " << Fmt(f.cal.base_rate_exponent, 3) << ", uniform_weight "
      << Fmt(f.cal.uniform_weight, 3) << " (mean log-likelihood " << Fmt(f.ll, 4)
      << " nats; the model as it is " << Fmt(f.ll_model, 4) << ", uniform " << Fmt(f.ll_uniform, 4)
      << "; " << f.questions << " questions)\n";
  };
  line("room", fr);
  line("surface", fs);
  o << "wrote " << out << " (" << fallbacks << " fallback answers)\n";
  return o.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_prior_eval: room and surface priors against the Housekeep annotators"};
  std::string housekeep, out, candidates_path,
      toggle_labels = "modules/llm/data/toggle_labels.yaml",
      splits = "../shared/housekeep/splits.yaml", split = "test", human_norm = "positive",
      cache_override;
  int max_objects = 0, surface_rooms = 3;
  bool skip_toggle = false;
  std::string fit_calibration;
  app.add_option("--housekeep", housekeep, "housekeep_rankings.csv")->required();
  coco::core::ConfigOptions copts;  // the llm and prior sections: the configured default
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--splits", splits, "Housekeep splits.yaml");
  app.add_option("--split", split, "objects evaluated: test (report), val (choose), train, all")
      ->check(CLI::IsMember({"train", "val", "test", "all"}));
  app.add_option("--human-normalisation", human_norm, "reference weights (generator.normalisation)")
      ->check(CLI::IsMember({"absolute", "room_minmax", "positive", "share"}));
  app.add_option("--objects", max_objects, "evaluate the first N objects of the split (0 = all)");
  app.add_option("--surface-rooms", surface_rooms, "rooms per object for surface priors (0 = all)");
  app.add_option("--candidates", candidates_path,
                 "YAML list of {name, llm: {overrides}}: one table row each");
  app.add_option("--fit-calibration", fit_calibration,
                 "fit the configured model's prior calibration on this split (val) against the "
                 "annotators and write it to this YAML file (prior.calibration.housekeep)");
  app.add_option("--out", out, "also write the report as Markdown (docs/priors.md)");
  std::string csv_out;
  app.add_option("--csv", csv_out,
                 "also write every row (the default, references, candidates) as CSV");
  app.add_option("--toggle-labels", toggle_labels, "labelled toggler classes (YAML, '' = none)");
  app.add_flag("--skip-toggle", skip_toggle, "no toggler evaluation");
  app.add_option("--cache", cache_override, "cache file (overrides llm.cache_path)");
  std::string source_override;
  app.add_option("--source", source_override,
                 "override prior.source of the configured default (e.g. model: the model's "
                 "answer as it is)")
      ->check(CLI::IsMember({"model", "base_rate", "model_x_base_rate", "calibrated"}));
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_prior_eval", "warn");
    LlmConfig cfg = LoadLlmConfig(copts.files);
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    if (!source_override.empty()) cfg.prior.source = source_override;
    cfg.Validate();
    if (!cache_override.empty()) cfg.cache_path = cache_override;
    const PlacementModel hk =
        PlacementModel::Load(housekeep, coco::housekeep::ParseNormalisation(human_norm));
    const auto sp = coco::housekeep::LoadSplits(splits);
    std::vector<std::string> objects;
    for (const auto& o : sp.Get(split))
      if (hk.Known(o)) objects.push_back(o);
    if (max_objects > 0 && static_cast<size_t>(max_objects) < objects.size())
      objects.resize(static_cast<size_t>(max_objects));

    // The questions.
    std::vector<Question> qs;
    const std::vector<std::string> rooms = hk.RoomTypes();
    std::vector<std::string> room_options;
    for (const auto& r : rooms) room_options.push_back(Humanize(r));
    int surface_questions = 0;
    for (const auto& obj : objects) {
      qs.push_back({PriorKind::kRoom, obj, room_options, hk.RoomTypeDistribution(obj, rooms)});
      std::vector<std::string> srooms;
      for (const std::string& room : rooms)
        if (hk.ReceptaclesInFileOrder(room).size() >= 2) srooms.push_back(room);
      coco::core::Rng rng(coco::core::DeriveSeed(static_cast<uint64_t>(cfg.seed), obj));
      std::shuffle(srooms.begin(), srooms.end(), rng);
      if (surface_rooms > 0 && static_cast<size_t>(surface_rooms) < srooms.size())
        srooms.resize(static_cast<size_t>(surface_rooms));
      for (const std::string& room : srooms) {
        std::vector<std::string> opts;
        for (const auto& rec : hk.ReceptaclesInFileOrder(room))
          opts.push_back(Humanize(rec) + " in " + Humanize(room));
        qs.push_back({PriorKind::kSurface, obj, opts, hk.ReceptacleDistribution(obj, room)});
        ++surface_questions;
      }
    }

    std::string csv = kCsvHeader;
    std::ostringstream rep;
    rep << "split: " << split << " (" << objects.size() << " objects), " << objects.size()
        << " room questions over " << rooms.size() << " room types, " << surface_questions
        << " surface questions (" << (surface_rooms > 0 ? std::to_string(surface_rooms) : "all")
        << " rooms per object)\nreference: human weights " << human_norm << "\n";

    // The configured default (the lines the acceptance reads).
    {
      Gateway gw(cfg);
      const Result r = Evaluate(gw, qs, "default");
      std::string files;
      for (const auto& f : copts.files) files += (files.empty() ? "" : " + ") + f;
      csv += CsvRow("configured default: " + files, r);
      rep << "\n[configured default: " << files << "]\n" << Lines(r, cfg);
    }

    if (!fit_calibration.empty()) {
      if (!IsFitSplit(split))
        throw std::invalid_argument("--fit-calibration: --split " + split +
                                    ": fit on val (or "
                                    "train) objects, never on test or all (which holds test)");
      LlmConfig mc = cfg;
      mc.prior.source = "model";
      Gateway gw(mc);
      const auto data = LoadPriorData(cfg);  // llm.prior_data_file, or the annotations
      std::string command = "coco_prior_eval";
      for (int a = 1; a < argc; ++a) command += std::string(" ") + argv[a];
      rep << "\n[calibration fit on split " << split << ", model " << mc.model << ", "
          << mc.prior_mode << ", examples " << mc.prior_examples << "]\n"
          << FitCalibration(gw, *data, qs, split, fit_calibration, command);
    }

    std::string table;
    if (!candidates_path.empty()) {
      auto cr = coco::core::ConfigReader::FromFile(candidates_path);
      std::ostringstream t;
      t << "| prior | surface gain share | surface top-1 | surface KL | room gain share | room "
           "top-1 | room KL | s / question, first pass | s / question, cached | HTTP calls | "
           "fallbacks |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
      {  // the two references
        Result u, h;
        for (const auto& q : qs) {
          const std::vector<double> uni(q.options.size(), 1.0 / q.options.size());
          (q.kind == PriorKind::kRoom ? u.room : u.surface).Add(q.human, uni);
          (q.kind == PriorKind::kRoom ? h.room : h.surface).Add(q.human, q.human);
        }
        t << TableRow("uniform (reference)", u) << TableRow("human (reference)", h);
        csv += CsvRow("uniform (reference)", u) + CsvRow("human (reference)", h);
      }
      for (auto& c : cr.List("candidates", coco::core::Presence::kRequired)) {
        std::string name;
        c.Get("name", &name, coco::core::Presence::kRequired);
        LlmConfig v = cfg;
        if (auto o = c.OptionalSection("llm")) {
          v.Read(*o);
          o->Finish();
        }
        if (auto o = c.OptionalSection("prior")) {
          v.prior.Read(*o);
          o->Finish();
        }
        c.Finish();
        v.Validate();
        std::fprintf(stderr, "[prior_eval] candidate %s\n", name.c_str());
        Gateway gw(v);
        const Result res = Evaluate(gw, qs, name);
        csv += CsvRow(name, res);
        const std::string row = TableRow(name, res);
        std::cerr << row;
        t << row;
      }
      table = t.str();
      rep << "\n" << table;
    }

    // Toggler against the labelled list (always asks the model, whatever toggle_mode says).
    if (!skip_toggle && !toggle_labels.empty()) {
      auto lr = coco::core::ConfigReader::FromFile(toggle_labels);
      std::vector<std::string> spread, local;
      lr.Get("spread", &spread, coco::core::Presence::kRequired);
      lr.Get("not_spread", &local, coco::core::Presence::kRequired);
      lr.Finish();
      LlmConfig tc = cfg;
      tc.toggle_mode = "llm";
      Gateway tg(tc);
      int tp = 0, tn = 0, fb = 0;
      double p_spread = 0, p_local = 0;
      for (const auto& c : spread) {
        const Reply t = tg.Toggle(c);
        fb += t.ok() ? 0 : 1;
        p_spread += t.value;
        tp += t.ok() && t.value > 0.5 ? 1 : 0;
      }
      for (const auto& c : local) {
        const Reply t = tg.Toggle(c);
        fb += t.ok() ? 0 : 1;
        p_local += t.value;
        tn += t.ok() && t.value <= 0.5 ? 1 : 0;
      }
      const double bal = 0.5 * (double(tp) / spread.size() + double(tn) / local.size());
      rep << "\ntoggle_balanced_accuracy: " << Fmt(bal) << " (model " << cfg.model
          << "; chance 0.50; " << spread.size() << " spread, " << local.size() << " not spread; "
          << tp << " and " << tn << " right; mean P(true) " << Fmt(p_spread / spread.size())
          << " vs " << Fmt(p_local / local.size()) << "; fallbacks " << fb << ")\n";
    }
    std::cout << rep.str();
    if (!csv_out.empty()) {
      coco::core::WriteFileAtomic(csv_out, csv);
      std::cerr << "wrote " << csv_out << "\n";
    }
    if (!out.empty()) {
      std::ostringstream md;
      md << "# Prior quality against the Housekeep annotations\n\n"
         << "Generated by `coco_prior_eval` (modules/llm/tools/prior_eval.cpp); rerun it to\n"
         << "refresh. Command:\n\n    build/bin/coco_prior_eval --housekeep " << housekeep
         << " --split " << split
         << (candidates_path.empty() ? "" : " --candidates " + candidates_path) << " --out " << out
         << "\n\n"
         << (table.empty() ? "" : "## Every candidate (" + split + " split)\n\n" + table + "\n")
         << "## The tool's report\n\n```\n"
         << rep.str() << "```\n";
      coco::core::WriteFileAtomic(out, md.str());
      std::cerr << "wrote " << out << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_prior_eval: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
