// coco_plan_task: this planner's task search and plan check on exported PDDL tasks
// (planner.export_dir, coco_bench --export-tasks), for the side-by-side with Fast Downward in
// bench/planner_anchor/ (docs/planner.md, "Measured against Fast Downward").
//
//   coco_plan_task --config config/coco.yaml --list tasks.txt > ours.jsonl
//
// Each line of the list is "DOMAIN PROBLEM [PLAN]". For every line: the problem is parsed and
// grounded with the planner's own parser and grounder, searched with the planner's search
// (planner.heuristic, planner.search_weight, deferred evaluation), timed in-process
// (`--repeat` times, the median kept), and PLAN (if given) is read back and simulated on the
// task. One JSON object per line on stdout: parse_s, ground_s, search_s, status, cost (the
// exported integer units), plan, and plan_valid / plan_cost / plan_reason for PLAN.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "coco/core/cli.h"
#include "coco/core/config.h"
#include "coco/core/util.h"
#include "coco/planner/config.h"
#include "coco/planner/pddl.h"
#include "coco/planner/strips.h"
#include "coco/planner/task_export.h"

using namespace coco::planner;

namespace {

std::string Slurp(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot read '" + path + "'");
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

std::string Json(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (c == '\n') {
      o += "\\n";
      continue;
    }
    o += c;
  }
  return o + "\"";
}

Heuristic HeuristicOf(const std::string& s) {
  if (s == "hadd") return Heuristic::kHAdd;
  if (s == "hmax") return Heuristic::kHMax;
  if (s == "blind") return Heuristic::kBlind;
  return Heuristic::kHff;
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"coco_plan_task: this planner's search and plan check on exported PDDL tasks"};
  std::string list;
  coco::core::ConfigOptions copts;  // section planner
  int repeat = 5;
  bool eager = false;
  coco::core::AddConfigOptions(app, &copts);
  app.add_option("--list", list, "file of lines 'DOMAIN PROBLEM [PLAN]'")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--repeat", repeat, "searches per task; the median time is reported")
      ->check(coco::core::AtLeast(1));
  app.add_flag("--eager", eager, "evaluate the heuristic at generation (not deferred)");
  COCO_CLI_PARSE(app, argc, argv);
  try {
    auto root = coco::core::ConfigReader::FromFiles(copts.files);
    PlannerConfig pc;
    coco::core::ReadSection(root, "planner", &pc);
    if (coco::core::PrintConfigIfAsked(copts)) return 0;
    SearchOptions so;
    so.heuristic = HeuristicOf(pc.heuristic);
    so.weight = pc.search_weight;
    so.lazy = !eager;
    std::ifstream in(list);
    std::string line;
    int failures = 0;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string dom, prob, plan;
      if (!(ls >> dom >> prob)) continue;
      ls >> plan;
      std::ostringstream out;
      out << "{\"problem\": " << Json(prob);
      try {
        const double t0 = coco::core::MonotonicSeconds();
        const Domain d = ParseDomain(Slurp(dom), dom);
        const Problem p = ParseProblem(Slurp(prob), prob, d);
        const double t1 = coco::core::MonotonicSeconds();
        // Ground and search as SolveClassical does, timed apart.
        ClassicalResult first;
        std::vector<double> ground_s, search_s;
        for (int k = 0; k < repeat; ++k) {
          const double a = coco::core::MonotonicSeconds();
          ClassicalResult g = GroundClassical(d, p);
          const double b = coco::core::MonotonicSeconds();
          const SearchResult r = Search(g.task, so);
          const double c = coco::core::MonotonicSeconds();
          ground_s.push_back(b - a);
          search_s.push_back(c - b);
          if (k == 0) {
            first = std::move(g);
            first.search = r;
            for (int act : r.plan)
              first.plan.push_back(first.task.ActionName(act, d, first.objects));
          }
        }
        out << ", \"parse_s\": " << (t1 - t0) << ", \"ground_s\": " << Median(ground_s)
            << ", \"search_s\": " << Median(search_s)
            << ", \"status\": " << Json(ToString(first.search.status))
            << ", \"cost\": " << first.search.cost << ", \"expanded\": " << first.search.expanded
            << ", \"evaluated\": " << first.search.generated
            << ", \"ground_actions\": " << first.task.actions.size() << ", \"plan\": [";
        for (size_t i = 0; i < first.plan.size(); ++i)
          out << (i ? ", " : "") << Json(first.plan[i]);
        out << "]";
        if (!plan.empty()) {
          const PlanCheck pc2 = CheckPlan(d, p, Slurp(plan), plan);
          out << ", \"plan_valid\": " << (pc2.valid ? "true" : "false")
              << ", \"plan_cost\": " << pc2.cost << ", \"plan_reason\": " << Json(pc2.reason);
        }
      } catch (const std::exception& e) {
        ++failures;
        out << ", \"error\": " << Json(e.what());
      }
      std::cout << out.str() << "}" << std::endl;
    }
    return failures ? coco::core::kExitFailed : coco::core::kExitOk;
  } catch (const std::exception& e) {
    std::cerr << "coco_plan_task: " << e.what() << std::endl;
    return coco::core::ExitCodeFor(e);
  }
}
