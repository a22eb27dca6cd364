// The summary files (summary.csv, paired.csv, summary.md) and the figures, drawn by the
// plotting program (scripts/plots/coco_plots.py) from those CSV files.
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>

#include "coco/bench/runner.h"
#include "coco/core/util.h"

extern char** environ;

namespace coco::bench {

namespace fs = std::filesystem;

namespace {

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
// living: the living-in-a-home figure (coco_plots.py living DIR) instead of Figs. 3, 4, 6.
void RunPlots(const std::string& dir, bool adversarial, bool living = false) {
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
  const std::string mode = living ? "living" : "bench";
  const std::string by_hand = ".venv/bin/python scripts/plots/coco_plots.py " + mode + " " + dir +
                              (adversarial && !living ? " --adversarial" : "");
  if (script.empty()) {
    std::cerr << "coco_bench: figures not drawn: scripts/plots/coco_plots.py not found (run "
              << by_hand << " from the repository)\n";
    return;
  }
  std::vector<std::string> args = {python.string(), script.string(), "--quiet", mode, dir};
  if (adversarial && !living) args.push_back("--adversarial");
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

}  // namespace

void WriteSummary(const std::string& out, const std::vector<EpisodeRow>& rows,
                  std::vector<std::string> layouts, std::vector<std::string> methods,
                  bool adversarial, bool figures) {
  std::set<std::string> pl, pm;
  for (const auto& r : rows) {
    pl.insert(r.layout);
    pm.insert(r.method);
  }
  if (layouts.empty()) layouts = Ordered(kAllLayouts, pl);
  if (methods.empty()) methods = Ordered(kAllMethods, pm);
  if (IsLiving(rows)) {
    coco::core::WriteFileAtomic(out + "/living.csv", LivingCsv(rows, layouts, methods));
    coco::core::WriteFileAtomic(out + "/living.md", LivingMarkdown(rows, layouts, methods));
    std::cerr << "coco_bench: " << out << "/living.md and living.csv (living in a home)\n";
    // The single-task tables see each household's first task without memory.
    std::vector<EpisodeRow> first;
    for (const auto& r : rows)
      if (r.task_index == 1 && !r.memory) first.push_back(r);
    coco::core::WriteFileAtomic(out + "/summary.csv",
                                coco::bench::SummaryCsv(first, layouts, methods));
    coco::core::WriteFileAtomic(out + "/paired.csv",
                                coco::bench::PairedCsv(first, layouts, methods));
    coco::core::WriteFileAtomic(out + "/summary.md",
                                coco::bench::SummaryMarkdown(first, layouts, methods, adversarial));
    if (figures) RunPlots(out, adversarial, true);
    return;
  }
  coco::core::WriteFileAtomic(out + "/summary.csv",
                              coco::bench::SummaryCsv(rows, layouts, methods));
  coco::core::WriteFileAtomic(out + "/paired.csv", coco::bench::PairedCsv(rows, layouts, methods));
  coco::core::WriteFileAtomic(out + "/summary.md",
                              coco::bench::SummaryMarkdown(rows, layouts, methods, adversarial));
  if (figures) RunPlots(out, adversarial);
}

}  // namespace coco::bench
