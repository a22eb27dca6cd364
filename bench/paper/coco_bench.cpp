// coco_bench: the paper's large-scale simulation benchmark (Sec. IV-A). Generates households
// from the Housekeep annotations, runs every method on each in-process (the same libraries
// the nodes run), appends one row per episode to <out>/episodes.csv (resumable), and writes
// summary.md (Tables II and III), summary.csv and paired.csv (their numbers), and the figures
// (drawn from those CSV files by scripts/plots/coco_plots.py).
//
//   coco_bench --housekeep ../shared/housekeep/housekeep_rankings.csv --out results/ --jobs 2
//   coco_bench merge results/shard0 results/shard1 --out results/all
//   coco_bench --scenario config/scenarios/hsr_apartment.yaml --methods baseline,mcqa_comodel
//
// See docs/evaluation.md.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "coco/bench/bench.h"
#include "coco/bench/runner.h"
#include "coco/core/cli.h"
#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/generator/generator.h"
#include "coco/llm/calibration.h"
#include "coco/llm/gateway.h"
#include "coco/stack/in_process.h"

using namespace coco::bench;

int main(int argc, char** argv) {
  CLI::App app{"coco_bench: the paper's benchmark (Sec. IV-A, Tables II-III)"};
  app.fallthrough();
  SweepOptions o;
  std::string housekeep, splits, layouts_s, methods_s = "all", shard_s, scenario,
                                            log_level = "error", memory_s,
                                            bench_config = "config/bench.yaml";
  BenchSettings bench;
  app.add_option("--housekeep", housekeep, "housekeep_rankings.csv (required to run a sweep)");
  app.add_option("--splits", splits, "Housekeep splits.yaml (overrides generator.splits_yaml)");
  std::string similarity_transform, prior_source;
  app.add_option("--prior-source", prior_source,
                 "override prior.source (e.g. model: the model's answer as it is, the paper's)")
      ->check(CLI::IsMember({"model", "base_rate", "model_x_base_rate", "calibrated"}));
  app.add_option("--similarity-transform", similarity_transform,
                 "override estimator.similarity_transform (e.g. affine_clamp: the paper's)")
      ->check(CLI::IsMember({"identity", "affine_clamp", "calibrated"}));
  coco::core::ConfigOptions copts;
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--bench-config", bench_config,
                 "the overlay for generated households, stacked after the first --config file "
                 "(default config/bench.yaml; '' = none)");
  app.add_option("--annotation-colocation-map", bench.annotation_colocation_map,
                 "human_comodel's co-location map on generated households");
  app.add_option("--layouts", layouts_s, "comma list (default: all six)");
  app.add_option("--methods", methods_s, "comma list or 'all'");
  app.add_option("--problems", o.problems, "households per layout")->check(coco::core::AtLeast(1));
  app.add_option("--seed", o.seed, "base seed; household i of layout L: DeriveSeed(seed, \"L:i\")");
  app.add_option("--out", o.out, "output directory");
  app.add_option("--jobs", o.jobs, "worker threads")->check(coco::core::AtLeast(1));
  app.add_option("--max-fallbacks", o.max_fallbacks,
                 "stop with exit 1 once the LLM gateway has given more than N fallback answers "
                 "(server down, no cached reply); default 0: a fallback is never a result; -1 = "
                 "no limit")
      ->check(coco::core::AtLeast(-1));
  app.add_option("--shard", shard_s, "i/N: run only episodes with index % N == i");
  app.add_option("--household", o.only_households,
                 "only these household seeds (column household_seed of episodes.csv; repeatable): "
                 "rerun one row, e.g. with --log-level info");
  app.add_flag("--adversarial", o.adversarial,
               "uniform object placements (Fig. 6); with --move-prob also uniform moves");
  app.add_option("--tasks-per-household", o.living.tasks,
                 "living in a home: K tasks in sequence per household (default 1: the paper's "
                 "single task); people move things between them (--move-prob)")
      ->check(coco::core::AtLeast(1));
  app.add_option("--move-prob", o.living.move_prob,
                 "between two tasks each object moves with this probability (default 0)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--between-tasks-s", o.living.between_tasks_s,
                 "simulated time between two tasks [s] (default 3600)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--coverage-calibration", o.coverage_calibration,
               "living runs: tally every look's objects by the memory's coverage of their cell "
               "against the simulated detector into OUT/coverage_calibration.csv "
               "(estimator.memory.coverage_full is read from it)");
  app.add_option("--memory", memory_s,
                 "the estimator's household memory: on, off or both (paired rows; living runs "
                 "default to both, single tasks to off)")
      ->check(CLI::IsMember({"on", "off", "both"}));
  std::string target_split, fit_calibration;
  app.add_option("--variant", o.variant,
                 "label the rows METHOD@LABEL (e.g. a second config: --config config/standin.yaml "
                 "--variant standin_q1); labels starting with 'standin' are references, and a "
                 "stand-in config needs one");
  app.add_option("--target-split", target_split,
                 "override generator.target_split (val: choose and fit; test: report)")
      ->check(CLI::IsMember({"train", "val", "test", "all"}));
  app.add_option("--fit-calibration", fit_calibration,
                 "no episodes: fit the configured model's prior calibration on households of "
                 "--target-split (default val) and write it to this YAML file");
  bool prior_ranks = false;
  app.add_flag("--prior-ranks", prior_ranks,
               "no episodes: the rank of the true surface in each method's initial belief "
               "(idealised looks), a table on stdout");
  app.add_option("--export-tasks", o.export_tasks,
                 "write every plan request's task as PDDL into DIR/<layout>/<seed>/<method>/ "
                 "(planner.export_dir; bench/planner_anchor/)");
  app.add_option("--replan-limit", o.replan_limit, "override executor.replan_limit (<= 0: config)");
  app.add_option("--scenario", scenario, "run one layout with ground truth and print detects")
      ->check(CLI::ExistingFile);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  auto* merge = app.add_subcommand("merge", "join shard outputs (DIR/episodes.csv) into --out");
  std::vector<std::string> merge_dirs;
  merge->add_option("dirs", merge_dirs, "shard output directories")->required();
  bool no_figures = false;
  merge->add_flag("--no-figures", no_figures, "the summaries only, no figures");
  COCO_CLI_PARSE(app, argc, argv);

  try {
    coco::core::InitLogging("coco_bench", log_level);
    o.methods = ParseMethods(methods_s);
    o.layouts = layouts_s.empty() ? kAllLayouts : coco::core::SplitList(layouts_s);
    for (const auto& l : o.layouts) coco::generator::LayoutSpec::Parse(l);  // validate early
    // Generated households (every mode but --scenario and merge): config/bench.yaml after the
    // first file, so later overlays (a stand-in, a robot) can still change what it sets.
    std::vector<std::string> files = copts.files;
    if (scenario.empty() && !bench_config.empty() &&
        std::find(files.begin(), files.end(), bench_config) == files.end())
      files.insert(files.begin() + 1, bench_config);
    if (*merge)
      return MergeRuns(
          merge_dirs, o.out, layouts_s.empty() ? std::vector<std::string>{} : o.layouts,
          methods_s == "all" ? std::vector<std::string>{} : o.methods, o.adversarial, !no_figures);

    auto cfg = coco::stack::StackConfig::Load(files);
    if (copts.print) {  // what the stack and the generator read, before the flags' overrides
      coco::generator::GeneratorConfig g;
      auto root = coco::core::ConfigReader::FromFiles(files);
      coco::core::ReadSection(root, "generator", &g);
      coco::core::ConfigOptions stacked = copts;
      stacked.files = files;
      coco::core::PrintConfigIfAsked(stacked);
      return 0;
    }
    if (!similarity_transform.empty()) cfg.estimator.similarity_transform = similarity_transform;
    if (!prior_source.empty()) {
      cfg.prior.source = prior_source;
      cfg.Share();
    }
    std::string config;
    for (const auto& f : files) config += (config.empty() ? "" : " + ") + f;
    const bool asks = std::any_of(o.methods.begin(), o.methods.end(), AsksCompletionsModel);
    if (IsStandinLlm(cfg.llm.model) && asks && o.variant.rfind("standin", 0) != 0 &&
        scenario.empty() && fit_calibration.empty() && !prior_ranks)
      throw std::invalid_argument(
          config + ": llm.model '" + cfg.llm.model +
          "' is the stand-in for a hosted model (the "
          "annotators behind the OpenAI API: a reference, never a result): give --variant "
          "standin_<label> so that its rows say so");
    if (scenario.empty()) {
      if (housekeep.empty()) throw std::invalid_argument("--housekeep PATH is required");
      if (o.out.empty() && !prior_ranks && fit_calibration.empty())
        throw std::invalid_argument("--out DIR is required");
    }
    if (!shard_s.empty()) {
      if (std::sscanf(shard_s.c_str(), "%d/%d", &o.shard_i, &o.shard_n) != 2 || o.shard_n < 1 ||
          o.shard_i < 0 || o.shard_i >= o.shard_n)
        throw std::invalid_argument("--shard '" + shard_s + "': expected i/N with 0 <= i < N");
    }
    o.living.adversarial = o.adversarial;
    if (memory_s.empty()) memory_s = o.living.tasks > 1 ? "both" : "off";
    o.memory =
        memory_s == "both" ? std::vector<bool>{false, true} : std::vector<bool>{memory_s == "on"};
    if (o.coverage_calibration && (o.living.tasks == 1 || memory_s == "off"))
      throw std::invalid_argument(
          "--coverage-calibration: the memory's coverage needs a living run with the memory on "
          "(--tasks-per-household K > 1, --memory on or both)");
    if (o.living.tasks == 1 && o.living.move_prob > 0.0)
      throw std::invalid_argument(
          "--move-prob: people move things between tasks; give "
          "--tasks-per-household K > 1");
    coco::generator::GeneratorConfig gcfg;
    {
      auto root = coco::core::ConfigReader::FromFiles(files);
      coco::core::ReadSection(root, "generator", &gcfg);
    }
    if (!fit_calibration.empty() && target_split.empty()) target_split = "val";
    if (!fit_calibration.empty() && !coco::llm::IsFitSplit(target_split))
      throw std::invalid_argument("--fit-calibration: --target-split " + target_split +
                                  ": fit on val (or train) households, never on test or all "
                                  "(which holds the test objects that are reported)");
    if (!target_split.empty()) gcfg.target_split = target_split;
    if (o.variant.find_first_of("@, ") != std::string::npos)
      throw std::invalid_argument("--variant '" + o.variant + "': no '@', ',' or spaces");
    if (!housekeep.empty()) gcfg.housekeep_csv = housekeep;
    if (!splits.empty()) gcfg.splits_yaml = splits;
    const bool human = std::any_of(o.methods.begin(), o.methods.end(), [](const std::string& m) {
      return m == "human_prior" || m == "human_comodel";
    });
    if (!scenario.empty()) {
      // A scenario has its own ground truth: the Housekeep model only for the human
      // references (generator.housekeep_csv unless --housekeep); no splits needed.
      if (!human)
        return Scenario(scenario, cfg, o.methods, o.replan_limit, nullptr, gcfg, o.out,
                        o.max_fallbacks);
      const auto scenario_model = coco::generator::PlacementModel::Load(
          gcfg.housekeep_csv, coco::generator::ParseNormalisation(gcfg.normalisation),
          coco::generator::ParseIncorrectOrder(gcfg.incorrect_rank1));
      return Scenario(scenario, cfg, o.methods, o.replan_limit, &scenario_model, gcfg, o.out,
                      o.max_fallbacks);
    }
    cfg.llm.Validate();
    const auto data = coco::generator::LoadGeneratorData(gcfg);
    if (!fit_calibration.empty()) {
      std::string command = "coco_bench";
      for (int a = 1; a < argc; ++a) command += std::string(" ") + argv[a];
      return FitCalibration(cfg, data, gcfg, o.layouts, o.problems, o.seed, fit_calibration,
                            command);
    }
    if (prior_ranks)
      return PriorRanks(cfg, data, gcfg, o.layouts, o.methods, o.problems, o.seed, o.adversarial,
                        o.max_fallbacks);
    return RunSweep(o, cfg, data, gcfg, bench);
  } catch (const std::exception& e) {
    std::cerr << "coco_bench: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
