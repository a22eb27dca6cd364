// The summary of living-in-a-home runs (coco_bench --tasks-per-household K): per task index
// each method with and without the household memory, the paired reduction, the Oracle.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>

#include "coco/bench/bench.h"

namespace coco::bench {

namespace {

std::string Num(double v) {
  if (!std::isfinite(v)) return "";
  char b[32];
  std::snprintf(b, sizeof(b), "%.6g", v);
  return b;
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char b[48];
  std::snprintf(b, sizeof(b), "%.*f", digits, v);
  return b;
}

// (layout, method, memory, task) -> household seed -> row.
using Cells = std::map<std::tuple<std::string, std::string, bool, int>,
                       std::map<uint64_t, const EpisodeRow*>>;

Cells Index(const std::vector<EpisodeRow>& rows) {
  Cells c;
  for (const auto& r : rows) c[{r.layout, r.method, r.memory, r.task_index}][r.household_seed] = &r;
  return c;
}

int MaxTask(const std::vector<EpisodeRow>& rows) {
  int k = 1;
  for (const auto& r : rows) k = std::max(k, r.task_index);
  return k;
}

// Per household the mean time over tasks [from, to] (households that ran all of them).
std::map<uint64_t, double> HouseholdMeans(const Cells& c, const std::string& l,
                                          const std::string& m, bool mem, int from, int to) {
  std::map<uint64_t, double> sum;
  std::map<uint64_t, int> n;
  for (int t = from; t <= to; ++t) {
    const auto it = c.find({l, m, mem, t});
    if (it == c.end()) continue;
    for (const auto& [seed, r] : it->second) {
      sum[seed] += r->time_s();
      ++n[seed];
    }
  }
  std::map<uint64_t, double> out;
  for (const auto& [seed, s] : sum)
    if (n[seed] == to - from + 1) out[seed] = s / n[seed];
  return out;
}

struct Paired {
  MeanCi off, on, diff;                                         ///< diff = on - off per household
  double reduction = std::numeric_limits<double>::quiet_NaN();  ///< 1 - mean on / mean off
};

Paired Compare(const std::map<uint64_t, double>& off, const std::map<uint64_t, double>& on) {
  Paired p;
  std::vector<double> a, b;
  for (const auto& [seed, v] : off)
    if (on.count(seed)) {
      a.push_back(v);
      b.push_back(on.at(seed));
    }
  p.off = MeanWithCi(a);
  p.on = MeanWithCi(b);
  p.diff = PairedDifference(on, off);
  if (p.off.n > 0 && p.off.mean > 0) p.reduction = 1.0 - p.on.mean / p.off.mean;
  return p;
}

std::map<uint64_t, double> Times(const Cells& c, const std::string& l, const std::string& m,
                                 bool mem, int t) {
  std::map<uint64_t, double> out;
  const auto it = c.find({l, m, mem, t});
  if (it != c.end())
    for (const auto& [seed, r] : it->second) out[seed] = r->time_s();
  return out;
}

std::string Sig3(double v) {
  if (std::isinf(v)) return "inf";
  if (!std::isfinite(v)) return "n/a";
  char b[32];
  std::snprintf(b, sizeof(b), "%.3g", v);
  return b;
}

// The memory's learned move rate against the benchmark's (the rows' move_rate_* fields):
// per task index the median over households of the posterior mean, and at the last task how
// many households' 5-95 % intervals hold the benchmark's rate, and how many lie below it.
// Empty when no row has a rate (memory off, or rows of a version before the field).
std::string LearnedRate(const Cells& c, const std::vector<EpisodeRow>& rows,
                        const std::vector<std::string>& layouts,
                        const std::vector<std::string>& methods, int K) {
  std::set<double> truths;
  for (const auto& r : rows)
    if (r.memory && !std::isnan(r.move_rate_per_h)) truths.insert(r.true_move_rate_per_h);
  if (truths.empty()) return "";
  std::ostringstream o;
  o << "\n## Learned move rate (memory on)\n\n"
    << "The rate the memory had learned when task t began: the median over households of its "
       "posterior mean [1/h]. The benchmark moved things at ";
  bool first = true;
  for (double t : truths) o << (first ? "" : ", ") << Sig3(t), first = false;
  o << " per hour (-ln(1 - move probability) per hour between tasks; the tasks' own time is "
       "not in it). Last columns: households whose 5-95 % interval at task "
    << K << " holds that rate, and whose interval lies below it.\n\n| layout | method |";
  for (int t = 2; t <= K; ++t) o << " " << t << " |";
  o << " holds | below |\n|---|---|";
  for (int t = 2; t <= K; ++t) o << "---|";
  o << "---|---|\n";
  for (const auto& l : layouts)
    for (const auto& m : methods) {
      if (!c.count({l, m, true, K})) continue;
      o << "| " << l << " | " << DisplayName(m) << " |";
      for (int t = 2; t <= K; ++t) {
        std::vector<double> v;
        const auto it = c.find({l, m, true, t});
        if (it != c.end())
          for (const auto& [seed, r] : it->second)
            if (!std::isnan(r->move_rate_per_h)) v.push_back(r->move_rate_per_h);
        std::sort(v.begin(), v.end());
        const size_t n = v.size();
        o << " " << (n == 0 ? "-" : Sig3(n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2])))
          << " |";
      }
      int holds = 0, below = 0, n = 0;
      bool positive = true;  // a rate of 0 (p = 0) or infinity (p = 1) no interval can hold
      for (const auto& [seed, r] : c.at({l, m, true, K})) {
        if (std::isnan(r->move_rate_per_h)) continue;
        ++n;
        positive =
            positive && r->true_move_rate_per_h > 0.0 && std::isfinite(r->true_move_rate_per_h);
        holds += r->move_rate_lo_per_h <= r->true_move_rate_per_h &&
                 r->true_move_rate_per_h <= r->move_rate_hi_per_h;
        below += r->move_rate_hi_per_h < r->true_move_rate_per_h;
      }
      if (positive)
        o << " " << holds << " of " << n << " | " << below << " of " << n << " |\n";
      else
        o << " - | - |\n";
    }
  return o.str();
}

}  // namespace

