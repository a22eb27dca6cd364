// coco_fit_colocation: fits the co-location model's sim' (docs/estimator.md, "Calibrated
// co-location") as a monotone function of a similarity source, on generated paper-mode
// households of train-split objects only (its own seeds, never the benchmark's), and measures
// the source's signal on held-out households (pairs with a val-split object; test objects are
// never looked up).
//
//   coco_fit_colocation --housekeep ../shared/housekeep/housekeep_rankings.csv
//       --source name --out config/colocation/housekeep_name.yaml
//       --csv docs/figures/colocation_name.csv   (then scripts/plots/coco_plots.py colocation)
//
// Sources: name (embedding cosine of class names), description (of LLM-written descriptions;
// both through the gateway and its cache, llm section of --config), annotation
// (PlacementModel::AnnotationSimilarity). stdout: one markdown table row per fit; stderr: logs.
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "coco/colocation_fit/colocation_pairs.h"
#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/estimator/colocation_map.h"
#include "coco/llm/config.h"
#include "coco/llm/gateway.h"

int main(int argc, char** argv) {
  namespace gen = coco::generator;
  namespace est = coco::estimator;
  CLI::App app{"coco_fit_colocation: fit sim' of the co-location model on training households"};
  std::string housekeep, splits, source = "name", out, csv, layouts_s;
  int households = 100, eval_households = 50, bins = 50;
  uint64_t seed = 20261216;
  bool exclude_spread = false;
  app.add_option("--housekeep", housekeep, "housekeep_rankings.csv (overrides the config)");
  app.add_option("--splits", splits, "splits.yaml (overrides generator.splits_yaml)");
  coco::core::ConfigOptions copts;  // generator, llm and prior sections
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--source", source, "similarity source: name, description or annotation")
      ->check(CLI::IsMember({"name", "description", "annotation"}));
  app.add_option("--households", households, "fit households per layout (train objects)")
      ->check(coco::core::AtLeast(1));
  app.add_option("--eval-households", eval_households,
                 "held-out households per layout (pairs with a val object)")
      ->check(coco::core::AtLeast(0));
  app.add_option("--bins", bins, "equal-count bins of the fit")->check(coco::core::AtLeast(1));
  app.add_option("--seed", seed, "base seed of the fit's households (not the benchmark's)");
  app.add_option("--layouts", layouts_s, "comma list (default: the six benchmark layouts)");
  app.add_option("--out", out, "write the fitted map (YAML) here");
  app.add_option("--csv", csv,
                 "write the fitted curve and its bins as CSV here (the figure's data: "
                 "scripts/plots/coco_plots.py colocation CSV --out PREFIX draws it)");
  app.add_flag("--exclude-spread", exclude_spread,
               "drop pairs with a class of llm.toggle_spread_classes (the toggler's list)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_fit_colocation", "warn");
    gen::GeneratorConfig gcfg;
    coco::llm::LlmConfig lcfg;
    {
      auto root = coco::core::ConfigReader::FromFiles(copts.files);
      coco::core::ReadSection(root, "generator", &gcfg);
      lcfg = coco::llm::LoadLlmConfig(copts.files);
    }
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    if (!housekeep.empty()) gcfg.housekeep_csv = housekeep;
    if (!splits.empty()) gcfg.splits_yaml = splits;
    gcfg.mode = "paper";
    const gen::GeneratorData data = gen::LoadGeneratorData(gcfg);
    if (!data.splits) throw std::runtime_error("paper mode needs the splits");
    const auto& sp = *data.splits;

    std::unique_ptr<coco::llm::Gateway> gateway;
    int64_t fallbacks = 0;
    coco::colocation_fit::SimilarityFn sim;
    if (source == "annotation") {
      sim = [&](const std::string& a, const std::string& b) {
        return data.model.AnnotationSimilarity(a, b);
      };
    } else {
      lcfg.similarity_source = source;
      gateway = std::make_unique<coco::llm::Gateway>(lcfg);
      sim = [&](const std::string& a, const std::string& b) {
        const coco::llm::Reply r = gateway->Similarity(a, b);
        if (!r.ok()) ++fallbacks;
        return r.value;
      };
    }

    coco::colocation_fit::PairOptions fit;
    if (!layouts_s.empty()) fit.layouts = coco::core::SplitList(layouts_s);
    fit.households = households;
    fit.seed = seed;
    for (const auto& c : sp.train) fit.allowed.insert(c);
    if (exclude_spread)
      for (const auto& c : lcfg.toggle_spread_classes) fit.exclude.insert(c);
    gen::GeneratorConfig train_cfg = gcfg;  // households of train objects, train targets
    train_cfg.object_split = "train";
    train_cfg.target_split = "train";
    train_cfg.target = "";
    const double t0 = coco::core::MonotonicSeconds();
    std::set<std::string> seen;
    const auto pairs = coco::colocation_fit::CollectPairs(data, train_cfg, fit, sim, &seen);
    for (const auto& c : seen)
      if (sp.SplitOf(c) != "train")
        throw std::logic_error("fit read a non-train class '" + c + "'");
    if (fallbacks > 0)
      throw std::runtime_error(std::to_string(fallbacks) +
                               " similarity replies were fallbacks (model server down?): the "
                               "fit would learn the fallback value; start the servers");
    est::FitOptions fo;
    fo.bins = bins;
    est::ColocationMap m = est::FitColocation(pairs, fo);
    m.source = source;
    std::cerr << "coco_fit_colocation: " << pairs.size() << " training pairs of " << seen.size()
              << " classes in " << fit.layouts.size() * households << " households ("
              << coco::core::MonotonicSeconds() - t0 << " s)\n";

    // Held-out households: new seeds, any class on the surfaces, but only pairs with a val
    // object and no test object are looked up.
    std::vector<est::PairSample> held;
    if (eval_households > 0) {
      coco::colocation_fit::PairOptions ev = fit;
      ev.households = eval_households;
      ev.seed = coco::core::DeriveSeed(seed, "held-out");
      ev.allowed.clear();
      for (const auto& c : sp.train) ev.allowed.insert(c);
      for (const auto& c : sp.val) {
        ev.allowed.insert(c);
        ev.require_one.insert(c);
      }
      gen::GeneratorConfig val_cfg = gcfg;
      val_cfg.object_split = "all";
      val_cfg.target_split = "val";
      val_cfg.target = "";
      held = coco::colocation_fit::CollectPairs(data, val_cfg, ev, sim);
    }
    const auto top_val = est::SameSurfaceAtTop(held);
    // sim' the map gives at the top decile's lowest raw similarity (held-out pairs).
    std::vector<double> raws;
    for (const auto& p : held) raws.push_back(p.raw);
    std::sort(raws.begin(), raws.end());
    const double top_raw = raws.empty() ? m.raw.back() : raws[raws.size() * 9 / 10];
    char row[512];
    std::snprintf(row, sizeof(row),
                  "| %s%s | %zu | %.3f | %zu | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
                  source.c_str(), exclude_spread ? " (no spread classes)" : "", pairs.size(),
                  est::SameSurfaceAuc(pairs), held.size(), est::SameSurfaceAuc(held), top_val.top,
                  top_val.all, m.Surface(top_raw), m.Room(top_raw), m.surface.back(),
                  m.room.back());
    std::cout
        << "| source | fit pairs | fit AUC | val pairs | val AUC | val P(same surface), "
           "top decile | all pairs | sim' surface at the top decile | sim' room there | "
           "max sim' surface | max sim' room |\n|---|---|---|---|---|---|---|---|---|---|---|\n"
        << row;
    if (!out.empty()) {
      std::ostringstream hdr;
      hdr << "Calibrated co-location map (estimator.similarity_transform: calibrated), fitted by\n"
          << "coco_fit_colocation --source " << source << " --households " << households
          << " --bins " << bins << " --seed " << seed << (exclude_spread ? " --exclude-spread" : "")
          << "\non " << pairs.size() << " pairs of train-split objects in generated paper-mode "
          << "households (docs/estimator.md).\nraw: similarity knots; surface / room: sim' there "
          << "(P(same) = sim' + (1 - sim') / n); pairs: per knot.";
      coco::core::WriteFileAtomic(out, m.ToYaml(hdr.str()));
      std::cerr << "coco_fit_colocation: wrote " << out << "\n";
    }
    if (!csv.empty()) {
      coco::core::WriteFileAtomic(csv, coco::colocation_fit::ColocationCsv(m, pairs, bins));
      std::cerr << "coco_fit_colocation: wrote " << csv << "\n";
    }
    if (gateway) {
      const auto st = gateway->stats();
      std::cerr << "coco_fit_colocation: LLM " << st.http_calls << " HTTP calls, " << st.cache_hits
                << " cache hits\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_fit_colocation: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
