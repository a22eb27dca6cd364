// The household memory: what the robot saw in its home across tasks, and where that says an
// object is now, given that people move things (docs/estimator.md, "Household memory").
//
// Every surface top is cut into a grid of cells. A look keeps, for each surface in view, the
// visible fraction of each cell and the classes detected there; the robot's own placements
// are kept too. For an object class k the memory is a hidden Markov model over cells x:
//
//   between two events dt apart, k stays where it is with probability s = exp(-lambda dt),
//   else people moved it to a cell drawn from its prior pi (common sense: the method's prior,
//   uniform within a surface):     alpha <- s alpha + (1 - s) pi
//   a look that did not see k:      alpha(x) *= (1 - v_x (1 - p_fn)) / (1 - v_x f)       (eq. 6)
//     with v_x = min(1, coverage_x / coverage_full): the chance k in cell x was in view
//   a look that saw k in cell c:    alpha(c) *= (1 - p_fn) / f                           (eq. 6)
//     f = p_fp / max(1, n_view): a look's spurious detection of k (p_fp) lands in one of the
//     n_view = sum_x v_x cells it saw, so per cell it is that much rarer than p_fp
//   the robot put k in cell c:      alpha <- delta_c (a known move: no likelihood)
//
// The move rate lambda (per home) is not a constant: its posterior on a log grid is the prior
// (log-normal, config) times the likelihood of everything the robot saw of every class it has
// seen at least once (the forward algorithm's normalisers: a remembered object seen elsewhere,
// or not seen where it was, is a surprise that favours a larger rate). CellBelief averages the
// forward belief over that posterior.
//
// Bounded: looks of one task at one surface are one entry (the union of the cells seen: the
// object does not move within a task); beyond max_entries the oldest entry is folded into the
// next entry of the same surface (or dropped if there is none).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "coco/core/belief.h"
#include "coco/core/config.h"
#include "coco/core/household.h"

namespace coco::estimator {

struct MemoryConfig {
  /// The deployment default: a robot lives in one home. Off: every task starts from its prior.
  bool enabled = true;
  double cell_m = 0.25;            ///< side of a memory cell on a surface top (at most) [m]
  int max_cells_per_surface = 32;  ///< a grid coarser than cell_m on very large surfaces
  int max_entries = 1024;          ///< entries kept; older ones are folded (file comment)
  /// Prior over the move rate lambda (per object, per hour): log-normal with this median and
  /// this standard deviation of log10(lambda). 0.1 / h: a tenth of the objects moved in an
  /// hour; sd 1: a decade either side is plausible, so a few surprises move it.
  double move_rate_prior_per_h = 0.1;
  double move_rate_prior_log10_sd = 1.0;
  double move_rate_min_per_h = 1e-4;  ///< the grid of lambda [1/h], log-spaced
  double move_rate_max_per_h = 100.0;
  int move_rate_grid = 61;  ///< 10 points a decade: quantiles a factor 1.26 apart
  /// A look's cell coverage (the share of the cell's sample points in view) from which an
  /// object in the cell counts as in view: the miss model of eq. 6 takes
  /// v = min(1, coverage / coverage_full). 1: the share itself. 0.6: fitted to the
  /// simulated detector (coco_bench --coverage-calibration, docs/estimator.md).
  double coverage_full = 0.6;
  /// A remembered object other than the task's is an occluder from the task's start (the
  /// estimator's visibility and the planner's views look past it) while the memory gives
  /// P(still there) >= this. Above 1: only what this task detected occludes.
  double occluder_min_p_there = 0.5;
  void Read(core::ConfigReader& r);
};

/// One remembered event at one surface.
struct MemoryEntry {
  enum class Kind : int { kLook = 1, kPlaced = 2 };
  struct Seen {
    std::string cls;
    int cell = -1;                                       ///< index into the memory's cells
    Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< [m], map
    Eigen::Vector3d size = Eigen::Vector3d::Zero();      ///< the detector's extent; 0 = unknown
  };
  Kind kind = Kind::kLook;
  double time_s = 0.0;  ///< the last event merged into it [s]
  std::string episode;  ///< the task it happened in (looks of one task merge)
  int surface = -1;
  /// kLook: the visible fraction [0,1] of each cell of `surface` (its cells in order).
  std::vector<double> coverage;
  std::vector<Seen> seen;  ///< kLook: classes detected on `surface`; kPlaced: the one placed
};

/// A class the robot has seen, and how sure it still is that it is where it was seen.
struct RememberedObject {
  std::string cls;
  int surface = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< where it was last seen [m]
  Eigen::Vector3d size = Eigen::Vector3d::Zero();      ///< its extent then [m]; 0 = unknown
  double last_seen_s = 0.0;
  double p_there = 0.0;  ///< P(still on that surface now), uniform prior elsewhere
};

struct MoveRateEstimate {
  double mean_per_h = 0.0;  ///< posterior mean of lambda [1/h]
  double lo_per_h = 0.0;    ///< 5 % and 95 % posterior quantiles [1/h]
  double hi_per_h = 0.0;
};

class HouseholdMemory {
 public:
  /// `known`: the layout (cells are cut from its surfaces). p_fn, p_fp: the detector model
  /// (estimator.p_fn, p_fp); particle_height_m: cells' sample points sit this high above the
  /// top (the centre of a small object).
  HouseholdMemory(const core::Household& known, MemoryConfig cfg, double p_fn, double p_fp,
                  double particle_height_m);