bool IsLiving(const std::vector<EpisodeRow>& rows) {
  return std::any_of(rows.begin(), rows.end(),
                     [](const EpisodeRow& r) { return r.task_index > 1 || r.memory; });
}

int LateFrom(int tasks) { return tasks >= 10 ? 6 : std::max(1, tasks / 2 + 1); }

std::string LivingCsv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& layouts,
                      const std::vector<std::string>& methods) {
  const Cells c = Index(rows);
  const int K = MaxTask(rows), late = LateFrom(K);
  const std::set<std::string> refs = ReferenceLabels(rows);
  std::ostringstream o;
  o << "layout,method,display_name,reference,memory,tasks,n,successes,time_mean_s,time_ci_s,"
       "replans_mean,detects_mean,moves_before_found_mean,no_memory_time_mean_s,"
       "diff_vs_no_memory_mean_s,diff_vs_no_memory_ci_s,reduction_vs_no_memory,oracle_time_mean_"
       "s\n";
  for (const auto& l : layouts)
    for (const auto& m : methods)
      for (const bool mem : {false, true}) {
        // One row per task index, then the late tasks and all tasks (household means).
        std::vector<std::pair<std::string, std::pair<int, int>>> spans;
        for (int t = 1; t <= K; ++t) spans.push_back({std::to_string(t), {t, t}});
        spans.push_back({std::to_string(late) + "-" + std::to_string(K), {late, K}});
        spans.push_back({"1-" + std::to_string(K), {1, K}});
        for (const auto& [name, span] : spans) {
          const auto mine = HouseholdMeans(c, l, m, mem, span.first, span.second);
          if (mine.empty()) continue;
          int n = 0, ok = 0;
          double replans = 0, detects = 0, moves = 0;
          for (int t = span.first; t <= span.second; ++t) {
            const auto it = c.find({l, m, mem, t});
            if (it == c.end()) continue;
            for (const auto& [seed, r] : it->second) {
              ++n;
              ok += r->success ? 1 : 0;
              replans += r->replans;
              detects += r->detects;
              moves += r->moves_before_found;
            }
          }
          std::vector<double> v;
          for (const auto& kv : mine) v.push_back(kv.second);
          const MeanCi ct = MeanWithCi(v);
          o << l << "," << m << "," << DisplayName(m) << "," << (refs.count(m) ? 1 : 0) << ","
            << (mem ? 1 : 0) << "," << name << "," << n << "," << ok << "," << Num(ct.mean) << ","
            << Num(ct.half_width) << "," << Num(replans / n) << "," << Num(detects / n) << ","
            << Num(moves / n) << ",";
          const auto off = HouseholdMeans(c, l, m, false, span.first, span.second);
          if (mem && !off.empty()) {
            const Paired p = Compare(off, mine);
            o << Num(p.off.mean) << "," << Num(p.diff.mean) << "," << Num(p.diff.half_width) << ","
              << Num(p.reduction);
          } else {
            o << ",,,";
          }
          const auto oracle = HouseholdMeans(c, l, "oracle", false, span.first, span.second);
          std::vector<double> ov;
          for (const auto& kv : oracle) ov.push_back(kv.second);
          o << "," << (ov.empty() ? "" : Num(MeanWithCi(ov).mean)) << "\n";
        }
      }
  return o.str();
}

