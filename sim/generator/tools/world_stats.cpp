// coco_world_stats: how much common sense a generated benchmark world carries, per reading of
// the Housekeep scores (docs/simulator.md, "Which normalisation"). For each normalisation and
// layout it generates the benchmark's households (the seeds coco_bench uses) and prints:
//   net_correct   share of placed objects on a receptacle the annotators on balance call
//                 correct (summed score S > 0)
//   looks_uniform / looks_human   expected looks until the target is found in an idealised
//                 search (perfect looks, surfaces visited in prior order): (S + 1) / 2 for the
//                 uniform prior, the true surface's rank under the Human prior (the exact
//                 posterior of the generating process, generator::TargetPosterior)
//   saving        share of the avoidable looks the Human prior saves: 1 - (human - 1) / (uniform -
//   1) classes       distinct classes per household
//
//   coco_world_stats --housekeep ../shared/housekeep/housekeep_rankings.csv
//       --splits ../shared/housekeep/splits.yaml --households 50
//
// stdout: one markdown table; stderr: progress.
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"

#include <algorithm>
#include <iostream>
#include <numeric>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/generator/generator.h"
#include "coco/housekeep/metrics.h"

namespace {

struct Stats {
  double placed = 0, net_correct = 0, looks_uniform = 0, looks_human = 0, classes = 0;
  int households = 0;
  void Add(const Stats& o) {
    placed += o.placed;
    net_correct += o.net_correct;
    looks_uniform += o.looks_uniform;
    looks_human += o.looks_human;
    classes += o.classes;
    households += o.households;
  }
};

}  // namespace

int main(int argc, char** argv) {
  namespace gen = coco::generator;
  CLI::App app{"coco_world_stats: common sense in generated households, per score reading"};
  std::string housekeep, splits, layouts_s = "4r8s,4r16s,6r12s,6r24s,8r16s,8r32s",
                                 norms_s = "absolute,room_minmax,positive,share";
  int households = 50;
  uint64_t seed = 1;
  app.add_option("--housekeep", housekeep, "housekeep_rankings.csv (overrides the config)");
  app.add_option("--splits", splits, "splits.yaml (overrides generator.splits_yaml)");
  coco::core::ConfigOptions copts;  // the generator: section (none: the defaults)
  copts.files.clear();
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--layouts", layouts_s, "comma list");
  app.add_option("--normalisations", norms_s, "comma list of generator.normalisation values");
  app.add_option("--households", households, "per layout")->check(coco::core::AtLeast(1));
  app.add_option("--seed", seed, "base seed (household i of layout L: DeriveSeed(seed, \"L:i\"))");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_world_stats", "warn");
    gen::GeneratorConfig base;
    {
      auto root = coco::core::ConfigReader::FromFiles(copts.files);
      coco::core::ReadSection(root, "generator", &base);
    }
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    if (!housekeep.empty()) base.housekeep_csv = housekeep;
    if (!splits.empty()) base.splits_yaml = splits;
    const auto layouts = coco::core::SplitList(layouts_s);
    std::cout << "| normalisation | layout | net_correct | looks_uniform | looks_human | saving | "
                 "classes |\n|---|---|---|---|---|---|---|\n";
    for (const auto& norm : coco::core::SplitList(norms_s)) {
      gen::GeneratorConfig cfg = base;
      cfg.normalisation = norm;
      gen::ParseNormalisation(norm);  // a clear error for a bad name
      const gen::GeneratorData data = gen::LoadGeneratorData(cfg);
      Stats all;
      auto row = [&](const std::string& name, const Stats& x) {
        const double lu = x.looks_uniform / x.households, lh = x.looks_human / x.households;
        std::printf("| %s | %s | %.3f | %.2f | %.2f | %.2f | %.1f |\n", norm.c_str(), name.c_str(),
                    x.net_correct / x.placed, lu, lh, 1.0 - (lh - 1.0) / (lu - 1.0),
                    x.classes / x.households);
      };
      for (const auto& l : layouts) {
        const auto spec = gen::LayoutSpec::Parse(l);
        Stats st;
        for (int i = 0; i < households; ++i) {
          const uint64_t hs = coco::core::DeriveSeed(seed, l + ":" + std::to_string(i));
          const coco::core::Household h = gen::Generate(data.model, data.Splits(), cfg, spec, hs);
          for (const auto& o : h.objects) {
            const auto& s = h.surfaces[h.SurfaceIndex(o.surface)];
            const auto* e = data.model.Find(h.rooms[h.RoomIndex(s.room)].type, s.type, o.cls);
            st.placed += 1;
            st.net_correct += (e && e->score > 0) ? 1 : 0;
          }
          const std::vector<double> p =
              gen::TargetPosterior(data.model, cfg, h, h.task.target, false, data.Splits());
          const int truth = h.SurfaceIndex(h.objects[h.ObjectIndex(h.task.target)].surface);
          // Ties: the true surface after the others with the same prior (pessimistic).
          st.looks_human += coco::housekeep::SearchLooks(p, truth, 1.0);
          st.looks_uniform += 0.5 * (static_cast<double>(h.surfaces.size()) + 1.0);
          st.classes += static_cast<double>(h.object_classes.size());
          ++st.households;
        }
        all.Add(st);
        row(l, st);
        std::fflush(stdout);
        std::cerr << "coco_world_stats: " << norm << " " << l << " done\n";
      }
      if (layouts.size() > 1) row("all", all);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_world_stats: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
