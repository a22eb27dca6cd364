// The household memory (coco/estimator/memory.h): its cell grid, the looks and placements it
// keeps and folds, the forward algorithm over them, and the move-rate posterior; the snapshot
// form (ToJson / FromJson) is memory_json.cpp.
#include "coco/estimator/memory.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

namespace coco::estimator {

namespace {

/// The robot put the object there itself: the chance it is elsewhere right after (spread by
/// the prior).
constexpr double kPlacedElsewhere = 1e-6;
/// A fresh look at a cell whose older sighting it contradicts: seen at least this well.
constexpr double kContradicts = 0.5;

// The forward pass of one class through the entries, in the lazy form
// alpha(x) = g u(x) + m pi(x) (sum 1): a transition scales g and moves mass into m in O(1), a
// look touches only the cells it saw. Returns log P(observations of cls | rate).
// The chance an object in cell i of entry e is in view: the share of its sample points seen,
// saturating at coverage_full (an object shows itself from part of a cell).
double InView(const MemoryEntry& e, size_t i, double coverage_full) {
  return std::min(1.0, e.coverage[i] / coverage_full);
}

// Per entry, the chance of a spurious detection of a class in one given cell. p_fp is a look's
// chance of a spurious detection of the class; it lands in one of the n_view cells the look
// saw, so per cell it is p_fp / n_view. Read per cell, a spurious detection was as likely as a
// real move there, and a remembered object seen elsewhere hardly moved the belief or the rate
// (which came out ~30 % low on the benchmark). The same for every class and rate: computed
// once per set of forward passes.
std::vector<double> SpuriousPerCell(const std::vector<MemoryEntry>& entries, double p_fp,
                                    double coverage_full) {
  std::vector<double> out;
  out.reserve(entries.size());
  for (const MemoryEntry& e : entries) {
    double n_view = 0.0;
    for (size_t i = 0; i < e.coverage.size(); ++i) n_view += InView(e, i, coverage_full);
    out.push_back(p_fp / std::max(1.0, n_view));
  }
  return out;
}

double Forward(const std::vector<MemoryEntry>& entries, const std::vector<int>& first_cell,
               const std::string& cls, const std::vector<double>& pi, double now_s,
               double rate_per_s, double p_fn, const std::vector<double>& spurious,
               double coverage_full, std::vector<double>* alpha_out) {
  const size_t X = pi.size();
  std::vector<double> u(X, 0.0);
  double g = 1.0, m = 1.0, loglik = 0.0;
  bool started = false;
  double t_prev = 0.0;
  auto transition = [&](double t) {
    if (!started) {
      started = true;
    } else {
      const double s = std::exp(-rate_per_s * std::max(0.0, t - t_prev));
      g *= s;
      m = s * m + (1.0 - s);
    }
    t_prev = std::max(t_prev, t);
    if (g < 1e-200) {  // fold the scale into u before it underflows
      for (double& x : u) x *= g;
      g = 1.0;
    }
  };
  std::vector<std::pair<int, double>> touched;  // (cell, likelihood ratio)
  for (size_t k = 0; k < entries.size(); ++k) {
    const MemoryEntry& e = entries[k];
    touched.clear();
    const int c0 = first_cell.at(e.surface);
    const MemoryEntry::Seen* mine = nullptr;
    for (const auto& s : e.seen)
      if (s.cls == cls) mine = &s;
    if (e.kind == MemoryEntry::Kind::kPlaced) {
      transition(e.time_s);
      if (!mine) continue;
      // The robot carried it there: a known move, not a surprise about people (no
      // likelihood), and where it is now is certain up to kPlacedElsewhere.
      std::fill(u.begin(), u.end(), 0.0);
      u[mine->cell] = 1.0 - kPlacedElsewhere;
      g = 1.0;
      m = kPlacedElsewhere;
      continue;
    }
    const double fp_cell = spurious[k];
    if (mine) {
      touched.push_back({mine->cell, (1.0 - p_fn) / fp_cell});  // eq. 6, Det.: Case 1 / Case 2
    } else {
      for (size_t i = 0; i < e.coverage.size(); ++i) {
        const double v = InView(e, i, coverage_full);
        // eq. 6, No Det.: ((1 - v) + v p_fn) / (1 - v p_fp): here / elsewhere (per cell).
        if (v > 0.0)
          touched.push_back(
              {c0 + static_cast<int>(i), (1.0 - v * (1.0 - p_fn)) / (1.0 - v * fp_cell)});
      }
    }
    transition(e.time_s);
    if (touched.empty()) continue;
    double z = 1.0;
    for (const auto& [x, l] : touched) z += (g * u[x] + m * pi[x]) * (l - 1.0);
    if (!(z > 0.0) || !std::isfinite(z)) continue;  // cannot happen for l > 0; stay safe
    for (const auto& [x, l] : touched) {
      const double a = (g * u[x] + m * pi[x]) * l;
      u[x] = (a - m * pi[x]) / g;
    }
    g /= z;
    m /= z;
    loglik += std::log(z);
  }
  if (alpha_out) {
    if (started) transition(now_s);
    alpha_out->resize(X);
    double sum = 0.0;
    for (size_t x = 0; x < X; ++x) sum += (*alpha_out)[x] = std::max(0.0, g * u[x] + m * pi[x]);
    for (double& a : *alpha_out) a = sum > 0.0 ? a / sum : 1.0 / static_cast<double>(X);
  }
  return loglik;
}

}  // namespace

void MemoryConfig::Read(core::ConfigReader& r) {
  r.Get("enabled", &enabled);
  r.Get("cell_m", &cell_m, core::Range::Positive());
  r.Get("max_cells_per_surface", &max_cells_per_surface, core::Range::Between(1, 4096));
  r.Get("max_entries", &max_entries, core::Range::Between(2, 1e7));
  r.Get("move_rate_prior_per_h", &move_rate_prior_per_h, core::Range::Positive());
  r.Get("move_rate_prior_log10_sd", &move_rate_prior_log10_sd, core::Range::Positive());
  r.Get("move_rate_min_per_h", &move_rate_min_per_h, core::Range::Positive());
  r.Get("move_rate_max_per_h", &move_rate_max_per_h, core::Range::Positive());
  r.Get("move_rate_grid", &move_rate_grid, core::Range::Between(2, 1000));
  r.Get("coverage_full", &coverage_full, core::Range::Between(1e-3, 1.0));
  r.Get("occluder_min_p_there", &occluder_min_p_there, core::Range::NonNegative());
  if (!(move_rate_max_per_h > move_rate_min_per_h))
    r.Fail("move_rate_max_per_h", "must be larger than move_rate_min_per_h");
}

HouseholdMemory::HouseholdMemory(const core::Household& known, MemoryConfig cfg, double p_fn,
                                 double p_fp, double particle_height_m)
    : known_(known), cfg_(std::move(cfg)), p_fn_(p_fn), p_fp_(p_fp) {
  if (!(p_fp_ > 0.0) || !(p_fn_ < 1.0))
    throw std::invalid_argument("household memory: needs p_fp > 0 and p_fn < 1");
  for (const auto& s : known_.surfaces) {
    const double lx = 2.0 * s.box.half.x(), ly = 2.0 * s.box.half.y();
    double c = cfg_.cell_m;
    int nx = 1, ny = 1;
    for (;;) {
      nx = std::max(1, static_cast<int>(std::ceil(lx / c - 1e-9)));
      ny = std::max(1, static_cast<int>(std::ceil(ly / c - 1e-9)));
      if (nx * ny <= cfg_.max_cells_per_surface) break;
      c *= 1.25;
    }
    first_cell_.push_back(static_cast<int>(cell_surface_.size()));
    nx_.push_back(nx);
    ny_.push_back(ny);
    std::vector<Eigen::Vector3d> pts;
    const double z = s.box.half.z() + particle_height_m;
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        cell_surface_.push_back(static_cast<int>(nx_.size()) - 1);
        for (int b = 0; b < 2; ++b)
          for (int a = 0; a < 2; ++a) {
            const double x = -s.box.half.x() + (i + 0.25 + 0.5 * a) * lx / nx;
            const double y = -s.box.half.y() + (j + 0.25 + 0.5 * b) * ly / ny;
            pts.push_back(s.box.ToWorld(Eigen::Vector3d(x, y, z)));
          }
      }
    samples_.push_back(std::move(pts));
  }
  const int n = cfg_.move_rate_grid;
  const double lo = std::log10(cfg_.move_rate_min_per_h), hi = std::log10(cfg_.move_rate_max_per_h);
  const double mu = std::log10(cfg_.move_rate_prior_per_h), sd = cfg_.move_rate_prior_log10_sd;
  for (int i = 0; i < n; ++i) {
    const double l = lo + (hi - lo) * i / (n - 1);
    rates_per_h_.push_back(std::pow(10.0, l));
    log_rate_prior_.push_back(-0.5 * (l - mu) * (l - mu) / (sd * sd));
  }
}

