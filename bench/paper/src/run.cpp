// The method list, one in-process episode per job (RunOne), and the progress line.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "coco/bench/runner.h"
#include "coco/core/util.h"
#include "coco/estimator/config.h"
#include "coco/estimator/semantic_inputs.h"
#include "coco/stack/in_process.h"

namespace coco::bench {

const std::vector<std::string> kAllLayouts = {"4r8s", "4r16s", "6r12s", "6r24s", "8r16s", "8r32s"};
const std::vector<std::string> kAllMethods = {
    "baseline",  "comodel", "mcqa",        "mcqa_comodel",  "lgbu",
    "mcqa_lgbu", "oracle",  "human_prior", "human_comodel", "human_answers"};

std::string RunsAs(const std::string& method) {
  if (method == "oracle" || method == "human_prior" || method == "human_answers") return "mcqa";
  if (method == "human_comodel") return "mcqa_comodel";
  return method;
}

std::vector<std::string> ParseMethods(const std::string& s) {
  if (s == "all") return kAllMethods;
  std::vector<std::string> out = coco::core::SplitList(s);
  if (out.empty()) throw std::invalid_argument("--methods is empty");
  for (const auto& m : out)
    if (std::find(kAllMethods.begin(), kAllMethods.end(), m) == kAllMethods.end())
      coco::estimator::ParseMethod(m);  // throws listing the valid names
  return out;
}

stack::StackConfig JobConfig(const stack::StackConfig& base, const Job& job,
                             const BenchSettings* bench) {
  stack::StackConfig cfg = base;
  cfg.seed = job.seed;  // estimator and simulator seeds differ per household, not per method
  if (bench && job.method == "human_comodel")  // a generated household: the annotations' map
    cfg.estimator.colocation_map = bench->annotation_colocation_map;
  // Uncalibrated, the annotation similarity (a Pearson correlation, mean 0.005 over the
  // Housekeep pairs) is taken as it is: the affine transform's offset is MiniLM's.
  if (job.method == "human_comodel" && cfg.estimator.similarity_transform == "affine_clamp")
    cfg.estimator.similarity_transform = "identity";
  cfg.estimator.memory.enabled = job.memory;
  if (!job.export_dir.empty()) cfg.planner.export_dir = job.export_dir;
  return cfg;
}

stack::AnswerFn CountedAnswers(stack::AnswerFn inner, std::shared_ptr<int> fallbacks) {
  return
      [inner = std::move(inner), fallbacks](const estimator::LlmQuery& q, std::string* fallback) {
        std::string reason;
        auto counted = [&](const estimator::LlmQuery& query) {
          estimator::LlmAnswer a = inner(query, &reason);
          if (!reason.empty()) ++*fallbacks;
          if (fallback) *fallback = reason;
          return a;
        };
        if (q.kind != estimator::QueryKind::kLgbu) return counted(q);
        estimator::LlmAnswer a = counted(q);
        if (a.distribution.size() != q.options.size()) {
          // The gateway refused the query (kError, e.g. more than 26 options for the lettered
          // LGBU prompt: 8r32s surface level). Answer as its fallback would: uniform, counted.
          if (reason.empty()) ++*fallbacks;
          if (fallback && fallback->empty()) *fallback = "LGBU " + q.object + ": gateway error";
          a.options.clear();
          a.distribution.assign(q.options.size(), 1.0 / static_cast<double>(q.options.size()));
        }
        return a;
      };
}

bool AsksCompletionsModel(const std::string& method) {
  const estimator::MethodSpec m = estimator::ParseMethod(RunsAs(method));
  const bool reference_prior = method == "oracle" || method == "human_prior" ||
                               method == "human_comodel" || method == "human_answers";
  return m.lgbu || (m.prior == estimator::PriorSource::kLlm && !reference_prior);
}

EpisodeRow RowOf(const Job& job, const stack::StackConfig& cfg, const stack::InProcessResult& res,
                 int fallbacks, bool asked_model) {
  EpisodeRow r;
  r.layout = job.layout;
  r.household_seed = job.seed;
  r.method = job.label.empty() ? job.method : job.label;
  r.success = res.report.success;
  r.replans = res.report.replans;
  r.planning_s = res.report.planning_s;
  r.execution_s = res.report.execution_s;
  r.detects = static_cast<int>(res.report.detects.size());
  r.base_distance = res.report.base_distance;
  r.fallbacks = fallbacks;
  if (asked_model) r.llm = cfg.llm.model + "@" + cfg.llm.completions_base_url;
  r.memory = job.memory;
  r.target = res.report.target_object;
  r.moves_before_found = res.moves_before_found;
  return r;
}

EpisodeRow RunOne(const core::Household& truth, const stack::StackConfig& base, const Job& job,
                  int replan_limit, llm::Gateway* gateway, const generator::PlacementModel* model,
                  const generator::ObjectSplits* splits, const generator::GeneratorConfig& gcfg,
                  const BenchSettings* bench, std::vector<core::DetectRecord>* detects) {
  const stack::StackConfig cfg = JobConfig(base, job, bench);
  stack::InProcessOptions opt;
  opt.method = RunsAs(job.method);
  opt.episode_id = job.layout + ":" + std::to_string(job.index) + ":" + job.method;
  opt.replan_limit = replan_limit;
  auto fallbacks = std::make_shared<int>(0);  // replies the gateway marked as fallbacks
  auto asked = std::make_shared<bool>(false);
  const stack::AnswerFn answers =
      CountedAnswers(AnswersFor(job.method, truth, gateway, model, splits, gcfg,
                                cfg.prior.room_from_surfaces, asked),
                     fallbacks);
  const auto res = stack::RunInProcess(truth, cfg, opt, answers);
  if (detects) *detects = res.report.detects;
  return RowOf(job, cfg, res, *fallbacks, *asked);
}

void Progress::Done() {
  std::lock_guard<std::mutex> lock(mu_);
  ++done_;
  const double el = std::chrono::duration<double>(Clock::now() - start_).count();
  const double rate = el > 0 ? done_ / el : 0.0;
  const double eta = rate > 0 ? (total_ - done_) / rate : 0.0;
  char tail[48];
  if (done_ == total_)  // the last line says how long the whole run took
    std::snprintf(tail, sizeof(tail), "done in %d min %02d s", static_cast<int>(el) / 60,
                  static_cast<int>(el) % 60);
  else
    std::snprintf(tail, sizeof(tail), "ETA %.0f s", eta);
  char buf[200];
  std::snprintf(buf, sizeof(buf), "coco_bench: %d/%d episodes (%.0f%%), %.3f episodes/s, %s", done_,
                total_, total_ ? 100.0 * done_ / total_ : 100.0, rate, tail);
  if (tty_) {
    std::fprintf(stderr, "\r%s   %s", buf, done_ == total_ ? "\n" : "");
  } else {
    const int decile = total_ ? (10 * done_) / total_ : 10;
    const auto now = Clock::now();
    if (decile > last_decile_ || done_ == total_ ||
        std::chrono::duration<double>(now - last_line_).count() >= 60.0) {
      last_decile_ = decile;
      last_line_ = now;
      std::fprintf(stderr, "%s\n", buf);
    }
  }
  std::fflush(stderr);
}

}  // namespace coco::bench
