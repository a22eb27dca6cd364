// What coco_bench runs, apart from its command line (coco_bench.cpp): the methods and who
// answers their LLM queries (answers.cpp), one in-process episode per job (run.cpp), the
// summary files and figures (report.cpp), the tools that run no episodes (offline.cpp) and
// the scenario listing (scenario.cpp). docs/evaluation.md.
#pragma once

#include <unistd.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "coco/bench/bench.h"
#include "coco/core/config.h"
#include "coco/core/household.h"
#include "coco/generator/generator.h"
#include "coco/stack/in_process.h"

namespace coco::llm {
class Gateway;
}

namespace coco::bench {

extern const std::vector<std::string> kAllLayouts;
/// The paper's table order, then the references. The estimator's own oracle / human_prior
/// (PriorSource::kGiven) are not usable in-process (Session refuses given priors), so the
/// references run as the MCQA path (human_comodel: MCQA with Co-Model) with the prior queries
/// (human_comodel: also the similarity queries) answered by this tool.
extern const std::vector<std::string> kAllMethods;

/// The estimator method a benchmark method runs as (references: the LLM path they answer).
std::string RunsAs(const std::string& method);
/// "all" or a comma list; throws listing the valid names.
std::vector<std::string> ParseMethods(const std::string& s);

// The `bench:` section of the config: what coco_bench changes for generated households.
// Their co-location statistics are measured (coco_fit_colocation on households of train
// objects), so the benchmark uses the fitted map; the deployment default of the estimator
// (estimator.similarity_transform) stays the paper's transform (docs/estimator.md).
struct BenchSettings {
  std::string similarity_transform = "calibrated";  ///< for generated households
  std::string colocation_map = "config/colocation/housekeep_name.yaml";  ///< the methods' source
  /// human_comodel's source is the annotations: its own map.
  std::string annotation_colocation_map = "config/colocation/housekeep_annotation.yaml";
  /// llm.prior_source on generated households; calibrated uses llm.bench_prior_calibration
  /// (the model's calibration fitted on val households: coco_bench --fit-calibration). In
  /// paper mode every surface holds objects_per_surface objects, so a popular receptacle
  /// holds any one object less often: the fit divides by the base rate (docs/priors.md).
  std::string prior_source = "calibrated";
  /// planner.detect_cost_scale (c_a) there. The deployment's c_a is set on the apartment,
  /// where a look in the wrong room costs a 5 m drive each way; on generated households c_a
  /// measured insensitive on val within noise (docs/planner.md), and the sweep ran with 4.
  double detect_cost_scale = 4.0;
  /// estimator.prior_room_from_surfaces there: the surface answer over the household's
  /// surfaces carries which room (docs/priors.md).
  bool prior_room_from_surfaces = true;
  void Read(core::ConfigReader& r) {
    r.Get("prior_room_from_surfaces", &prior_room_from_surfaces);
    r.Get("detect_cost_scale", &detect_cost_scale, core::Range::Positive());
    r.GetChoice("prior_source", &prior_source,
                {"model", "base_rate", "model_x_base_rate", "calibrated"});
    r.GetChoice("similarity_transform", &similarity_transform,
                {"identity", "affine_clamp", "calibrated"});
    r.Get("colocation_map", &colocation_map);
    r.Get("annotation_colocation_map", &annotation_colocation_map);
  }
};

struct Job {
  std::string layout;
  int index = 0;
  uint64_t seed = 0;
  std::string method;
  std::string label;    ///< the row's method column: method, or method@variant (--variant)
  bool memory = false;  ///< estimator.memory.enabled (living in a home; single tasks: off)
  /// planner.export_dir of the episode ("" = the config's): coco_bench --export-tasks gives
  /// each episode DIR/<layout>/<household seed>/<method>.
  std::string export_dir = "";
};

/// The stack config of a job: the household's seed, the bench section's co-location on
/// generated households (`bench` non-null), the memory switch.
stack::StackConfig JobConfig(const stack::StackConfig& base, const Job& job,
                             const BenchSettings* bench);
/// Answers that count the fallbacks in `fallbacks`; an LGBU query the gateway refused gets
/// the fallback's uniform answer (counted).
stack::AnswerFn CountedAnswers(stack::AnswerFn inner, std::shared_ptr<int> fallbacks);
/// The episodes.csv row of a finished episode.
EpisodeRow RowOf(const Job& job, const stack::StackConfig& cfg, const stack::InProcessResult& res,
                 int fallbacks);

/// Who answers a method's LLM queries: the gateway, with the references' priors (and
/// human_comodel's similarity) answered by this tool.
stack::AnswerFn AnswersFor(const std::string& method, const core::Household& truth,
                           llm::Gateway* gateway, const generator::PlacementModel* model,
                           const generator::ObjectSplits* splits,
                           const generator::GeneratorConfig& gcfg, bool room_from_surfaces);

/// One episode of `job` on `truth` (a generated household when `bench` is given, else a
/// scenario: the config as it is). `detects` (optional) receives the detect records.
EpisodeRow RunOne(const core::Household& truth, const stack::StackConfig& base, const Job& job,
                  int replan_limit, llm::Gateway* gateway, const generator::PlacementModel* model,
                  const generator::ObjectSplits* splits, const generator::GeneratorConfig& gcfg,
                  const BenchSettings* bench, std::vector<core::DetectRecord>* detects = nullptr);

//// Living in a home (coco_bench --tasks-per-household): what happens between the tasks.
struct LivingOptions {
  int tasks = 1;                ///< K tasks per household
  double move_prob = 0.0;       ///< P(a person moves each object) between two tasks
  double between_tasks_s = 3600.0;  ///< the simulated clock advances this much between tasks [s]
  bool adversarial = false;     ///< moves (and placements) uniform over surfaces
};
/// The K task objects of a household: its own task's target first, then K - 1 classes of
/// generator.target_split placed exactly once, drawn without repeats (seeded by `seed`).
/// Empty if the household has fewer.
std::vector<std::string> LivingTargets(const core::Household& truth, int tasks,
                                       const generator::ObjectSplits* splits,
                                       const generator::GeneratorConfig& gcfg, uint64_t seed);
/// People move things between tasks: each object not in the gripper moves with probability
/// `move_prob` to a surface drawn from the generator's placement distribution (uniform if
/// adversarial), at a point PlaceOnSurface draws; every draw is seeded by (seed, task, object)
/// alone, so every method meets the same moves. Returns the classes moved.
std::set<std::string> MovePeople(sim::Simulator* sim, const generator::PlacementModel& model,
                                 const generator::GeneratorConfig& gcfg, const LivingOptions& o,
                                 uint64_t seed, int task_index);
/// The K tasks of one household for `job` (one row per task, task_index 1..K): one
/// stack::HouseholdRun; between tasks the clock advances and people move things.
std::vector<EpisodeRow> RunHousehold(const core::Household& truth, const stack::StackConfig& base,
                                     const Job& job, const LivingOptions& living,
                                     const std::vector<std::string>& targets, int replan_limit,
                                     llm::Gateway* gateway, const generator::PlacementModel& model,
                                     const generator::ObjectSplits* splits,
                                     const generator::GeneratorConfig& gcfg,
                                     const BenchSettings* bench);

// Progress on stderr: \r updates on a terminal, otherwise a line per 10% and at least one a
/// minute (LGBU episodes with a cold cache can take minutes each).
class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(isatty(2) != 0), start_(Clock::now()) {}
  void Done();

