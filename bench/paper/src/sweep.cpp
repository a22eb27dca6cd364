// coco_bench's sweep (the episodes of layouts x households x methods, resumable, on worker
// threads) and merge (shards into one folder).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>
#include <thread>

#include "coco/bench/coverage_calibration.h"
#include "coco/bench/runner.h"
#include "coco/core/cli.h"
#include "coco/core/util.h"
#include "coco/llm/gateway.h"

namespace coco::bench {

namespace fs = std::filesystem;

namespace {

// A household of a living-in-a-home run: the generated one, or (too few target-split classes
// placed once for K tasks) the next of a seeded sequence of re-draws; *seed is the one used.
core::Household LivingHousehold(const generator::GeneratorData& data,
                                const generator::GeneratorConfig& gcfg, const std::string& layout,
                                const LivingOptions& living, uint64_t* seed,
                                std::vector<std::string>* targets) {
  uint64_t s = *seed;
  for (int attempt = 0; attempt < 50; ++attempt) {
    core::Household h =
        generator::Generate(data.model, data.Splits(), gcfg, generator::LayoutSpec::Parse(layout),
                            s, living.adversarial);
    *targets = LivingTargets(h, living.tasks, data.Splits(), gcfg, s);
    if (!targets->empty()) {
      *seed = s;
      return h;
    }
    s = core::DeriveSeed(s, "living:more targets");
  }
  throw std::runtime_error("no household of " + layout + " with " + std::to_string(living.tasks) +
                           " task objects in 50 draws (fewer --tasks-per-household?)");
}

}  // namespace

int RunSweep(const SweepOptions& o, const stack::StackConfig& cfg,
             const generator::GeneratorData& data, const generator::GeneratorConfig& gcfg,
             const BenchSettings& bench) {
  fs::create_directories(o.out);
  const std::string csv = o.out + "/episodes.csv";
  std::set<EpisodeKey> done;
  for (const auto& r : ReadEpisodes(csv)) done.insert(KeyOf(r));
  const bool living = o.living.tasks > 1;
  CoverageCalibration calibration;
  LivingOptions living_opts = o.living;
  if (o.coverage_calibration) living_opts.calibration = &calibration;

  // Episode index: layouts x households x methods x memory modes (shards interleave).
  std::vector<Job> todo;
  int64_t index = 0;
  bool household_found = false;  // some household of the sweep has a --household seed
  for (const auto& l : o.layouts)
    for (int i = 0; i < o.problems; ++i) {
      const uint64_t hs = core::DeriveSeed(o.seed, l + ":" + std::to_string(i));
      const bool listed = std::find(o.only_households.begin(), o.only_households.end(), hs) !=
                          o.only_households.end();
      household_found = household_found || listed;
      const bool wanted = o.only_households.empty() || listed;
      for (const auto& m : o.methods)
        for (const bool mem : o.memory) {
          const bool mine = index++ % o.shard_n == o.shard_i;
          const std::string label = o.variant.empty() ? m : m + "@" + o.variant;
          // Living: the worker checks for the last task's row once it knows the household's
          // seed (a re-drawn household has another); rows already written are not repeated.
          const bool have = !living && done.count({l, hs, label, 1, mem}) > 0;
          const std::string export_dir = o.export_tasks.empty()
                                             ? ""
                                             : o.export_tasks + "/" + l + "/" + std::to_string(hs) +
                                                   "/" + label + (mem ? "+memory" : "");
          if (mine && wanted && !have) todo.push_back({l, i, hs, m, label, mem, export_dir});
        }
    }
  if (!o.only_households.empty() && !household_found)
    throw std::invalid_argument("--household: no household of --layouts with --problems " +
                                std::to_string(o.problems) + " and --seed " +
                                std::to_string(o.seed) + " has that seed");
  std::cerr << "coco_bench: " << todo.size() << (living ? " households" : " episodes")
            << " to run (" << done.size() << " rows already in " << csv << ")\n";

  llm::Gateway gateway(cfg.llm);  // thread-safe; one cache for all workers
  EpisodeWriter writer(csv);
  Progress progress(static_cast<int>(todo.size()));
  std::atomic<size_t> next{0};
  std::atomic<int> errors{0};
  std::atomic<bool> too_many_fallbacks{false};
  std::mutex done_mu;
  auto worker = [&] {
    for (size_t k = next++; k < todo.size() && !too_many_fallbacks; k = next++) {
      Job job = todo[k];
      try {
        std::vector<EpisodeRow> rows;
        if (living) {
          std::vector<std::string> targets;
          const core::Household truth =
              LivingHousehold(data, gcfg, job.layout, o.living, &job.seed, &targets);
          bool all_there;
          {
            std::lock_guard<std::mutex> lock(done_mu);
            all_there =
                done.count({job.layout, job.seed, job.label, o.living.tasks, job.memory}) > 0;
          }
          if (!all_there)
            rows = RunHousehold(truth, cfg, job, living_opts, targets, o.replan_limit, &gateway,
                                data.model, data.Splits(), gcfg, &bench);
        } else {
          const auto truth = generator::Generate(data.model, data.Splits(), gcfg,
                                                 generator::LayoutSpec::Parse(job.layout), job.seed,
                                                 o.adversarial);
          rows.push_back(RunOne(truth, cfg, job, o.replan_limit, &gateway, &data.model,
                                data.Splits(), gcfg, &bench));
        }
        // Past --max-fallbacks the run stops and the episode that crossed it is not written:
        // rows answered by fallbacks look plausible and are not the model's.
        if (o.max_fallbacks >= 0 && gateway.stats().fallbacks > o.max_fallbacks) {
          too_many_fallbacks = true;
          continue;
        }
        std::lock_guard<std::mutex> lock(done_mu);
        for (const auto& r : rows)
          if (done.insert(KeyOf(r)).second) writer.Append(r);
      } catch (const std::exception& e) {
        ++errors;
        spdlog::error("episode {} household {} ({}) {}: {}", job.layout, job.index, job.seed,
                      job.label, e.what());
      }
      progress.Done();
    }
  };
  std::vector<std::thread> threads;
  for (int t = 0; t < o.jobs; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();

  if (too_many_fallbacks) {
    std::cerr << "coco_bench: stopped: " << gateway.stats().fallbacks
              << " LLM fallback answers, more than --max-fallbacks " << o.max_fallbacks
              << ": the model servers at " << cfg.llm.completions_base_url << " and "
              << cfg.llm.embeddings_base_url
              << " did not answer and the cache had no reply (start them: "
                 "modules/llm/model_servers/run_model_servers.sh; or allow fallbacks with "
                 "--max-fallbacks N, -1 = any). Rows written so far are kept; a rerun resumes.\n";
    return core::kExitFailed;
  }
  std::vector<std::string> labels;
  for (const auto& m : o.methods) labels.push_back(o.variant.empty() ? m : m + "@" + o.variant);
  WriteSummary(o.out, ReadEpisodes(csv), o.layouts, labels, o.adversarial);
  if (o.coverage_calibration) {
    const std::string path = o.out + "/coverage_calibration.csv";
    calibration.WriteCsv(path);
    const std::string md = o.out + "/coverage_calibration.md", table = calibration.Table();
    std::ofstream(md) << table;
    std::cerr << "coco_bench: " << path << " and " << md << " (" << calibration.samples()
              << " object-looks of the episodes run now):\n"
              << table;
  }
  const llm::GatewayStats st = gateway.stats();
  std::cerr << "coco_bench: LLM " << st.http_calls << " HTTP calls, " << st.cache_hits
            << " cache hits, " << st.fallbacks << " fallbacks (cache "
            << (cfg.llm.cache_path.empty() ? std::string("off") : cfg.llm.cache_path) << ")\n";
  if (errors > 0) {
    std::cerr << "coco_bench: " << errors << (living ? " households" : " episodes")
              << " failed with an error (not recorded; a rerun retries them)\n";
    return core::kExitFailed;
  }
  return 0;
}

int MergeRuns(const std::vector<std::string>& dirs, const std::string& out,
              const std::vector<std::string>& layouts, const std::vector<std::string>& methods,
              bool adversarial, bool figures) {
  if (out.empty()) throw std::invalid_argument("merge needs --out DIR");
  fs::create_directories(out);
  const std::string path = out + "/episodes.csv";
  std::set<EpisodeKey> have;
  for (const auto& r : ReadEpisodes(path)) have.insert(KeyOf(r));
  EpisodeWriter writer(path);
  int added = 0;
  for (const auto& d : dirs) {
    const std::string p = d + "/episodes.csv";
    if (!fs::exists(p)) throw std::invalid_argument("merge: " + p + " does not exist");
    for (const auto& r : ReadEpisodes(p))
      if (have.insert(KeyOf(r)).second) {
        writer.Append(r);
        ++added;
      }
  }
  const auto rows = ReadEpisodes(path);
  WriteSummary(out, rows, layouts, methods, adversarial, figures);
  std::cerr << "coco_bench merge: " << added << " rows added, " << rows.size() << " in " << path
            << "\n";
  return 0;
}

}  // namespace coco::bench
