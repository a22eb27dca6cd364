#include "coco/bench/coverage_calibration.h"

#include <cstdio>
#include <fstream>
#include <set>
#include <stdexcept>

#include "coco/estimator/estimator.h"
#include "coco/estimator/memory.h"
#include "coco/estimator/session.h"

namespace coco::bench {
namespace {

// Row 0: coverage exactly 0; row b >= 1: [(b - 1) / 10, b / 10), the last one closed.
int Row(double v) {
  if (!(v > 0.0)) return 0;
  return 1 +
         std::min(CoverageCalibration::kBins - 1, static_cast<int>(v * CoverageCalibration::kBins));
}

void Bounds(int row, double* lo, double* hi) {
  if (row == 0) {
    *lo = *hi = 0.0;
    return;
  }
  *lo = (row - 1) / static_cast<double>(CoverageCalibration::kBins);
  *hi = row / static_cast<double>(CoverageCalibration::kBins);
}

}  // namespace

void CoverageCalibration::Add(const core::Observation& look, const estimator::Session& session,
                              const core::Household& truth) {
  const estimator::Estimator* est = session.estimator();
  const estimator::HouseholdMemory* memory = session.memory();
  if (est == nullptr || memory == nullptr) return;
  const auto coverage = est->CellCoverage(look.camera, *memory);
  std::set<std::string> occluders;
  for (const auto& b : est->Export(1).occluders) occluders.insert(b.name);
  std::set<std::string> detected;
  for (const auto& d : look.detections) detected.insert(d.object_id);
  std::vector<std::pair<int, bool>> samples;
  for (const auto& o : truth.objects) {
    if (o.name == look.robot.held_object) continue;
    if (occluders.count("detected:" + o.name) || occluders.count("remembered:" + o.cls)) continue;
    const int s = truth.SurfaceIndex(o.surface);
    const auto it = coverage.find(s);
    if (s < 0 || it == coverage.end()) continue;
    const int cell = memory->CellAt(s, o.position) - memory->FirstCell(s);
    samples.push_back({Row(it->second.at(static_cast<size_t>(cell))), detected.count(o.name) > 0});
  }
  std::lock_guard<std::mutex> lock(mu_);
  for (const auto& [row, seen] : samples) {
    ++n_[static_cast<size_t>(row)];
    seen_[static_cast<size_t>(row)] += seen;
  }
}

int64_t CoverageCalibration::samples() const {
  std::lock_guard<std::mutex> lock(mu_);
  int64_t n = 0;
  for (int64_t x : n_) n += x;
  return n;
}

void CoverageCalibration::WriteCsv(const std::string& path) const {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write the coverage calibration");
  f << "coverage_lo,coverage_hi,objects,detected,rate\n";
  std::lock_guard<std::mutex> lock(mu_);
  for (int r = 0; r <= kBins; ++r) {
    double lo = 0.0, hi = 0.0;
    Bounds(r, &lo, &hi);
    char rate[32] = "";
    if (n_[r] > 0) std::snprintf(rate, sizeof rate, "%.4f", seen_[r] / static_cast<double>(n_[r]));
    f << lo << "," << hi << "," << n_[r] << "," << seen_[r] << "," << rate << "\n";
  }
  if (!f) throw std::runtime_error(path + ": write failed");
}

std::string CoverageCalibration::Table() const {
  std::string t =
      "| coverage of the object's cell | objects | detected | rate |\n|---|---|---|---|\n";
  std::lock_guard<std::mutex> lock(mu_);
  for (int r = 0; r <= kBins; ++r) {
    double lo = 0.0, hi = 0.0;
    Bounds(r, &lo, &hi);
    char line[160];
    if (r == 0)
      std::snprintf(line, sizeof line, "| 0 | %lld | %lld |", static_cast<long long>(n_[r]),
                    static_cast<long long>(seen_[r]));
    else
      std::snprintf(line, sizeof line, "| %.1f-%.1f | %lld | %lld |", lo, hi,
                    static_cast<long long>(n_[r]), static_cast<long long>(seen_[r]));
    t += line;
    if (n_[r] > 0) {
      std::snprintf(line, sizeof line, " %.3f |\n", seen_[r] / static_cast<double>(n_[r]));
      t += line;
    } else {
      t += " |\n";
    }
  }
  return t;
}

}  // namespace coco::bench
