// The paper's benchmark bookkeeping (Sec. IV-A): one CSV row per episode, resumable, and the
// summary statistics of Tables II and III (paired differences to the best method with 95%
// confidence intervals over households), written as Markdown and as the CSV files the
// plotting program (scripts/plots/coco_plots.py) draws Figs. 3, 4 and 6 from.
#pragma once

#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <vector>

namespace coco::bench {

/// One finished episode (a row of episodes.csv).
struct EpisodeRow {
  std::string layout;           ///< e.g. "6r12s"
  uint64_t household_seed = 0;  ///< DeriveSeed(base seed, layout + ":" + index)
  std::string method;           ///< estimator method name (or "oracle"), @variant if labelled
  bool success = false;
  int replans = 0;
  double planning_s = 0.0;     ///< cumulative planner wall time [s]
  double execution_s = 0.0;    ///< cumulative simulated action time [s]
  int detects = 0;             ///< detect actions executed
  double base_distance = 0.0;  ///< cumulative base path length [m]
  int fallbacks = 0;           ///< LLM replies that were fallbacks (server down, no cache)
  /// The completions model that answered the episode's prior, LGBU or toggle questions:
  /// "MODEL@COMPLETIONS_URL" (llm.model and llm.completions_base_url); empty if none did (a
  /// method without them, or a reference that answers its priors itself). A stand-in model
  /// (IsStandinLlm) makes the row a reference whatever its label.
  std::string llm = {};
  int task_index = 1;       ///< 1..K: the task's place in its household's sequence
  bool memory = false;      ///< the estimator's household memory was on
  std::string target = {};  ///< the task object (class)
  /// The target was seen (or put down by the robot) in an earlier task of this household
  /// and nobody moved it since (living-in-a-home runs; 0 for single tasks).
  bool target_known = false;
  int moves_before_found = 0;  ///< move_base actions before the first detect that saw the target
  /// Living runs with the memory on: the move rate the memory had learned when the task began
  /// (posterior mean and its 5-95 % interval, HouseholdMemory::MoveRate) and the rate at which
  /// the benchmark moved things (-ln(1 - move_prob) per between-tasks interval) [1/h]. NaN
  /// (an empty field) where there is none: memory off, nothing remembered yet, single tasks.
  double move_rate_per_h = std::numeric_limits<double>::quiet_NaN();
  double move_rate_lo_per_h = std::numeric_limits<double>::quiet_NaN();
  double move_rate_hi_per_h = std::numeric_limits<double>::quiet_NaN();
  double true_move_rate_per_h = std::numeric_limits<double>::quiet_NaN();
  double time_s() const { return planning_s + execution_s; }
};

/// The header line of episodes.csv (no newline).
const std::string& CsvHeader();
std::string ToCsvLine(const EpisodeRow& r);
/// Throws std::runtime_error naming path:line for a malformed row or a wrong header. Files
/// with the 10- or 16-column headers of earlier versions are read with the new fields at
/// their defaults.
std::vector<EpisodeRow> ReadEpisodes(const std::string& path);

/// layout, seed, method, task index, memory.
using EpisodeKey = std::tuple<std::string, uint64_t, std::string, int, bool>;
inline EpisodeKey KeyOf(const EpisodeRow& r) {
  return {r.layout, r.household_seed, r.method, r.task_index, r.memory};
}

/// Appends rows to episodes.csv (creating it with the header), one flushed line per row,
/// from any thread. Throws std::runtime_error if the file has another header (an earlier
/// version's: start a new --out folder).
class EpisodeWriter {
 public:
  explicit EpisodeWriter(const std::string& path);
  void Append(const EpisodeRow& r);