 private:
  using Clock = std::chrono::steady_clock;
  std::mutex mu_;
  int total_, done_ = 0, last_decile_ = 0;
  Clock::time_point last_line_ = Clock::now();
  bool tty_;
  Clock::time_point start_;
};

/// A sweep: layouts x households x methods (x memory modes), in that order (shards
/// interleave), each a single episode or, with living.tasks > 1, a household's K tasks.
struct SweepOptions {
  std::vector<std::string> layouts, methods;
  int problems = 50;       ///< households per layout
  uint64_t seed = 1;       ///< household i of layout L: DeriveSeed(seed, "L:i")
  int jobs = 1;            ///< worker threads
  int shard_i = 0, shard_n = 1;
  std::vector<uint64_t> only_households;  ///< empty: all
  bool adversarial = false;
  std::string variant;     ///< rows METHOD@VARIANT
  int replan_limit = 0;    ///< <= 0: executor.replan_limit
  /// Stop (exit 1) once the gateway gave more than this many fallbacks; -1 = no limit.
  int64_t max_fallbacks = 0;
  std::string out;         ///< output folder (episodes.csv, summaries, figures)
  LivingOptions living;
  std::vector<bool> memory = {false};  ///< memory modes to run (living: --memory)
  /// --export-tasks: every plan request of every episode writes the task it searched as PDDL
  /// into export_tasks/<layout>/<household seed>/<method>/ (planner.export_dir).
  std::string export_tasks;
};
/// Runs the sweep's missing episodes (resumable: rows already in out/episodes.csv are kept),
/// then writes the summaries. Exit status as coco_bench's.
int RunSweep(const SweepOptions& o, const stack::StackConfig& cfg,
             const generator::GeneratorData& data, const generator::GeneratorConfig& gcfg,
             const BenchSettings& bench);
/// coco_bench merge: appends the rows of dirs/episodes.csv missing from out/episodes.csv.
int MergeRuns(const std::vector<std::string>& dirs, const std::string& out,
              const std::vector<std::string>& layouts, const std::vector<std::string>& methods,
              bool adversarial);

/// summary.csv, paired.csv, summary.md of `rows` in `out`, then the figures (scripts/plots).
/// Empty layouts / methods: those present in the rows, in table order.
void WriteSummary(const std::string& out, const std::vector<EpisodeRow>& rows,
                  std::vector<std::string> layouts, std::vector<std::string> methods,
                  bool adversarial);

/// --prior-ranks (no episodes): the idealised looks of each method's initial belief.
int PriorRanks(const stack::StackConfig& cfg, const generator::GeneratorData& data,
               const generator::GeneratorConfig& gcfg, const std::vector<std::string>& layouts,
               const std::vector<std::string>& methods, int problems, uint64_t seed,
               bool adversarial, int64_t max_fallbacks);
/// --fit-calibration (no episodes): the configured model's prior calibration, written to `out`.
int FitCalibration(const stack::StackConfig& cfg, const generator::GeneratorData& data,
                   const generator::GeneratorConfig& gcfg, const std::vector<std::string>& layouts,
                   int problems, uint64_t seed, const std::string& out, const std::string& command);
/// --scenario: every method on one layout with ground truth, its detects, replans and
/// cumulative planning + execution time on stdout; the rows in out/episodes.csv if `out`.
int Scenario(const std::string& path, const stack::StackConfig& cfg,
             const std::vector<std::string>& methods, int replan_limit,
             const generator::PlacementModel* model, const generator::GeneratorConfig& gcfg,
             const std::string& out, int64_t max_fallbacks);

}  // namespace coco::bench
