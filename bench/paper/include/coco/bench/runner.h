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

class CoverageCalibration;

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

/// What coco_bench adds on generated households beyond config/bench.yaml: the human_comodel
/// reference's co-location map (fitted for the annotations' similarity, coco_fit_colocation
/// --source annotation; the methods use estimator.colocation_map).
struct BenchSettings {
  std::string annotation_colocation_map = "config/colocation/housekeep_annotation.yaml";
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

/// The stack config of a job: the household's seed, human_comodel's co-location map on
/// generated households (`bench` non-null), the memory switch.
stack::StackConfig JobConfig(const stack::StackConfig& base, const Job& job,
                             const BenchSettings* bench);
/// Answers that count the fallbacks in `fallbacks`; an LGBU query the gateway refused gets
/// the fallback's uniform answer (counted).
stack::AnswerFn CountedAnswers(stack::AnswerFn inner, std::shared_ptr<int> fallbacks);
/// The episodes.csv row of a finished episode; `asked_model`: the completions model answered
/// some of its questions (the row's llm column names it, else it is empty).
EpisodeRow RowOf(const Job& job, const stack::StackConfig& cfg, const stack::InProcessResult& res,
                 int fallbacks, bool asked_model);

/// Who answers a method's LLM queries: the gateway, with the references' priors (and
/// human_comodel's similarity) answered by this tool. `asked_model` (optional) is set when a
/// question went to the gateway's completions model (priors, LGBU, toggles).
stack::AnswerFn AnswersFor(const std::string& method, const core::Household& truth,
                           llm::Gateway* gateway, const generator::PlacementModel* model,
                           const generator::ObjectSplits* splits,
                           const generator::GeneratorConfig& gcfg, bool room_from_surfaces,
                           std::shared_ptr<bool> asked_model = nullptr);
/// Whether a benchmark method asks the completions model (MCQA priors or LGBU); the others
/// ask at most the embedding model (co-location) or nothing.
bool AsksCompletionsModel(const std::string& method);

/// One episode of `job` on `truth` (a generated household when `bench` is given, else a
/// scenario: the config as it is). `detects` (optional) receives the detect records.
EpisodeRow RunOne(const core::Household& truth, const stack::StackConfig& base, const Job& job,
                  int replan_limit, llm::Gateway* gateway, const generator::PlacementModel* model,
                  const generator::ObjectSplits* splits, const generator::GeneratorConfig& gcfg,
                  const BenchSettings* bench, std::vector<core::DetectRecord>* detects = nullptr);

//// Living in a home (coco_bench --tasks-per-household): what happens between the tasks.
struct LivingOptions {
  int tasks = 1;                    ///< K tasks per household
  double move_prob = 0.0;           ///< P(a person moves each object) between two tasks
  double between_tasks_s = 3600.0;  ///< the simulated clock advances this much between tasks [s]
  bool adversarial = false;         ///< moves (and placements) uniform over surfaces
  /// Every look of every task is tallied here (coco_bench --coverage-calibration); may be null.
  CoverageCalibration* calibration = nullptr;
};
/// The rate at which MovePeople moves an object, as the memory's per-hour rate:
/// -ln(1 - move_prob) per between_tasks_s (0 for move_prob 0, infinity for 1) [1/h]. The
/// tasks' own durations are not in it (nobody moves things during a task), so a memory that
/// learns perfectly reads a little less (by the tasks' share of the clock).
double TrueMoveRatePerHour(const LivingOptions& o);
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
/// How many times KeepFindable puts a hidden target down again before giving up.
inline constexpr int kFindableAttempts = 20;
/// Before task `task_index`: while no view the robot can take finds `target`
/// (sim::Simulator::Findable: people put it behind other things), a person puts it down again
/// as MovePeople would. Returns how many times (0: it was findable), or -1 (with a warning)
/// if it is still hidden after kFindableAttempts.
int KeepFindable(sim::Simulator* sim, const std::string& target,
                 const generator::PlacementModel& model, const generator::GeneratorConfig& gcfg,
                 const LivingOptions& o, uint64_t seed, int task_index);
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
  int problems = 50;  ///< households per layout
  uint64_t seed = 1;  ///< household i of layout L: DeriveSeed(seed, "L:i")
  int jobs = 1;       ///< worker threads
  int shard_i = 0, shard_n = 1;
  std::vector<uint64_t> only_households;  ///< empty: all
  bool adversarial = false;
  std::string variant;   ///< rows METHOD@VARIANT
  int replan_limit = 0;  ///< <= 0: executor.replan_limit
  /// Stop (exit 1) once the gateway gave more than this many fallbacks; -1 = no limit.
  int64_t max_fallbacks = 0;
  std::string out;  ///< output folder (episodes.csv, summaries, figures)
  LivingOptions living;
  std::vector<bool> memory = {false};  ///< memory modes to run (living: --memory)
  /// --export-tasks: every plan request of every episode writes the task it searched as PDDL
  /// into export_tasks/<layout>/<household seed>/<method>/ (planner.export_dir).
  std::string export_tasks;
  /// --coverage-calibration: living runs write out/coverage_calibration.csv (the detector
  /// against the memory's cell coverage; coco/bench/coverage_calibration.h).
  bool coverage_calibration = false;
};
/// Runs the sweep's missing episodes (resumable: rows already in out/episodes.csv are kept),
/// then writes the summaries. Exit status as coco_bench's.
int RunSweep(const SweepOptions& o, const stack::StackConfig& cfg,
             const generator::GeneratorData& data, const generator::GeneratorConfig& gcfg,
             const BenchSettings& bench);
/// coco_bench merge: appends the rows of dirs/episodes.csv missing from out/episodes.csv.
/// `figures` false: the summaries only (scripts/docs/gen_docs.py reads them).
int MergeRuns(const std::vector<std::string>& dirs, const std::string& out,
              const std::vector<std::string>& layouts, const std::vector<std::string>& methods,
              bool adversarial, bool figures = true);

/// summary.csv, paired.csv, summary.md (living runs: also living.csv, living.md) of `rows`
/// in `out`, then (`figures`) the figures (scripts/plots). Empty layouts / methods: those
/// present in the rows, in table order.
void WriteSummary(const std::string& out, const std::vector<EpisodeRow>& rows,
                  std::vector<std::string> layouts, std::vector<std::string> methods,
                  bool adversarial, bool figures = true);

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