 private:
  std::mutex mu_;
  std::ofstream out_;
};

/// Two-sided 95% quantile of Student's t with `df` degrees of freedom, exact for every df
/// (Boost.Math). df < 1 gives NaN.
double TQuantile975(int df);

struct MeanCi {
  double mean = 0.0;
  double half_width = 0.0;  ///< 95% CI half width (NaN for n < 2)
  int n = 0;
};
/// Mean and 95% t-interval of the mean of `x`.
MeanCi MeanWithCi(const std::vector<double>& x);

/// A model name (or a row's "MODEL@URL") of the stand-in for a hosted model
/// (modules/llm/model_servers/standin_server.py answers only "annotator-standin*" names).
bool IsStandinLlm(const std::string& llm);
/// Reference labels by name: the references (oracle, human_prior, human_comodel,
/// human_answers) and @standin* variants.
bool IsReference(const std::string& method);
/// The reference labels of a set of rows: by name (IsReference) or because a row of the
/// label was answered by the stand-in (IsStandinLlm). References are never the "best method"
/// of Tables II-III and are marked "(reference)" wherever they appear.
std::set<std::string> ReferenceLabels(const std::vector<EpisodeRow>& rows);

/// Display names of the paper ("MCQA with Co-Model", ...).
std::string DisplayName(const std::string& method);

enum class Metric { kTime, kReplans };
double Value(const EpisodeRow& r, Metric m);

/// Per layout and method: the values of the metric per household seed.
using Samples = std::map<std::string, std::map<std::string, std::map<uint64_t, double>>>;
Samples Collect(const std::vector<EpisodeRow>& rows, Metric m);

/// The paired difference of `method` to `reference` over households both ran.
MeanCi PairedDifference(const std::map<uint64_t, double>& method,
                        const std::map<uint64_t, double>& reference);

/// The method with the lowest mean in one layout ("" if none).
std::string BestMethod(const std::map<std::string, std::map<uint64_t, double>>& by_method,
                       const std::vector<std::string>& methods);

/// summary.md: Tables II and III (paired differences to the best method per layout), raw
/// means, success rates, fallbacks, and the mean reduction in time against Baseline.
std::string SummaryMarkdown(const std::vector<EpisodeRow>& rows,
                            const std::vector<std::string>& layouts,
                            const std::vector<std::string>& methods, bool adversarial);

/// summary.csv: the numbers behind the tables, one row per (layout, method): n, successes,
/// fallbacks, mean and 95% CI half-width of time and replans, the paired difference to
/// Baseline (mean, CI) of both, and the reduction in mean time against Baseline; then the
/// same per method with layout "all" (every household of every layout pooled: Fig. 6). Empty
/// cells where a value does not exist (Baseline against itself, a CI of n < 2).
std::string SummaryCsv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& layouts,
                       const std::vector<std::string>& methods);

/// paired.csv: for Fig. 4 and any paired comparison, one row per (layout, reference, method,
/// metric): the paired difference of the method to the reference over the households both
/// ran (mean, 95% CI half-width, n). References: Baseline and MCQA with Co-Model (the paper's
/// Fig. 4), those of them that ran. Metrics: time_s, replans.
std::string PairedCsv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& layouts,
                      const std::vector<std::string>& methods);

/// Rows of a living-in-a-home run (a task index > 1 or the memory on).
bool IsLiving(const std::vector<EpisodeRow>& rows);
/// The first of the "late" tasks of a K-task sequence: 6 for K >= 10 (tasks 6-10), else K/2+1.
int LateFrom(int tasks);
/// living.csv: per (layout, method, memory) one row per task index, one for the late tasks and
/// one for all tasks (household means): n, successes, mean time and CI, replans, detects,
/// moves before the target was seen, and for memory 1 the paired difference to memory 0 (mean,
/// CI), the reduction 1 - on/off, and the Oracle's mean time over the same tasks.
std::string LivingCsv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& layouts,
                      const std::vector<std::string>& methods);
/// living.md: the late tasks' comparison per layout and method, mean time per task index, and
/// how often a target the robot already knew was found with one drive and at most one detect.
std::string LivingMarkdown(const std::vector<EpisodeRow>& rows,
                           const std::vector<std::string>& layouts,
                           const std::vector<std::string>& methods);

}  // namespace coco::bench
