// coco_bench --scenario: every method on one layout with ground truth; the detects in the
// paper's listing form (Appendix "Real World Experiment Analysis") on stdout.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "coco/bench/runner.h"
#include "coco/core/cli.h"
#include "coco/llm/gateway.h"

namespace coco::bench {

namespace fs = std::filesystem;

int Scenario(const std::string& path, const coco::stack::StackConfig& cfg,
             const std::vector<std::string>& methods, int replan_limit,
             const coco::generator::PlacementModel* model,
             const coco::generator::GeneratorConfig& gcfg, const std::string& out,
             int64_t max_fallbacks) {
  const coco::core::Household truth = coco::core::LoadLayout(path);
  coco::llm::Gateway gateway(cfg.llm);
  std::unique_ptr<EpisodeWriter> writer;
  if (!out.empty()) {
    fs::create_directories(out);
    writer = std::make_unique<EpisodeWriter>(out + "/episodes.csv");
  }
  for (const auto& m : methods) {
    Job job{fs::path(path).stem().string(), 0, cfg.seed, m, m};
    std::vector<coco::core::DetectRecord> detects;
    const EpisodeRow r =
        RunOne(truth, cfg, job, replan_limit, &gateway, model, nullptr, gcfg, nullptr, &detects);
    std::cout << coco::bench::DisplayName(m) << ":\n";
    for (size_t i = 0; i < detects.size(); ++i) {
      const auto& d = detects[i];
      std::cout << "detect ?" << d.object << " ?" << d.surface << " ?" << d.room << " (" << i + 1
                << ")" << (d.found ? "" : "  -- not found") << "\n";
    }
    std::cout << "Num of Replan: " << r.replans << (r.success ? "" : "  (FAILED)") << "\n";
    char time[160];
    std::snprintf(time, sizeof(time),
                  "Time: %.1f s (planning %.2f s wall + execution %.1f s simulated)\n\n",
                  r.time_s(), r.planning_s, r.execution_s);
    std::cout << time;
    if (r.fallbacks > 0)
      std::cerr << "coco_bench: " << m << ": " << r.fallbacks << " LLM fallback replies\n";
    if (max_fallbacks >= 0 && gateway.stats().fallbacks > max_fallbacks) {
      std::cerr << "coco_bench: --scenario: more than --max-fallbacks " << max_fallbacks
                << " LLM fallback answers (the model servers at " << cfg.llm.completions_base_url
                << " and " << cfg.llm.embeddings_base_url << " did not answer)\n";
      return coco::core::kExitFailed;
    }
    if (writer) writer->Append(r);
  }
  if (writer) std::cerr << "coco_bench: rows in " << out << "/episodes.csv\n";
  return 0;
}

}  // namespace coco::bench