size_t HouseholdMemory::ApproxBytes() const {
  size_t b = 0;
  for (const auto& e : entries_) {
    b += sizeof(MemoryEntry) + e.episode.size() + e.coverage.size() * sizeof(double);
    for (const auto& s : e.seen) b += sizeof(MemoryEntry::Seen) + s.cls.size();
  }
  return b;
}

int HouseholdMemory::CellAt(int surface, const Eigen::Vector3d& p) const {
  const core::Box& b = known_.surfaces.at(surface).box;
  const Eigen::Vector3d l = b.ToLocal(p);
  const int nx = nx_[surface], ny = ny_[surface];
  auto idx = [](double v, double half, int n) {
    const double f = half > 0.0 ? (v + half) / (2.0 * half) : 0.5;
    return std::clamp(static_cast<int>(std::floor(f * n)), 0, n - 1);
  };
  return first_cell_[surface] + idx(l.y(), b.half.y(), ny) * nx + idx(l.x(), b.half.x(), nx);
}

void HouseholdMemory::RecordLook(double time_s, const std::string& episode,
                                 const std::map<int, std::vector<double>>& coverage,
                                 const std::vector<Detection>& seen) {
  std::map<int, MemoryEntry> by_surface;
  for (const auto& [s, cov] : coverage) {
    if (s < 0 || s >= static_cast<int>(known_.surfaces.size()) ||
        static_cast<int>(cov.size()) != CellsOf(s))
      throw std::invalid_argument("household memory: coverage of surface " + std::to_string(s) +
                                  " has " + std::to_string(cov.size()) + " cells");
    if (std::none_of(cov.begin(), cov.end(), [](double v) { return v > 0.0; })) continue;
    MemoryEntry& e = by_surface[s];
    e.surface = s;
    e.coverage = cov;
    for (double& v : e.coverage) v = std::clamp(v, 0.0, 1.0);
  }
  for (const auto& d : seen) {
    if (d.surface < 0 || d.surface >= static_cast<int>(known_.surfaces.size())) continue;
    MemoryEntry& e = by_surface[d.surface];
    if (e.coverage.empty()) e.coverage.assign(CellsOf(d.surface), 0.0);
    e.surface = d.surface;
    auto it = std::find_if(e.seen.begin(), e.seen.end(),
                           [&](const MemoryEntry::Seen& x) { return x.cls == d.cls; });
    const MemoryEntry::Seen s{d.cls, CellAt(d.surface, d.position), d.position, d.size};
    if (it == e.seen.end())
      e.seen.push_back(s);
    else
      *it = s;
  }
  // Entries stay in time order whatever the clock did (a restarted simulator starts at 0).
  const double t = std::max(time_s, last_time_s());
  for (auto& [s, e] : by_surface) {
    e.kind = MemoryEntry::Kind::kLook;
    e.time_s = t;
    e.episode = episode;
    // One task, one surface: one entry (the object does not move within a task, so a second
    // look at the same cells carries no new evidence; the union of what was seen does).
    for (size_t i = entries_.size(); i-- > 0;) {
      const MemoryEntry& old = entries_[i];
      if (old.episode != episode) break;
      if (old.kind != MemoryEntry::Kind::kLook || old.surface != s) continue;
      for (size_t c = 0; c < e.coverage.size(); ++c)
        e.coverage[c] = std::max(e.coverage[c], old.coverage[c]);
      for (const auto& o : old.seen)
        if (std::none_of(e.seen.begin(), e.seen.end(),
                         [&](const MemoryEntry::Seen& x) { return x.cls == o.cls; }))
          e.seen.push_back(o);
      entries_.erase(entries_.begin() + static_cast<std::ptrdiff_t>(i));
      break;
    }
    entries_.push_back(std::move(e));
  }
  Fold();
  rate_posterior_.reset();
}