  const MemoryConfig& config() const { return cfg_; }
  bool empty() const { return entries_.empty(); }
  size_t size() const { return entries_.size(); }
  const std::vector<MemoryEntry>& entries() const { return entries_; }
  /// Approximate heap size of what is kept [bytes] (bounded by max_entries).
  size_t ApproxBytes() const;
  /// The time of the newest entry (0 when empty) [s].
  double last_time_s() const { return entries_.empty() ? 0.0 : entries_.back().time_s; }

  // The cell grid. Cells of surface s are [FirstCell(s), FirstCell(s) + CellsOf(s)).
  int num_cells() const { return static_cast<int>(cell_surface_.size()); }
  int FirstCell(int surface) const { return first_cell_.at(surface); }
  int CellsOf(int surface) const { return nx_.at(surface) * ny_.at(surface); }
  int GridX(int surface) const { return nx_.at(surface); }
  int GridY(int surface) const { return ny_.at(surface); }
  /// The cell of surface `surface` holding the point (clamped onto the top face).
  int CellAt(int surface, const Eigen::Vector3d& p) const;
  /// 2 x 2 sample points per cell of `surface` (map frame, particle height), cell-major: the
  /// visible fraction of cell i is the share of points 4i..4i+3 that are visible.
  const std::vector<Eigen::Vector3d>& SamplePoints(int surface) const {
    return samples_.at(surface);
  }

  /// A detect's look. `coverage`: surface index -> visible fraction of each of its cells
  /// (from SamplePoints); `seen`: (class, surface, position) of every detection. Looks of the
  /// same episode at a surface merge into one entry.
  struct Detection {
    std::string cls;
    int surface = -1;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Vector3d size = Eigen::Vector3d::Zero();  ///< [m]; 0 = unknown
  };
  void RecordLook(double time_s, const std::string& episode,
                  const std::map<int, std::vector<double>>& coverage,
                  const std::vector<Detection>& seen);
  /// The robot put `cls` down at `position` on `surface` (a successful place).
  void RecordPlaced(double time_s, const std::string& episode, const std::string& cls, int surface,
                    const Eigen::Vector3d& position);
  void Clear();

  /// The belief over cells of class `cls` at `now_s`: its prior over surfaces
  /// (`surface_prior`, household order, summing to 1; uniform over a surface's cells), the
  /// memory as evidence, averaged over the move-rate posterior. Sums to 1.
  std::vector<double> CellBelief(const std::string& cls, const std::vector<double>& surface_prior,
                                 double now_s) const;
  /// The same for one move rate (no averaging) [1/h]; `loglik` (optional) receives the log
  /// likelihood of the class's observations under that rate.
  std::vector<double> CellBeliefAtRate(const std::string& cls,
                                       const std::vector<double>& cell_prior, double now_s,
                                       double rate_per_h, double* loglik = nullptr) const;

  /// The posterior over the move-rate grid (normalised weights), and the grid [1/h].
  const std::vector<double>& RatePosterior() const;
  const std::vector<double>& RateGrid() const { return rates_per_h_; }
  MoveRateEstimate MoveRate() const;
  /// Where `cls` was last seen or put down (surface, position, time; p_there is not computed),
  /// if ever.
  std::optional<RememberedObject> LastSeen(const std::string& cls) const;
  /// Every class seen at least once, with where and how sure the robot still is.
  std::vector<RememberedObject> Remembered(double now_s) const;
  /// What COCO_MEMORY carries: Remembered(now_s), the move rate, the size.
  core::MemorySummary Summary(double now_s) const;

  /// Serialised form (docs/estimator.md, snapshot format): exact (doubles as binary).
  nlohmann::json ToJson() const;
  /// Replaces the content. Throws std::invalid_argument naming the field
  /// ("memory.entries[3].coverage: 12 values, surface 'table' has 8 cells") on a malformed
  /// or foreign (other layout or grid) memory; the content is unchanged then.
  void FromJson(const nlohmann::json& j);

 private:
  void Fold();
  /// Uniform over the household's surfaces (rate learning's prior).
  std::vector<double> UniformCellPrior() const;
  std::vector<double> CellPrior(const std::vector<double>& surface_prior) const;

  core::Household known_;
  MemoryConfig cfg_;
  double p_fn_, p_fp_;
  std::vector<int> nx_, ny_, first_cell_;
  std::vector<int> cell_surface_;
  std::vector<std::vector<Eigen::Vector3d>> samples_;
  std::vector<double> rates_per_h_, log_rate_prior_;
  std::vector<MemoryEntry> entries_;
  mutable std::optional<std::vector<double>> rate_posterior_;  // cache, reset on change
};

}  // namespace coco::estimator
