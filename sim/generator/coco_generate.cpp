// coco_generate: writes one Housekeep-sampled household layout (YAML, core::SaveLayout).
//
//   coco_generate --housekeep ../shared/housekeep/housekeep_rankings.csv --layout 6r12s
//                 --seed 3 --out build/layouts/6r12s_3.yaml [--adversarial] [--config FILE]
//                 [--splits ../shared/housekeep/splits.yaml]
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <iostream>

#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/generator/generator.h"

int main(int argc, char** argv) {
  CLI::App app{"Generate a household layout from the Housekeep annotations"};
  std::string housekeep, splits, layout = "6r12s", out;
  uint64_t seed = 1;
  bool adversarial = false;
  coco::core::ConfigOptions copts;  // the generator: section (none: the defaults)
  copts.files.clear();
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--housekeep", housekeep, "housekeep_rankings.csv (overrides the config)");
  app.add_option("--splits", splits, "Housekeep splits.yaml (overrides generator.splits_yaml)");
  app.add_option("--layout", layout, "4r8s, 4r16s, 6r12s, 6r24s, 8r16s or 8r32s");
  app.add_option("--seed", seed, "household seed (household_seed of episodes.csv, up to 2^64-1)");
  app.add_option("--out", out, "output layout YAML")->required();
  app.add_flag("--adversarial", adversarial, "place objects uniformly over surfaces");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_generate");
    coco::generator::GeneratorConfig cfg;
    {
      auto root = coco::core::ConfigReader::FromFiles(copts.files);
      coco::core::ReadSection(root, "generator", &cfg);
    }
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    if (!housekeep.empty()) cfg.housekeep_csv = housekeep;
    if (!splits.empty()) cfg.splits_yaml = splits;
    const auto spec = coco::generator::LayoutSpec::Parse(layout);
    const auto data = coco::generator::LoadGeneratorData(cfg);
    const auto h =
        coco::generator::Generate(data.model, data.Splits(), cfg, spec, seed, adversarial);
    coco::core::SaveLayout(h, out);
    spdlog::info("wrote {} ({} rooms, {} surfaces, {} obstacles, {} objects; task {} -> {})", out,
                 h.rooms.size(), h.surfaces.size(), h.obstacles.size(), h.objects.size(),
                 h.task.target, h.task.goal_surface);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_generate: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