void HouseholdMemory::RecordPlaced(double time_s, const std::string& episode,
                                   const std::string& cls, int surface,
                                   const Eigen::Vector3d& position) {
  if (surface < 0 || surface >= static_cast<int>(known_.surfaces.size()))
    throw std::invalid_argument("household memory: placed on unknown surface " +
                                std::to_string(surface));
  MemoryEntry e;
  e.kind = MemoryEntry::Kind::kPlaced;
  e.time_s = std::max(time_s, last_time_s());
  e.episode = episode;
  e.surface = surface;
  e.seen.push_back({cls, CellAt(surface, position), position});
  entries_.push_back(std::move(e));
  Fold();
  rate_posterior_.reset();
}

void HouseholdMemory::Clear() {
  entries_.clear();
  rate_posterior_.reset();
}

void HouseholdMemory::Fold() {
  while (static_cast<int>(entries_.size()) > cfg_.max_entries) {
    const MemoryEntry old = entries_.front();
    entries_.erase(entries_.begin());
    // Fold the oldest into the next look at its surface: the union of the cells seen, and its
    // sightings unless that newer look saw their cells well and not them.
    for (auto& e : entries_) {
      if (e.kind != MemoryEntry::Kind::kLook || e.surface != old.surface) continue;
      if (old.kind == MemoryEntry::Kind::kLook)
        for (size_t c = 0; c < e.coverage.size(); ++c)
          e.coverage[c] = std::max(e.coverage[c], old.coverage[c]);
      for (const auto& o : old.seen) {
        const bool again = std::any_of(e.seen.begin(), e.seen.end(),
                                       [&](const MemoryEntry::Seen& x) { return x.cls == o.cls; });
        const int local = o.cell - first_cell_[e.surface];
        if (!again && e.coverage[static_cast<size_t>(local)] < kContradicts) e.seen.push_back(o);
      }
      break;
    }
  }
}