std::string LivingMarkdown(const std::vector<EpisodeRow>& rows,
                           const std::vector<std::string>& layouts,
                           const std::vector<std::string>& methods) {
  const Cells c = Index(rows);
  const int K = MaxTask(rows), late = LateFrom(K);
  const std::set<std::string> refs = ReferenceLabels(rows);
  std::ostringstream o;
  o << "# Living in a home: " << K << " tasks per household\n\n"
    << rows.size() << " tasks. Time = planning_s (wall) + execution_s (simulated) per task. "
    << "Memory: the estimator's household memory on (1) or off (0), on the same households, "
       "tasks and moves (paired). Cells: mean ± 95 % CI (Student t) over households; the "
       "reduction is 1 - mean(on) / mean(off), its CI the paired difference's over mean(off).\n\n";
  o << "## Tasks " << late << "-" << K << ": memory against no memory\n\n"
    << "| layout | method | no memory [s] | memory [s] | on - off [s] | reduction | Oracle [s] | "
       "memory / Oracle | successes (off / on) |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& l : layouts)
    for (const auto& m : methods) {
      const auto off = HouseholdMeans(c, l, m, false, late, K);
      const auto on = HouseholdMeans(c, l, m, true, late, K);
      if (off.empty() || on.empty()) continue;
      const Paired p = Compare(off, on);
      std::vector<double> ov;
      for (const auto& kv : HouseholdMeans(c, l, "oracle", false, late, K)) ov.push_back(kv.second);
      const double oracle =
          ov.empty() ? std::numeric_limits<double>::quiet_NaN() : MeanWithCi(ov).mean;
      int ok_off = 0, ok_on = 0, n = 0;
      for (int t = late; t <= K; ++t)
        for (const bool mem : {false, true}) {
          const auto it = c.find({l, m, mem, t});
          if (it == c.end()) continue;
          for (const auto& [seed, r] : it->second) {
            (mem ? ok_on : ok_off) += r->success ? 1 : 0;
            n += mem ? 0 : 1;
          }
        }
      const bool sig =
          std::isfinite(p.diff.half_width) && std::abs(p.diff.mean) > p.diff.half_width;
      o << "| " << l << " | " << DisplayName(m) << (refs.count(m) ? " (reference)" : "") << " | "
        << Fixed(p.off.mean, 1) << " ± " << Fixed(p.off.half_width, 1) << " | "
        << Fixed(p.on.mean, 1) << " ± " << Fixed(p.on.half_width, 1) << " | "
        << Fixed(p.diff.mean, 1) << " ± " << Fixed(p.diff.half_width, 1)
        << (sig ? (p.diff.mean < 0 ? " faster" : " slower") : "") << " | "
        << Fixed(100.0 * p.reduction, 1) << " % ± "
        << Fixed(100.0 * p.diff.half_width / p.off.mean, 1) << " | " << Fixed(oracle, 1) << " | "
        << (std::isfinite(p.on.mean / oracle) ? Fixed(p.on.mean / oracle, 2) + "x" : "n/a") << " | "
        << ok_off << " / " << ok_on << " of " << n << " |\n";
    }
  o << "\n## Mean time per task index [s]\n\n";
  for (const auto& l : layouts) {
    o << "### " << l << "\n\n| method | memory |";
    for (int t = 1; t <= K; ++t) o << " " << t << " |";
    o << "\n|---|---|";
    for (int t = 1; t <= K; ++t) o << "---|";
    o << "\n";
    for (const auto& m : methods)
      for (const bool mem : {false, true}) {
        if (!c.count({l, m, mem, 1})) continue;
        o << "| " << DisplayName(m) << " | " << (mem ? "on" : "off") << " |";
        for (int t = 1; t <= K; ++t) {
          std::vector<double> v;
          for (const auto& kv : Times(c, l, m, mem, t)) v.push_back(kv.second);
          o << " " << (v.empty() ? "-" : Fixed(MeanWithCi(v).mean, 1)) << " |";
        }
        o << "\n";
      }
    o << "\n";
  }
  // Known targets: seen (or put down) in an earlier task, not moved since.
  o << "## Targets the robot already knew (seen earlier, not moved since), memory on\n\n"
    << "| layout | method | such tasks | found after one drive, at most one detect | share |\n"
       "|---|---|---|---|---|\n";
  for (const auto& l : layouts)
    for (const auto& m : methods) {
      int n = 0, direct = 0;
      for (const auto& r : rows)
        if (r.layout == l && r.method == m && r.memory && r.target_known) {
          ++n;
          direct += r.success && r.moves_before_found <= 1 && r.detects <= 1;
        }
      if (n)
        o << "| " << l << " | " << DisplayName(m) << " | " << n << " | " << direct << " | "
          << Fixed(100.0 * direct / n, 1) << " % |\n";
    }
  o << LearnedRate(c, rows, layouts, methods, K);
  return o.str();
}

}  // namespace coco::bench
