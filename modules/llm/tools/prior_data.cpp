// coco_prior_data: derives the file a deployment ships instead of the Housekeep annotations
// (llm.prior_data_file; docs/llm.md "The derived prior data (deployments)"): the base rates
// and the few-shot examples' answers of llm.prior_data_split, from llm.prior_data_csv,
// llm.prior_data_splits and llm.prior_data_normalisation of the config.
//
//   coco_prior_data --config config/coco.yaml --out prior_data.yaml
//
// stdout: one line (what was written); stderr: the log.
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <iostream>

#include "coco/core/util.h"
#include "coco/llm/config.h"
#include "coco/llm/prior_data.h"

int main(int argc, char** argv) {
  CLI::App app{
      "coco_prior_data: derive the prior data file (llm.prior_data_file) from the "
      "Housekeep annotations the config names"};
  std::string out;
  coco::core::ConfigOptions copts;  // llm.prior_data_csv, _splits, _split, _normalisation
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--out", out, "the derived file to write (YAML)")->required();
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_prior_data", "info");
    const coco::llm::LlmConfig cfg = coco::llm::LoadLlmConfig(copts.files);
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    spdlog::info("reading {} (normalisation {}) and split {} of {}", cfg.prior_data_csv,
                 cfg.prior_data_normalisation, cfg.prior_data_split, cfg.prior_data_splits);
    const auto data =
        coco::llm::PriorData::Load(cfg.prior_data_csv, cfg.prior_data_splits, cfg.prior_data_split,
                                   cfg.prior_data_normalisation);
    coco::llm::PriorDataProvenance prov = data->provenance();
    prov.command = "coco_prior_data";
    for (int a = 1; a < argc; ++a) prov.command += std::string(" ") + argv[a];
    data->Save(out, prov);
    // Read back: the file a deployment loads gives what the annotations give.
    coco::llm::PriorData::LoadDerived(out, cfg.prior_data_split, cfg.prior_data_normalisation);
    std::cout << "wrote " << out << ": " << data->objects().size() << " " << cfg.prior_data_split
              << " objects (" << cfg.prior_data_normalisation << ")\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_prior_data: " << e.what() << "\n";
    return coco::core::ExitCodeFor(e);
  }
}
