// coco_episode_run: one episode in-process (no LCM) on a layout with ground truth, printing
// the same narration and final line as the LCM demo. Used by the in-process/multi-process
// equivalence test and handy for debugging a household.
//
//   coco_episode_run --layout config/scenarios/hsr_apartment.yaml --method mcqa_comodel
#include <CLI/CLI.hpp>

#include <spdlog/spdlog.h>
#include "coco/core/cli.h"

#include <iostream>

#include "coco/core/util.h"
#include "coco/executor/narrator.h"
#include "coco/llm/gateway.h"
#include "coco/stack/in_process.h"

int main(int argc, char** argv) {
  CLI::App app{"coco_episode_run: one fetch episode in-process"};
  std::string layout, method = "mcqa_comodel", log_level = "warn";
  int replan_limit = 0;
  coco::core::ConfigOptions copts;
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--layout", layout, "layout with ground-truth objects")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--method", method, "estimator method");
  app.add_option("--replan-limit", replan_limit, "override executor.replan_limit");
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    coco::core::InitLogging("coco_episode_run", log_level);
    const auto cfg = coco::stack::StackConfig::Load(copts.files);
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    const coco::core::Household truth = coco::core::LoadLayout(layout);
    coco::llm::Gateway gateway(cfg.llm);
    coco::stack::InProcessOptions opt;
    opt.method = method;
    opt.replan_limit = replan_limit;
    opt.on_event = [](const std::string& e) { std::cout << "  " << e << std::endl; };
    const auto result =
        coco::stack::RunInProcess(truth, cfg, opt, coco::stack::GatewayAnswers(&gateway));
    coco::executor::Narrator narrator(truth.task.target, "", &std::cout);
    narrator.OnFinished(result.report);
    return result.report.success ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "coco_episode_run: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