std::vector<double> HouseholdMemory::CellPrior(const std::vector<double>& surface_prior) const {
  if (surface_prior.size() != known_.surfaces.size())
    throw std::invalid_argument("household memory: prior over " +
                                std::to_string(surface_prior.size()) + " surfaces, layout has " +
                                std::to_string(known_.surfaces.size()));
  std::vector<double> pi(cell_surface_.size());
  double sum = 0.0;
  for (size_t x = 0; x < pi.size(); ++x) {
    const int s = cell_surface_[x];
    sum += pi[x] = std::max(0.0, surface_prior[s]) / CellsOf(s);
  }
  if (!(sum > 0.0)) throw std::invalid_argument("household memory: prior has no mass");
  for (double& p : pi) p /= sum;
  return pi;
}

std::vector<double> HouseholdMemory::UniformCellPrior() const {
  return CellPrior(std::vector<double>(known_.surfaces.size(), 1.0));
}

std::vector<double> HouseholdMemory::CellBeliefAtRate(const std::string& cls,
                                                      const std::vector<double>& cell_prior,
                                                      double now_s, double rate_per_h,
                                                      double* loglik) const {
  std::vector<double> alpha;
  const double ll =
      Forward(entries_, first_cell_, cls, cell_prior, now_s, rate_per_h / 3600.0, p_fn_,
              SpuriousPerCell(entries_, p_fp_, cfg_.coverage_full), cfg_.coverage_full, &alpha);
  if (loglik) *loglik = ll;
  return alpha;
}

const std::vector<double>& HouseholdMemory::RatePosterior() const {
  if (rate_posterior_) return *rate_posterior_;
  std::set<std::string> classes;
  for (const auto& e : entries_)
    for (const auto& s : e.seen) classes.insert(s.cls);
  const std::vector<double> pi = UniformCellPrior();
  const std::vector<double> spurious = SpuriousPerCell(entries_, p_fp_, cfg_.coverage_full);
  std::vector<double> logw = log_rate_prior_;
  for (const auto& c : classes)
    for (size_t g = 0; g < rates_per_h_.size(); ++g)
      logw[g] += Forward(entries_, first_cell_, c, pi, 0.0, rates_per_h_[g] / 3600.0, p_fn_,
                         spurious, cfg_.coverage_full, nullptr);
  const double best = *std::max_element(logw.begin(), logw.end());
  std::vector<double> w(logw.size());
  double sum = 0.0;
  for (size_t g = 0; g < w.size(); ++g) sum += w[g] = std::exp(logw[g] - best);
  for (double& x : w) x /= sum;
  rate_posterior_ = std::move(w);
  return *rate_posterior_;
}

