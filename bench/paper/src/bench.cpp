// The benchmark's statistics and summaries (coco/bench/bench.h): means with t intervals,
// paired differences, method names and references, and the summary tables and CSVs; the
// episode rows on disk are episodes.cpp.
#include "coco/bench/bench.h"

#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace coco::bench {

double TQuantile975(int df) {
  if (df < 1) return std::numeric_limits<double>::quiet_NaN();
  return boost::math::quantile(boost::math::students_t_distribution<double>(df), 0.975);
}

MeanCi MeanWithCi(const std::vector<double>& x) {
  MeanCi m;
  m.n = static_cast<int>(x.size());
  if (x.empty()) return m;
  double sum = 0.0;
  for (double v : x) sum += v;
  m.mean = sum / m.n;
  if (m.n < 2) {
    m.half_width = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  double ss = 0.0;
  for (double v : x) ss += (v - m.mean) * (v - m.mean);
  const double sd = std::sqrt(ss / (m.n - 1));  // sample standard deviation
  m.half_width = TQuantile975(m.n - 1) * sd / std::sqrt(static_cast<double>(m.n));
  return m;
}

std::string DisplayName(const std::string& method) {
  static const std::map<std::string, std::string> kNames = {
      {"baseline", "Baseline"},
      {"comodel", "Co-Model"},
      {"lgbu", "LGBU"},
      {"mcqa", "MCQA"},
      {"mcqa_comodel", "MCQA with Co-Model"},
      {"mcqa_lgbu", "MCQA with LGBU"},
      {"oracle", "Oracle"},
      {"human_prior", "Human prior"},
      {"human_comodel", "Human prior with annotation Co-Model"},
      {"human_answers", "Human answers"}};
  // method@variant (coco_bench --variant): "MCQA [standin_q1]".
  const size_t at = method.find('@');
  const std::string base = method.substr(0, at);
  const auto it = kNames.find(base);
  const std::string name = it == kNames.end() ? base : it->second;
  return at == std::string::npos ? name : name + " [" + method.substr(at + 1) + "]";
}

bool IsStandinLlm(const std::string& llm) { return llm.rfind("annotator-standin", 0) == 0; }

std::set<std::string> ReferenceLabels(const std::vector<EpisodeRow>& rows) {
  std::set<std::string> refs;
  for (const auto& r : rows)
    if (IsReference(r.method) || IsStandinLlm(r.llm)) refs.insert(r.method);
  return refs;
}

bool IsReference(const std::string& method) {
  const size_t at = method.find('@');
  if (at != std::string::npos && method.compare(at + 1, 7, "standin") == 0) return true;
  const std::string base = method.substr(0, at);
  return base == "oracle" || base == "human_prior" || base == "human_comodel" ||
         base == "human_answers";
}

double Value(const EpisodeRow& r, Metric m) {
  return m == Metric::kTime ? r.time_s() : static_cast<double>(r.replans);
}

Samples Collect(const std::vector<EpisodeRow>& rows, Metric m) {
  Samples s;
  for (const auto& r : rows) s[r.layout][r.method][r.household_seed] = Value(r, m);
  return s;
}

MeanCi PairedDifference(const std::map<uint64_t, double>& method,
                        const std::map<uint64_t, double>& reference) {
  std::vector<double> d;
  for (const auto& [seed, v] : method) {
    const auto it = reference.find(seed);
    if (it != reference.end()) d.push_back(v - it->second);
  }
  return MeanWithCi(d);
}

std::string BestMethod(const std::map<std::string, std::map<uint64_t, double>>& by_method,
                       const std::vector<std::string>& methods) {
  std::string best;
  double best_mean = std::numeric_limits<double>::infinity();
  for (const auto& m : methods) {  // ties: the first in method order
    const auto it = by_method.find(m);
    if (it == by_method.end() || it->second.empty()) continue;
    std::vector<double> v;
    for (const auto& kv : it->second) v.push_back(kv.second);
    const double mean = MeanWithCi(v).mean;
    if (mean < best_mean) {
      best_mean = mean;
      best = m;
    }
  }
  return best;
}

namespace {

std::string Fmt(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

// "| | 4r8s | ... |" and its separator row: the head of every per-layout table.
void LayoutHeader(const std::vector<std::string>& layouts, std::ostringstream* o) {
  *o << "| |";
  for (const auto& l : layouts) *o << " " << l << " |";
  *o << "\n|---|";
  for (size_t i = 0; i < layouts.size(); ++i) *o << "---|";
  *o << "\n";
}

// A method's name in the tables: references say so.
std::string TableName(const std::string& m, const std::set<std::string>& refs) {
  return DisplayName(m) + (refs.count(m) || IsReference(m) ? " (reference)" : "");
}

// Per layout the paired difference of each method to Baseline, marked "slower" when Baseline
// is significantly faster (mean - CI > 0) and "faster" when the method is (mean + CI < 0), if
// the mean shows at the table's precision.
std::string VersusBaselineTable(const Samples& s, const std::vector<std::string>& layouts,
                                const std::vector<std::string>& methods,
                                const std::set<std::string>& refs, int digits) {
  std::ostringstream o;
  LayoutHeader(layouts, &o);
  for (const auto& m : methods) {
    if (m == "baseline") continue;
    o << "| " << TableName(m, refs) << " |";
    for (const auto& l : layouts) {
      const auto lit = s.find(l);
      if (lit == s.end() || !lit->second.count(m) || !lit->second.count("baseline")) {
        o << " - |";
        continue;
      }
      const MeanCi d = PairedDifference(lit->second.at(m), lit->second.at("baseline"));
      // A difference below the table's resolution (identical episodes whose planning wall
      // times differ by milliseconds) is not called slower or faster.
      const bool ci =
          std::isfinite(d.half_width) && std::abs(d.mean) >= 0.5 * std::pow(10.0, -digits);
      o << " " << Fmt(d.mean, digits) << " ± " << Fmt(d.half_width, digits)
        << (ci && d.mean - d.half_width > 0.0 ? " slower" : "")
        << (ci && d.mean + d.half_width < 0.0 ? " faster" : "") << " |";
    }
    o << "\n";
  }
  return o.str();
}

std::string PairedTable(const Samples& s, const std::vector<std::string>& layouts,
                        const std::vector<std::string>& methods, const std::set<std::string>& refs,
                        int digits) {
  std::ostringstream o;
  LayoutHeader(layouts, &o);
  // The best method is chosen among the paper's six methods as they are (no @variant:
  // docs/evaluation.md); references (Oracle, stand-in rows) get a row with their (negative)
  // difference to it. Only variants ran: among the non-reference labels; only references: all.
  std::vector<std::string> candidates, labelled;
  for (const auto& m : methods) {
    if (refs.count(m) || IsReference(m)) continue;
    (m.find('@') == std::string::npos ? candidates : labelled).push_back(m);
  }
  if (candidates.empty()) candidates = labelled;
  if (candidates.empty()) candidates = methods;
  std::map<std::string, std::string> best;
  for (const auto& l : layouts) {
    const auto it = s.find(l);
    best[l] = it == s.end() ? "" : BestMethod(it->second, candidates);
  }
  for (const auto& m : methods) {
    o << "| **" << TableName(m, refs) << "** |";
    for (const auto& l : layouts) {
      const auto lit = s.find(l);
      if (lit == s.end() || !lit->second.count(m) || best[l].empty()) {
        o << " - |";
        continue;
      }
      if (m == best[l]) {
        o << " 0 |";
        continue;
      }
      const MeanCi d = PairedDifference(lit->second.at(m), lit->second.at(best[l]));
      // "*": the best method is statistically superior (mean - CI > 0, Sec. IV-A), by a
      // difference that shows at the table's precision (not wall-time noise between
      // identical episodes).
      const bool superior = std::isfinite(d.half_width) && d.mean - d.half_width > 0.0 &&
                            std::abs(d.mean) >= 0.5 * std::pow(10.0, -digits);
      o << " " << Fmt(d.mean, digits) << " ± " << Fmt(d.half_width, digits)
        << (superior ? " *" : "") << " |";
    }
    o << "\n";
  }
  return o.str();
}

std::string MeansTable(const Samples& s, const std::vector<std::string>& layouts,
                       const std::vector<std::string>& methods, const std::set<std::string>& refs,
                       int digits) {
  std::ostringstream o;
  LayoutHeader(layouts, &o);
  for (const auto& m : methods) {
    o << "| " << TableName(m, refs) << " |";
    for (const auto& l : layouts) {
      const auto lit = s.find(l);
      if (lit == s.end() || !lit->second.count(m)) {
        o << " - |";
        continue;
      }
      std::vector<double> v;
      for (const auto& kv : lit->second.at(m)) v.push_back(kv.second);
      const MeanCi c = MeanWithCi(v);
      o << " " << Fmt(c.mean, digits) << " ± " << Fmt(c.half_width, digits) << " (n=" << c.n
        << ") |";
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace

std::string SummaryMarkdown(const std::vector<EpisodeRow>& rows,
                            const std::vector<std::string>& layouts,
                            const std::vector<std::string>& methods, bool adversarial) {
  const Samples time = Collect(rows, Metric::kTime);
  const Samples replans = Collect(rows, Metric::kReplans);
  const std::set<std::string> refs = ReferenceLabels(rows);
  std::ostringstream o;
  o << "# CoCo-TAMP benchmark summary\n\n";
  o << rows.size() << " episodes" << (adversarial ? " (adversarial placements)" : "")
    << ". Each cell: mean ± 95% confidence interval (Student t) of the paired difference to "
       "the best method (lowest mean among the paper's six; Oracle is a reference) of that layout, "
       "over the households both ran; 0 marks "
       "the best method; * marks mean - CI > 0 (the best method is statistically superior) for a "
       "mean that shows at the table's precision. Time = planning_s (wall) + execution_s "
       "(simulated).\n\n";
  o << "## Table II: cumulative planning and execution time [s] relative to the best method\n\n"
    << PairedTable(time, layouts, methods, refs, 1) << "\n";
  o << "## Table III: number of replans relative to the best method\n\n"
    << PairedTable(replans, layouts, methods, refs, 1) << "\n";

  o << "## Reduction in cumulative time against Baseline\n\n";
  o << "Per layout 1 - mean(method) / mean(Baseline), averaged over the layouts that ran both.\n\n";
  o << "| method | reduction [%] | layouts |\n|---|---|---|\n";
  for (const auto& m : methods) {
    if (m == "baseline") continue;
    double sum = 0.0;
    int n = 0;
    for (const auto& l : layouts) {
      const auto lit = time.find(l);
      if (lit == time.end() || !lit->second.count(m) || !lit->second.count("baseline")) continue;
      std::vector<double> a, b;
      for (const auto& kv : lit->second.at(m)) a.push_back(kv.second);
      for (const auto& kv : lit->second.at("baseline")) b.push_back(kv.second);
      const double mb = MeanWithCi(b).mean;
      if (mb <= 0.0) continue;
      sum += 1.0 - MeanWithCi(a).mean / mb;
      ++n;
    }
    o << "| " << TableName(m, refs) << " | " << (n ? Fmt(100.0 * sum / n, 1) : "n/a") << " | " << n
      << " |\n";
  }
  o << "\n## Cumulative time [s] against Baseline, paired per household\n\n"
    << "Mean ± 95% CI of (method - Baseline); slower / faster: the CI excludes 0.\n\n"
    << VersusBaselineTable(time, layouts, methods, refs, 1) << "\n";
  o << "## Mean cumulative time [s] (mean ± 95% CI of the mean)\n\n"
    << MeansTable(time, layouts, methods, refs, 1) << "\n";
  o << "## Mean replans (mean ± 95% CI of the mean)\n\n"
    << MeansTable(replans, layouts, methods, refs, 2) << "\n";

  o << "## Success and LLM fallbacks\n\n| layout | method | episodes | success | fallback replies "
       "|\n"
       "|---|---|---|---|---|\n";
  for (const auto& l : layouts)
    for (const auto& m : methods) {
      int n = 0, ok = 0, fb = 0;
      for (const auto& r : rows)
        if (r.layout == l && r.method == m) {
          ++n;
          ok += r.success ? 1 : 0;
          fb += r.fallbacks;
        }
      if (n)
        o << "| " << l << " | " << TableName(m, refs) << " | " << n << " | " << ok << " | " << fb
          << " |\n";
    }
  return o.str();
}

namespace {
// The rows with layout "all": every household of the given layouts pooled (seeds are unique
// across layouts, so pairing by seed still pairs the same household).
std::vector<EpisodeRow> Pooled(const std::vector<EpisodeRow>& rows,
                               const std::vector<std::string>& layouts) {
  std::vector<EpisodeRow> out;
  for (const auto& r : rows)
    if (std::find(layouts.begin(), layouts.end(), r.layout) != layouts.end()) {
      out.push_back(r);
      out.back().layout = "all";
    }
  return out;
}
}  // namespace

std::string SummaryCsv(const std::vector<EpisodeRow>& rows_in,
                       const std::vector<std::string>& layouts_in,
                       const std::vector<std::string>& methods) {
  std::vector<EpisodeRow> rows = rows_in;
  const std::vector<EpisodeRow> pooled = Pooled(rows_in, layouts_in);
  rows.insert(rows.end(), pooled.begin(), pooled.end());
  std::vector<std::string> layouts = layouts_in;
  layouts.push_back("all");
  const std::set<std::string> refs = ReferenceLabels(rows_in);
  const Samples time = Collect(rows, Metric::kTime);
  const Samples replans = Collect(rows, Metric::kReplans);
  std::ostringstream o;
  o << "layout,method,display_name,reference,n,successes,fallbacks,time_mean_s,time_ci_s,"
       "replans_mean,replans_ci,time_vs_baseline_mean_s,time_vs_baseline_ci_s,"
       "replans_vs_baseline_mean,replans_vs_baseline_ci,time_reduction_vs_baseline\n";
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string();
    char b[32];
    std::snprintf(b, sizeof(b), "%.6g", v);
    return std::string(b);
  };
  for (const auto& l : layouts)
    for (const auto& m : methods) {
      const auto tl = time.find(l);
      if (tl == time.end() || !tl->second.count(m)) continue;
      int ok = 0, fb = 0;
      for (const auto& r : rows)
        if (r.layout == l && r.method == m) {
          ok += r.success ? 1 : 0;
          fb += r.fallbacks;
        }
      std::vector<double> t, rp;
      for (const auto& kv : tl->second.at(m)) t.push_back(kv.second);
      for (const auto& kv : replans.at(l).at(m)) rp.push_back(kv.second);
      const MeanCi ct = MeanWithCi(t), cr = MeanWithCi(rp);
      o << l << "," << m << "," << DisplayName(m) << ","
        << (refs.count(m) || IsReference(m) ? 1 : 0) << "," << ct.n << "," << ok << "," << fb << ","
        << num(ct.mean) << "," << num(ct.half_width) << "," << num(cr.mean) << ","
        << num(cr.half_width) << ",";
      if (m != "baseline" && tl->second.count("baseline")) {
        const MeanCi dt = PairedDifference(tl->second.at(m), tl->second.at("baseline"));
        const MeanCi dr = PairedDifference(replans.at(l).at(m), replans.at(l).at("baseline"));
        std::vector<double> b;
        for (const auto& kv : tl->second.at("baseline")) b.push_back(kv.second);
        const double mb = MeanWithCi(b).mean;
        o << num(dt.mean) << "," << num(dt.half_width) << "," << num(dr.mean) << ","
          << num(dr.half_width) << "," << (mb > 0 ? num(1.0 - ct.mean / mb) : "");
      } else {
        o << ",,,,";
      }
      o << "\n";
    }
  return o.str();
}

std::string PairedCsv(const std::vector<EpisodeRow>& rows, const std::vector<std::string>& layouts,
                      const std::vector<std::string>& methods) {
  std::ostringstream o;
  o << "layout,reference,method,metric,n,mean,ci\n";
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string();
    char b[32];
    std::snprintf(b, sizeof(b), "%.6g", v);
    return std::string(b);
  };
  for (Metric metric : {Metric::kTime, Metric::kReplans}) {
    const Samples s = Collect(rows, metric);
    for (const auto& l : layouts) {
      const auto lit = s.find(l);
      if (lit == s.end()) continue;
      for (const std::string ref : {"baseline", "mcqa_comodel"}) {
        if (!lit->second.count(ref)) continue;
        for (const auto& m : methods) {
          if (m == ref || !lit->second.count(m)) continue;
          const MeanCi d = PairedDifference(lit->second.at(m), lit->second.at(ref));
          o << l << "," << ref << "," << m << ","
            << (metric == Metric::kTime ? "time_s" : "replans") << "," << d.n << "," << num(d.mean)
            << "," << num(d.half_width) << "\n";
        }
      }
    }
  }
  return o.str();
}

}  // namespace coco::bench
