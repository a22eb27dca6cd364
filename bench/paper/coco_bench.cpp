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
#include <CLI/CLI.hpp>

#include "coco/core/cli.h"
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "coco/bench/bench.h"
#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/housekeep/metrics.h"
#include "coco/estimator/config.h"
#include "coco/estimator/estimator.h"
#include "coco/stack/in_process.h"
#include "coco/generator/generator.h"
#include "coco/llm/calibration.h"
#include "coco/llm/gateway.h"
#include "coco/llm/prior_data.h"

extern char** environ;

namespace fs = std::filesystem;
using coco::bench::EpisodeRow;

namespace {

const std::vector<std::string> kAllLayouts = {"4r8s", "4r16s", "6r12s", "6r24s", "8r16s", "8r32s"};
// The paper's table order, then the references. The estimator's own oracle / human_prior
// (PriorSource::kGiven) are not usable in-process (Session refuses given priors), so the
// references run as the MCQA path (human_comodel: MCQA with Co-Model) with the prior queries
// (human_comodel: also the similarity queries) answered by this tool.
const std::vector<std::string> kAllMethods = {
    "baseline", "comodel",   "mcqa",   "mcqa_comodel", "lgbu",
    "mcqa_lgbu", "oracle", "human_prior", "human_comodel", "human_answers"};

// The estimator method a benchmark method runs as (references: the LLM path they answer).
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

// The oracle reference: the MCQA path whose prior queries are answered with the true room and
// surface of the task object (one-hot; the estimator then applies prior_floor). Every other
// query (similarity, toggle, LGBU) goes to the gateway as for the other methods.
coco::stack::AnswerFn OracleAnswers(const coco::core::Household& truth,
                                       coco::stack::AnswerFn inner) {
  return [truth, inner](const coco::estimator::LlmQuery& q, std::string* fallback) {
    using coco::estimator::QueryKind;
    if (q.kind != QueryKind::kPriorRoom && q.kind != QueryKind::kPriorSurface)
      return inner(q, fallback);
    const coco::core::ObjectPlacement* obj = nullptr;
    for (const auto& o : truth.objects)
      if (o.cls == q.object || o.name == q.object) {
        obj = &o;
        break;
      }
    if (!obj) throw std::runtime_error("oracle: no object '" + q.object + "' in the ground truth");
    const int s = truth.SurfaceIndex(obj->surface);
    const int idx = q.kind == QueryKind::kPriorRoom ? truth.RoomOfSurface(s) : s;
    const size_t expect = q.kind == QueryKind::kPriorRoom ? truth.rooms.size() : truth.surfaces.size();
    if (s < 0 || idx < 0 || q.options.size() != expect)
      throw std::logic_error("oracle: options of the prior query do not follow the household order");
    coco::estimator::LlmAnswer a;
    a.distribution.assign(q.options.size(), 0.0);
    a.distribution[idx] = 1.0;
    return a;
  };
}

// The human_prior reference: the MCQA path whose prior queries are answered with the exact
// posterior of the generating process (generator::TargetPosterior: in paper mode the chance
// that the task object was drawn onto each surface, given the layout and that it occurs once;
// per_object mode the placement distribution): surfaces = that posterior, rooms = its sum per
// room. With `annotation_similarity` (human_comodel) the similarity queries are answered from
// the annotations alone (PlacementModel::AnnotationSimilarity), so the co-location mechanism is
// measured apart from the embedding model's quality.
coco::stack::AnswerFn HumanPriorAnswers(const coco::generator::PlacementModel* model,
                                           const coco::generator::ObjectSplits* splits,
                                           const coco::generator::GeneratorConfig& gcfg,
                                           const coco::core::Household& truth,
                                           bool annotation_similarity, bool room_from_surfaces,
                                           coco::stack::AnswerFn inner) {
  if (!model) throw std::invalid_argument("human_prior needs the Housekeep model: give --housekeep");
  return [model, splits, gcfg, truth, annotation_similarity, room_from_surfaces, inner](
             const coco::estimator::LlmQuery& q, std::string* fallback) {
    using coco::estimator::QueryKind;
    if (q.kind == QueryKind::kSimilarity && annotation_similarity) {
      coco::estimator::LlmAnswer a;
      a.value = model->AnnotationSimilarity(q.object, q.other_object);
      return a;
    }
    if (q.kind != QueryKind::kPriorRoom && q.kind != QueryKind::kPriorSurface)
      return inner(q, fallback);
    std::vector<double> p = coco::generator::TargetPosterior(*model, gcfg, truth, q.object, false, splits);
    double total = 0.0;
    for (double x : p) total += x;
    if (!(total > 0.0)) {  // implausible everywhere (not placeable): uniform
      p.assign(truth.surfaces.size(), 1.0);
      total = static_cast<double>(p.size());
    }
    for (double& x : p) x /= total;
    coco::estimator::LlmAnswer a;
    if (q.kind == QueryKind::kPriorSurface) {
      a.distribution = p;
    } else if (room_from_surfaces) {
      // The estimator takes the room from the surface answer's masses (the exact marginal):
      // a room answer on top would count it twice.
      a.distribution.assign(truth.rooms.size(), 1.0 / truth.rooms.size());
    } else {
      a.distribution.assign(truth.rooms.size(), 0.0);
      for (size_t s = 0; s < p.size(); ++s)
        a.distribution[truth.RoomOfSurface(static_cast<int>(s))] += p[s];
    }
    if (a.distribution.size() != q.options.size())
      throw std::logic_error(
          "human_prior: options of the prior query do not follow the household order");
    return a;
  };
}

// The human_answers reference: the MCQA path whose prior questions are answered as a perfect
// model would answer the paper's questions ("where is an X usually found?"), from the
// annotators' per-object distribution alone (it knows nothing of how the generator fills a
// household): rooms = PlacementModel::RoomTypeDistribution over the household's room types;
// surfaces = the placement weight of each surface's (room type, type) normalised over the
// household's surfaces, one list as the gateway asks it (Gateway::Prior; with more than 26
// surfaces one block per room, each with mass 1 / rooms, as the gateway then asks per room).
// The stand-in model server at quality 1 gives the same answers through the real protocol.
coco::stack::AnswerFn HumanAnswers(const coco::generator::PlacementModel* model,
                                      const coco::core::Household& truth,
                                      coco::stack::AnswerFn inner) {
  if (!model) throw std::invalid_argument("human_answers needs the Housekeep model: give --housekeep");
  return [model, truth, inner](const coco::estimator::LlmQuery& q, std::string* fallback) {
    using coco::estimator::QueryKind;
    if (q.kind != QueryKind::kPriorRoom && q.kind != QueryKind::kPriorSurface)
      return inner(q, fallback);
    coco::estimator::LlmAnswer a;
    if (q.kind == QueryKind::kPriorRoom) {
      std::vector<std::string> types;
      for (const auto& r : truth.rooms) types.push_back(r.type.empty() ? r.name : r.type);
      a.distribution = model->Known(q.object) ? model->RoomTypeDistribution(q.object, types)
                                              : std::vector<double>(types.size(), 1.0 / types.size());
    } else {
      const int R = static_cast<int>(truth.rooms.size());
      const int S = static_cast<int>(truth.surfaces.size());
      a.distribution.assign(S, 0.0);
      const bool per_room = S > 26;  // the gateway's lettered lists (A-Z)
      for (int r = 0; r < (per_room ? R : 1); ++r) {
        std::vector<int> group;
        double sum = 0.0;
        for (int s = 0; s < S; ++s) {
          const int sr = truth.RoomOfSurface(s);
          if (per_room && sr != r) continue;
          group.push_back(s);
          const std::string& type = truth.rooms[sr].type.empty() ? truth.rooms[sr].name : truth.rooms[sr].type;
          const auto* e = model->Find(type, truth.surfaces[s].type, q.object);
          sum += a.distribution[s] = e ? e->weight : 0.0;  // dropped: weight 0
        }
        const double share = per_room ? 1.0 / R : 1.0;
        for (int s : group)
          a.distribution[s] = share * (sum > 0.0 ? a.distribution[s] / sum : 1.0 / group.size());
      }
    }
    if (a.distribution.size() != q.options.size())
      throw std::logic_error(
          "human_answers: options of the prior query do not follow the household order");
    return a;
  };
}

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
  void Read(coco::core::ConfigReader& r) {
    r.Get("prior_room_from_surfaces", &prior_room_from_surfaces);
    r.Get("detect_cost_scale", &detect_cost_scale, coco::core::Range::Positive());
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
  std::string label;  ///< the row's method column: method, or method@variant (--variant)
};

// Who answers a method's LLM queries: the gateway, with the references' priors (and
// human_comodel's similarity) answered by this tool.
coco::stack::AnswerFn AnswersFor(const std::string& method, const coco::core::Household& truth,
                                    coco::llm::Gateway* gateway,
                                    const coco::generator::PlacementModel* model,
                                    const coco::generator::ObjectSplits* splits,
                                    const coco::generator::GeneratorConfig& gcfg,
                                    bool room_from_surfaces) {
  coco::stack::AnswerFn answers = coco::stack::GatewayAnswers(gateway);
  if (method == "oracle") answers = OracleAnswers(truth, answers);
  if (method == "human_prior" || method == "human_comodel")
    answers = HumanPriorAnswers(model, splits, gcfg, truth, method == "human_comodel",
                                room_from_surfaces, answers);
  if (method == "human_answers") answers = HumanAnswers(model, truth, answers);
  return answers;
}

EpisodeRow RunOne(const coco::core::Household& truth, const coco::stack::StackConfig& base,
                  const Job& job, int replan_limit, coco::llm::Gateway* gateway,
                  const coco::generator::PlacementModel* model,
                  const coco::generator::ObjectSplits* splits,
                  const coco::generator::GeneratorConfig& gcfg, const BenchSettings* bench,
                  std::vector<coco::core::DetectRecord>* detects = nullptr) {
  coco::stack::StackConfig cfg = base;
  cfg.seed = job.seed;  // estimator and simulator seeds differ per household, not per method
  coco::stack::InProcessOptions opt;
  opt.method = RunsAs(job.method);
  if (bench) {  // a generated household
    cfg.estimator.similarity_transform = bench->similarity_transform;
    cfg.estimator.colocation_map = job.method == "human_comodel" ? bench->annotation_colocation_map
                                                                 : bench->colocation_map;
  }
  // Uncalibrated, the annotation similarity (a Pearson correlation, mean 0.005 over the
  // Housekeep pairs) is taken as it is: the affine transform's offset is MiniLM's.
  if (job.method == "human_comodel" && cfg.estimator.similarity_transform == "affine_clamp")
    cfg.estimator.similarity_transform = "identity";
  opt.episode_id = job.layout + ":" + std::to_string(job.index) + ":" + job.method;
  opt.replan_limit = replan_limit;
  coco::stack::AnswerFn answers = AnswersFor(job.method, truth, gateway, model, splits, gcfg,
                                                        cfg.estimator.prior_room_from_surfaces);
  auto fallbacks = std::make_shared<int>(0);  // replies the gateway marked as fallbacks
  answers = [inner = answers, fallbacks](const coco::estimator::LlmQuery& q, std::string* fallback) {
    std::string reason;
    auto counted = [&](const coco::estimator::LlmQuery& query) {
      coco::estimator::LlmAnswer a = inner(query, &reason);
      if (!reason.empty()) ++*fallbacks;
      if (fallback) *fallback = reason;
      return a;
    };
    if (q.kind != coco::estimator::QueryKind::kLgbu) return counted(q);
    coco::estimator::LlmAnswer a = counted(q);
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
  const auto res = coco::stack::RunInProcess(truth, cfg, opt, answers);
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
  r.fallbacks = *fallbacks;
  if (detects) *detects = res.report.detects;
  return r;
}

// Progress on stderr: \r updates on a terminal, otherwise a line per 10% and at least one a
// minute (LGBU episodes with a cold cache can take minutes each).
class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(isatty(2) != 0), start_(Clock::now()) {}
  void Done() {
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
    std::snprintf(buf, sizeof(buf), "coco_bench: %d/%d episodes (%.0f%%), %.3f episodes/s, %s",
                  done_, total_, total_ ? 100.0 * done_ / total_ : 100.0, rate, tail);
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

 private:
  using Clock = std::chrono::steady_clock;
  std::mutex mu_;
  int total_, done_ = 0, last_decile_ = 0;
  Clock::time_point last_line_ = Clock::now();
  bool tty_;
  Clock::time_point start_;
};

std::vector<std::string> Ordered(const std::vector<std::string>& canon,
                                 const std::set<std::string>& present) {
  std::vector<std::string> out;
  for (const auto& c : canon)
    if (present.count(c)) out.push_back(c);
  for (const auto& p : present)
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  return out;
}

// Draws the figures from the CSV files with the plotting program (matplotlib, in .venv from
// scripts/setup.sh). A missing program, Python or matplotlib is said on stderr, not fatal:
// the CSV files are the data, and the program can be run by hand on the folder.
void RunPlots(const std::string& dir, bool adversarial) {
  std::vector<fs::path> roots = {fs::current_path()};
#ifdef COCO_SOURCE_DIR
  roots.emplace_back(COCO_SOURCE_DIR);
#endif
  fs::path script, python = "/usr/bin/python3";
  for (const auto& r : roots)
    if (fs::exists(r / "scripts/plots/coco_plots.py")) {
      script = r / "scripts/plots/coco_plots.py";
      if (fs::exists(r / ".venv/bin/python")) python = r / ".venv/bin/python";
      break;
    }
  const std::string by_hand = ".venv/bin/python scripts/plots/coco_plots.py bench " + dir +
                              (adversarial ? " --adversarial" : "");
  if (script.empty()) {
    std::cerr << "coco_bench: figures not drawn: scripts/plots/coco_plots.py not found (run "
              << by_hand << " from the repository)\n";
    return;
  }
  std::vector<std::string> args = {python.string(), script.string(), "--quiet", "bench", dir};
  if (adversarial) args.push_back("--adversarial");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  if (posix_spawn(&pid, args[0].c_str(), nullptr, nullptr, argv.data(), environ) != 0 ||
      waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    std::cerr << "coco_bench: figures not drawn (the plotting program failed; matplotlib comes "
                 "with scripts/setup.sh): "
              << by_hand << "\n";
  else
    std::cerr << "coco_bench: figures (PNG, SVG, PDF) drawn in " << dir << " by " << script.string()
              << "\n";
}

void WriteSummary(const std::string& out, const std::vector<EpisodeRow>& rows,
                  std::vector<std::string> layouts, std::vector<std::string> methods,
                  bool adversarial) {
  std::set<std::string> pl, pm;
  for (const auto& r : rows) {
    pl.insert(r.layout);
    pm.insert(r.method);
  }
  if (layouts.empty()) layouts = Ordered(kAllLayouts, pl);
  if (methods.empty()) methods = Ordered(kAllMethods, pm);
  coco::core::WriteFileAtomic(out + "/summary.csv", coco::bench::SummaryCsv(rows, layouts, methods));
  coco::core::WriteFileAtomic(out + "/paired.csv", coco::bench::PairedCsv(rows, layouts, methods));
  coco::core::WriteFileAtomic(out + "/summary.md",
                              coco::bench::SummaryMarkdown(rows, layouts, methods, adversarial));
  RunPlots(out, adversarial);
}

// --prior-ranks: no episodes. For each household, the initial belief each method's prior
// gives (the estimator's own initialisation) and the rank of the true surface in it: the looks
// an idealised search (perfect looks, surfaces in belief order, ties broken at random) needs.
// Fast enough to choose a prior on val households before running the benchmark.
int PriorRanks(const coco::stack::StackConfig& cfg, const coco::generator::GeneratorData& data,
               const coco::generator::GeneratorConfig& gcfg, const std::vector<std::string>& layouts,
               const std::vector<std::string>& methods, int problems, uint64_t seed,
               bool adversarial) {
  coco::llm::Gateway gateway(cfg.llm);
  struct Acc {
    double rank = 0, uniform = 0;
    int n = 0;
  };
  std::map<std::string, std::map<std::string, Acc>> acc;  // method -> layout -> ranks
  for (const auto& l : layouts)
    for (int i = 0; i < problems; ++i) {
      const uint64_t hs = coco::core::DeriveSeed(seed, l + ":" + std::to_string(i));
      const auto truth = coco::generator::Generate(
          data.model, data.Splits(), gcfg, coco::generator::LayoutSpec::Parse(l), hs, adversarial);
      const auto known = truth.KnownLayout();
      const std::string target = truth.task.target;
      const int t = truth.SurfaceIndex(truth.objects[truth.ObjectIndex(target)].surface);
      for (const auto& m : methods) {
        const auto spec = coco::estimator::ParseMethod(RunsAs(m));
        const auto answers = AnswersFor(m, truth, &gateway, &data.model, data.Splits(), gcfg,
                                      cfg.estimator.prior_room_from_surfaces);
        coco::estimator::SemanticInputs in;
        for (const auto& q : coco::estimator::RequiredQueries(known, {target}, spec))
          if (q.kind == coco::estimator::QueryKind::kPriorRoom ||
              q.kind == coco::estimator::QueryKind::kPriorSurface)
            coco::estimator::StoreAnswer(q, answers(q, nullptr), &in);
        coco::core::FrustumVisibility vis(cfg.camera);
        coco::estimator::EstimatorConfig ec = cfg.estimator;
        ec.method = RunsAs(m);
        ec.num_particles = 1;  // only the discrete prior is read
        coco::estimator::Estimator est(known, ec, cfg.camera, &vis, 1);
        est.Initialize({target}, in);
        const auto b = est.Export().objects.at(0);
        std::vector<double> joint(known.surfaces.size());
        for (size_t s = 0; s < joint.size(); ++s) joint[s] = b.SurfaceJoint(known, static_cast<int>(s));
        Acc& a = acc[m][l];
        a.rank += coco::housekeep::SearchLooks(joint, t, 0.5);
        a.uniform += 0.5 * (static_cast<double>(known.surfaces.size()) + 1.0);
        ++a.n;
      }
    }
  std::cout << "| method |";
  for (const auto& l : layouts) std::cout << " " << l << " |";
  std::cout << " mean saving |\n|---|";
  for (size_t i = 0; i <= layouts.size(); ++i) std::cout << "---|";
  std::cout << "\n";
  for (const auto& m : methods) {
    std::cout << "| " << coco::bench::DisplayName(m) << " |";
    double saving = 0;
    for (const auto& l : layouts) {
      const Acc& a = acc[m][l];
      const double r = a.rank / a.n, u = a.uniform / a.n;
      const double layout_saving = 1.0 - (r - 1.0) / (u - 1.0);  // of the avoidable looks
      saving += layout_saving;
      char buf[64];
      std::snprintf(buf, sizeof(buf), " %.2f (%.0f%%) |", r, 100.0 * layout_saving);
      std::cout << buf;
    }
    char buf[32];
    std::snprintf(buf, sizeof(buf), " %.0f%% |\n", 100.0 * saving / layouts.size());
    std::cout << buf;
  }
  std::cerr << "coco_bench: prior ranks over " << problems << " households per layout; cells are "
            << "the mean looks an idealised search needs (saving of avoidable looks vs uniform)\n";
  return 0;
}

// --fit-calibration: fits the prior calibration (coco/llm/calibration.h) of the configured
// model for generated households, on households whose targets come from the val split: per
// household the model's answers to the estimator's own room and surface questions, the train
// split's base rate over the same options, and the true room (room level) and the true
// surface among its room's surfaces (surface level: the estimator keeps bel(x_s | x_r)).
int FitCalibration(const coco::stack::StackConfig& cfg,
                   const coco::generator::GeneratorData& data,
                   const coco::generator::GeneratorConfig& gcfg,
                   const std::vector<std::string>& layouts, int problems, uint64_t seed,
                   const std::string& out, const std::string& command) {
  coco::llm::LlmConfig mc = cfg.llm;
  mc.prior_source = "model";  // the model's answer as it is; the base rate from the data
  coco::llm::Gateway gw(mc);
  const auto pd = coco::llm::PriorData::Load(mc.prior_data_csv, mc.prior_data_splits,
                                             mc.prior_data_split, mc.prior_data_normalisation);
  // Per household: the model's answers and the base rates, kept until the surface level is
  // fitted (the room level is fitted with the calibrated surface answer's room masses when
  // estimator.prior_room_from_surfaces is on, as the estimator then combines them).
  struct Household {
    std::vector<double> room_model, room_base, surface_model, surface_base;
    std::vector<int> room_of_surface;
    int true_room = 0, true_surface = 0;
  };
  std::vector<Household> hh;
  int fallbacks = 0;
  std::string first_fallback;
  const auto spec = coco::estimator::ParseMethod("mcqa");
  for (const auto& l : layouts) {
    for (int i = 0; i < problems; ++i) {
      const uint64_t hs = coco::core::DeriveSeed(seed, l + ":" + std::to_string(i));
      const auto truth = coco::generator::Generate(data.model, data.Splits(), gcfg,
                                                   coco::generator::LayoutSpec::Parse(l), hs, false);
      const auto known = truth.KnownLayout();
      const std::string target = truth.task.target;
      Household h;
      h.true_surface = truth.SurfaceIndex(truth.objects[truth.ObjectIndex(target)].surface);
      h.true_room = truth.RoomOfSurface(h.true_surface);
      for (int s = 0; s < static_cast<int>(known.surfaces.size()); ++s)
        h.room_of_surface.push_back(known.RoomOfSurface(s));
      for (const auto& q : coco::estimator::RequiredQueries(known, {target}, spec)) {
        const bool room = q.kind == coco::estimator::QueryKind::kPriorRoom;
        if (!room && q.kind != coco::estimator::QueryKind::kPriorSurface) continue;
        const coco::llm::Reply r = gw.ModelPrior(
            room ? coco::llm::PriorKind::kRoom : coco::llm::PriorKind::kSurface, q.object, q.options);
        if (r.status == coco::llm::ReplyStatus::kError)
          throw std::runtime_error("--fit-calibration: " + q.object + ": " + r.reason);
        if (!r.ok() && fallbacks++ == 0) first_fallback = q.object + ": " + r.reason;
        (room ? h.room_model : h.surface_model) = r.distribution;
        (room ? h.room_base : h.surface_base) =
            room ? pd->RoomBaseRate(q.options) : pd->SurfaceBaseRate(q.options);
      }
      hh.push_back(std::move(h));
    }
    std::cerr << "coco_bench: --fit-calibration: " << l << " done (" << hh.size()
              << " households so far)\n";
  }
  if (fallbacks > 0)
    std::cerr << "coco_bench: --fit-calibration: " << fallbacks
              << " fallback answers (first: " << first_fallback << "); is the model server up?\n";
  const bool from_surfaces = cfg.estimator.prior_room_from_surfaces;
  // Surfaces: the true surface among all of the household's, when the estimator reads the
  // answer's room masses; otherwise among its room's surfaces (bel(x_s | x_r) alone counts).
  std::vector<coco::llm::CalibrationItem> surfaces;
  for (const Household& h : hh) {
    coco::llm::CalibrationItem it;
    for (size_t s = 0; s < h.surface_model.size(); ++s)
      if (from_surfaces || h.room_of_surface[s] == h.true_room) {
        it.model.push_back(h.surface_model[s]);
        it.base.push_back(h.surface_base[s]);
        it.reference.push_back(static_cast<int>(s) == h.true_surface ? 1.0 : 0.0);
      }
    if (it.model.size() >= 2) surfaces.push_back(std::move(it));
  }
  const coco::llm::LevelFit fs = coco::llm::FitLevel(surfaces, mc.prob_floor);
  std::vector<coco::llm::CalibrationItem> rooms;
  for (const Household& h : hh) {
    coco::llm::CalibrationItem it{h.room_model, h.room_base,
                                  std::vector<double>(h.room_model.size(), 0.0), {}};
    it.reference[h.true_room] = 1.0;
    if (from_surfaces) {
      const std::vector<double> p = fs.cal.Apply(h.surface_model, h.surface_base, mc.prob_floor);
      it.evidence.assign(h.room_model.size(), 0.0);
      for (size_t s = 0; s < p.size(); ++s) it.evidence[h.room_of_surface[s]] += p[s];
    }
    rooms.push_back(std::move(it));
  }
  const coco::llm::LevelFit fr = coco::llm::FitLevel(rooms, mc.prob_floor);
  coco::llm::CalibrationProvenance prov;
  prov.world = "benchmark";
  prov.split = gcfg.target_split;
  prov.model = mc.model + " (" + mc.prior_mode + ", examples " + std::to_string(mc.prior_examples) + ")";
  prov.command = command;
  const std::string yaml = coco::llm::PriorCalibrationToYaml(coco::llm::FromFits(fr, fs, prov));
  coco::core::WriteFileAtomic(out, yaml);
  std::cout << yaml;
  std::cerr << "coco_bench: wrote " << out << " (" << fallbacks << " fallbacks)\n";
  return fallbacks > 0 ? 1 : 0;
}

int Scenario(const std::string& path, const coco::stack::StackConfig& cfg,
             const std::vector<std::string>& methods, int replan_limit,
             const coco::generator::PlacementModel* model,
             const coco::generator::GeneratorConfig& gcfg) {
  const coco::core::Household truth = coco::core::LoadLayout(path);
  coco::llm::Gateway gateway(cfg.llm);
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
    std::cout << "Num of Replan: " << r.replans << (r.success ? "" : "  (FAILED)") << "\n\n";
    if (r.fallbacks > 0)
      std::cerr << "coco_bench: " << m << ": " << r.fallbacks << " LLM fallback replies\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_bench: the paper's benchmark (Sec. IV-A, Tables II-III)"};
  app.fallthrough();
  std::string housekeep, splits, config = "config/coco.yaml", layouts_s, methods_s = "all", out,
      shard_s, scenario, log_level = "error";
  int problems = 50, jobs = 1, replan_limit = 0;
  uint64_t seed = 1;
  bool adversarial = false;
  std::vector<uint64_t> only_households;
  app.add_option("--housekeep", housekeep, "housekeep_rankings.csv (required to run a sweep)");
  app.add_option("--splits", splits, "Housekeep splits.yaml (overrides generator.splits_yaml)");
  std::string similarity_transform, prior_source;
  app.add_option("--prior-source", prior_source,
                 "override bench.prior_source (e.g. model_x_base_rate: the deployment default)")
      ->check(CLI::IsMember({"model", "base_rate", "model_x_base_rate", "calibrated"}));
  app.add_option("--similarity-transform", similarity_transform,
                 "override bench.similarity_transform (e.g. affine_clamp: the paper's transform)")
      ->check(CLI::IsMember({"identity", "affine_clamp", "calibrated"}));
  app.add_option("--config", config, "stack config")->check(CLI::ExistingFile);
  app.add_option("--layouts", layouts_s, "comma list (default: all six)");
  app.add_option("--methods", methods_s, "comma list or 'all'");
  app.add_option("--problems", problems, "households per layout")->check(coco::core::AtLeast(1));
  app.add_option("--seed", seed, "base seed; household i of layout L: DeriveSeed(seed, \"L:i\")");
  app.add_option("--out", out, "output directory");
  app.add_option("--jobs", jobs, "worker threads")->check(coco::core::AtLeast(1));
  int64_t max_fallbacks = -1;
  app.add_option("--max-fallbacks", max_fallbacks,
                 "stop with exit 1 once the LLM gateway has given more than N fallback answers "
                 "(server down, no cached reply); -1 = no limit")
      ->check(coco::core::AtLeast(-1));
  app.add_option("--shard", shard_s, "i/N: run only episodes with index % N == i");
  app.add_option("--household", only_households,
                 "only these household seeds (column household_seed of episodes.csv; repeatable): "
                 "rerun one row, e.g. with --log-level info");
  app.add_flag("--adversarial", adversarial, "uniform object placements (Fig. 6)");
  std::string variant, target_split, fit_calibration;
  app.add_option("--variant", variant,
                 "label the rows METHOD@LABEL (e.g. a second config: --config config/standin.yaml "
                 "--variant standin_q1); labels starting with 'standin' are references");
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
  app.add_option("--replan-limit", replan_limit, "override executor.replan_limit (<= 0: config)");
  app.add_option("--scenario", scenario, "run one layout with ground truth and print detects")
      ->check(CLI::ExistingFile);
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error");
  auto* merge = app.add_subcommand("merge", "join shard outputs (DIR/episodes.csv) into --out");
  std::vector<std::string> merge_dirs;
  merge->add_option("dirs", merge_dirs, "shard output directories")->required();
  COCO_CLI_PARSE(app, argc, argv);

  try {
    coco::core::InitLogging("coco_bench", log_level);
    const std::vector<std::string> methods = ParseMethods(methods_s);
    std::vector<std::string> layouts = layouts_s.empty() ? kAllLayouts : coco::core::SplitList(layouts_s);
    for (const auto& l : layouts) coco::generator::LayoutSpec::Parse(l);  // validate early

    if (*merge) {
      if (out.empty()) throw std::invalid_argument("merge needs --out DIR");
      fs::create_directories(out);
      const std::string path = out + "/episodes.csv";
      std::set<coco::bench::EpisodeKey> have;
      for (const auto& r : coco::bench::ReadEpisodes(path)) have.insert(coco::bench::KeyOf(r));
      coco::bench::EpisodeWriter writer(path);
      int added = 0;
      for (const auto& d : merge_dirs) {
        const std::string p = d + "/episodes.csv";
        if (!fs::exists(p)) throw std::invalid_argument("merge: " + p + " does not exist");
        for (const auto& r : coco::bench::ReadEpisodes(p))
          if (have.insert(coco::bench::KeyOf(r)).second) {
            writer.Append(r);
            ++added;
          }
      }
      const auto rows = coco::bench::ReadEpisodes(path);
      WriteSummary(out, rows, layouts_s.empty() ? std::vector<std::string>{} : layouts,
                   methods_s == "all" ? std::vector<std::string>{} : methods, adversarial);
      std::cerr << "coco_bench merge: " << added << " rows added, " << rows.size() << " in " << path
                << "\n";
      return 0;
    }

    auto cfg = coco::stack::StackConfig::Load(config);
    if (scenario.empty()) {
      if (housekeep.empty()) throw std::invalid_argument("--housekeep PATH is required");
      if (out.empty() && !prior_ranks && fit_calibration.empty())
        throw std::invalid_argument("--out DIR is required");
    }
    int shard_i = 0, shard_n = 1;
    if (!shard_s.empty()) {
      if (std::sscanf(shard_s.c_str(), "%d/%d", &shard_i, &shard_n) != 2 || shard_n < 1 ||
          shard_i < 0 || shard_i >= shard_n)
        throw std::invalid_argument("--shard '" + shard_s + "': expected i/N with 0 <= i < N");
    }
    coco::generator::GeneratorConfig gcfg;
    BenchSettings bench;
    {
      auto root = coco::core::ConfigReader::FromFile(config);
      coco::core::ReadSection(root, "generator", &gcfg);
      coco::core::ReadSection(root, "bench", &bench);
    }
    if (!similarity_transform.empty()) bench.similarity_transform = similarity_transform;
    if (!prior_source.empty()) bench.prior_source = prior_source;
    if (!fit_calibration.empty() && target_split.empty()) target_split = "val";
    if (!fit_calibration.empty() && target_split == "test")
      throw std::invalid_argument("--fit-calibration: fit on val (or train) households, "
                                  "never on the test split that is reported");
    if (!target_split.empty()) gcfg.target_split = target_split;
    if (variant.find_first_of("@, ") != std::string::npos)
      throw std::invalid_argument("--variant '" + variant + "': no '@', ',' or spaces");
    if (!housekeep.empty()) gcfg.housekeep_csv = housekeep;
    if (!splits.empty()) gcfg.splits_yaml = splits;
    const bool human = std::any_of(methods.begin(), methods.end(), [](const std::string& m) {
      return m == "human_prior" || m == "human_comodel";
    });
    if (!scenario.empty()) {
      // A scenario has its own ground truth: the Housekeep model only for the human
      // references (generator.housekeep_csv unless --housekeep); no splits needed.
      if (!human) return Scenario(scenario, cfg, methods, replan_limit, nullptr, gcfg);
      const auto scenario_model = coco::generator::PlacementModel::Load(
          gcfg.housekeep_csv, coco::generator::ParseNormalisation(gcfg.normalisation),
          coco::generator::ParseIncorrectOrder(gcfg.incorrect_rank1));
      return Scenario(scenario, cfg, methods, replan_limit, &scenario_model, gcfg);
    }
    // Generated households from here on: the bench section's prior (scenarios keep the
    // config's, above).
    cfg.llm.prior_source = bench.prior_source;
    if (!cfg.llm.bench_prior_calibration.empty())
      cfg.llm.prior_calibration = cfg.llm.bench_prior_calibration;
    cfg.llm.Validate();
    cfg.planner.detect_cost_scale = bench.detect_cost_scale;
    cfg.estimator.prior_room_from_surfaces = bench.prior_room_from_surfaces;
    const auto data = coco::generator::LoadGeneratorData(gcfg);
    const auto& model = data.model;
    if (!fit_calibration.empty()) {
      std::string command = "coco_bench";
      for (int a = 1; a < argc; ++a) command += std::string(" ") + argv[a];
      return FitCalibration(cfg, data, gcfg, layouts, problems, seed, fit_calibration, command);
    }
    if (prior_ranks)
      return PriorRanks(cfg, data, gcfg, layouts, methods, problems, seed, adversarial);

    fs::create_directories(out);
    const std::string csv = out + "/episodes.csv";
    std::set<coco::bench::EpisodeKey> done;
    for (const auto& r : coco::bench::ReadEpisodes(csv)) done.insert(coco::bench::KeyOf(r));

    // Episode index: layouts x households x methods, in that order (shards interleave).
    std::vector<Job> todo;
    int64_t index = 0;
    bool household_found = false;  // some household of the sweep has a --household seed
    for (const auto& l : layouts)
      for (int i = 0; i < problems; ++i) {
        const uint64_t hs = coco::core::DeriveSeed(seed, l + ":" + std::to_string(i));
        const bool listed = std::find(only_households.begin(), only_households.end(), hs) !=
                            only_households.end();
        household_found = household_found || listed;
        const bool wanted = only_households.empty() || listed;
        for (const auto& m : methods) {
          const bool mine = index++ % shard_n == shard_i;
          const std::string label = variant.empty() ? m : m + "@" + variant;
          if (mine && wanted && !done.count({l, hs, label})) todo.push_back({l, i, hs, m, label});
        }
      }
    if (!only_households.empty() && !household_found)
      throw std::invalid_argument(
          "--household: no household of --layouts with --problems " + std::to_string(problems) +
          " and --seed " + std::to_string(seed) + " has that seed");
    std::cerr << "coco_bench: " << todo.size() << " episodes to run (" << done.size()
              << " already in " << csv << ")\n";

    coco::llm::Gateway gateway(cfg.llm);  // thread-safe; one cache for all workers
    coco::bench::EpisodeWriter writer(csv);
    Progress progress(static_cast<int>(todo.size()));
    std::atomic<size_t> next{0};
    std::atomic<int> errors{0};
    std::atomic<bool> too_many_fallbacks{false};
    auto worker = [&] {
      for (size_t k = next++; k < todo.size() && !too_many_fallbacks; k = next++) {
        const Job& job = todo[k];
        try {
          const auto truth = coco::generator::Generate(
              model, data.Splits(), gcfg, coco::generator::LayoutSpec::Parse(job.layout), job.seed,
              adversarial);
          const EpisodeRow row = RunOne(truth, cfg, job, replan_limit, &gateway, &model,
                                        data.Splits(), gcfg, &bench);
          // Past --max-fallbacks the run stops and the episode that crossed it is not written:
          // rows answered by fallbacks look plausible and are not the model's.
          if (max_fallbacks >= 0 && gateway.stats().fallbacks > max_fallbacks) {
            too_many_fallbacks = true;
            continue;
          }
          writer.Append(row);
        } catch (const std::exception& e) {
          ++errors;
          spdlog::error("episode {} household {} ({}) {}: {}", job.layout, job.index, job.seed,
                        job.method, e.what());
        }
        progress.Done();
      }
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < jobs; ++t) threads.emplace_back(worker);
    for (auto& t : threads) t.join();

    if (too_many_fallbacks) {
      std::cerr << "coco_bench: stopped: " << gateway.stats().fallbacks
                << " LLM fallback answers, more than --max-fallbacks " << max_fallbacks
                << ": the model servers at " << cfg.llm.completions_base_url << " and "
                << cfg.llm.embeddings_base_url
                << " did not answer and the cache had no reply (start them: "
                   "modules/llm/model_servers/run_model_servers.sh). Rows written so far are kept; a "
                   "rerun resumes.\n";
      return coco::core::kExitFailed;
    }
    std::vector<std::string> labels;
    for (const auto& m : methods) labels.push_back(variant.empty() ? m : m + "@" + variant);
    WriteSummary(out, coco::bench::ReadEpisodes(csv), layouts, labels, adversarial);
    const coco::llm::GatewayStats st = gateway.stats();
    std::cerr << "coco_bench: LLM " << st.http_calls << " HTTP calls, " << st.cache_hits
              << " cache hits, " << st.fallbacks << " fallbacks (cache "
              << (cfg.llm.cache_path.empty() ? std::string("off") : cfg.llm.cache_path) << ")\n";
    if (errors > 0) {
      std::cerr << "coco_bench: " << errors << " episodes failed with an error (not recorded; a "
                << "rerun retries them)\n";
      return coco::core::kExitFailed;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "coco_bench: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