MoveRateEstimate HouseholdMemory::MoveRate() const {
  const auto& w = RatePosterior();
  MoveRateEstimate m;
  double cum = 0.0;
  bool lo_set = false, hi_set = false;
  for (size_t g = 0; g < w.size(); ++g) {
    m.mean_per_h += w[g] * rates_per_h_[g];
    cum += w[g];
    if (!lo_set && cum >= 0.05) m.lo_per_h = rates_per_h_[g], lo_set = true;
    if (!hi_set && cum >= 0.95) m.hi_per_h = rates_per_h_[g], hi_set = true;
  }
  if (!hi_set) m.hi_per_h = rates_per_h_.back();
  return m;
}

std::vector<double> HouseholdMemory::CellBelief(const std::string& cls,
                                                const std::vector<double>& surface_prior,
                                                double now_s) const {
  const std::vector<double> pi = CellPrior(surface_prior);
  if (entries_.empty()) return pi;
  const auto& w = RatePosterior();
  const std::vector<double> spurious = SpuriousPerCell(entries_, p_fp_, cfg_.coverage_full);
  std::vector<double> out(pi.size(), 0.0);
  std::vector<double> a;
  for (size_t g = 0; g < w.size(); ++g) {
    if (w[g] < 1e-12) continue;  // negligible rates are not worth a pass
    Forward(entries_, first_cell_, cls, pi, now_s, rates_per_h_[g] / 3600.0, p_fn_, spurious,
            cfg_.coverage_full, &a);
    for (size_t x = 0; x < out.size(); ++x) out[x] += w[g] * a[x];
  }
  double sum = 0.0;
  for (double v : out) sum += v;
  for (double& v : out) v /= sum;
  return out;
}

std::optional<RememberedObject> HouseholdMemory::LastSeen(const std::string& cls) const {
  for (auto e = entries_.rbegin(); e != entries_.rend(); ++e)
    for (const auto& s : e->seen)
      if (s.cls == cls)
        return RememberedObject{cls, e->surface, s.position, s.size, e->time_s, 0.0};
  return std::nullopt;
}

std::vector<RememberedObject> HouseholdMemory::Remembered(double now_s) const {
  std::map<std::string, RememberedObject> last;
  for (const auto& e : entries_)
    for (const auto& s : e.seen) {
      RememberedObject& r = last[s.cls];
      r.cls = s.cls;
      r.surface = e.surface;
      r.position = s.position;
      r.size = s.size;
      r.last_seen_s = e.time_s;
    }
  std::vector<RememberedObject> out;
  const std::vector<double> uniform(known_.surfaces.size(), 1.0 / known_.surfaces.size());
  for (auto& [cls, r] : last) {
    const std::vector<double> b = CellBelief(cls, uniform, now_s);
    for (int c = 0; c < CellsOf(r.surface); ++c) r.p_there += b[FirstCell(r.surface) + c];
    out.push_back(r);
  }
  return out;
}

core::MemorySummary HouseholdMemory::Summary(double now_s) const {
  core::MemorySummary m;
  m.layout = known_.name;
  m.entries = static_cast<int>(entries_.size());
  m.bytes = static_cast<int64_t>(ApproxBytes());
  const MoveRateEstimate r = MoveRate();
  m.move_rate_per_h = r.mean_per_h;
  m.move_rate_lo_per_h = r.lo_per_h;
  m.move_rate_hi_per_h = r.hi_per_h;
  for (const auto& o : Remembered(now_s))
    m.objects.push_back({o.cls, known_.surfaces[o.surface].name, o.position, o.last_seen_s,
                         std::clamp(o.p_there, 0.0, 1.0)});
  return m;
}

}  // namespace coco::estimator
