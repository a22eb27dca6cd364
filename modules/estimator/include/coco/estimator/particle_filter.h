// Pose particle filter of one task object on one surface (Sec. III-B-3, Algorithm 1).
// Particles live on the surface's top face (map frame, metres); weights are normalised to
// sum 1 after every step, and after Resample() they are all 1/N again, so n_{s,0} = N and
// the visible fraction of eq. 3 is the visible weight mass.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <vector>

#include "coco/core/geometry.h"
#include "coco/core/util.h"

namespace coco::estimator {

class SurfaceParticleFilter {
 public:
  SurfaceParticleFilter() = default;
  /// `height_m`: particles sit this far above the top face (the centre of a small object).
  SurfaceParticleFilter(const core::Box& surface, int n, double height_m);

  /// N particles uniform on the top face, weights 1/N.
  void InitUniform(core::Rng& rng);
  /// N particles from a piecewise-uniform distribution over an nx x ny grid of equal cells of
  /// the top face (cell j * nx + i spans the i-th x and j-th y interval of the box frame),
  /// `cell_weights` unnormalised; weights 1/N. (The household memory's belief.)
  void InitFromCells(core::Rng& rng, int nx, int ny, const std::vector<double>& cell_weights);
  /// The same, except that particles drawn in cell `focus_cell` (the cell of a remembered
  /// sighting) sit at `focus` + N(0, focus_sigma_m^2) in x and y (clipped to the top face)
  /// instead of uniform in the cell: the memory knows where on the cell the object was seen.
  void InitFromCells(core::Rng& rng, int nx, int ny, const std::vector<double>& cell_weights,
                     int focus_cell, const Eigen::Vector3d& focus, double focus_sigma_m);

  /// Eq. 13: w_i = exp(-d_i^2 / (2 sigma^2)), computed in the log domain so that a detection
  /// far from every particle still ranks them by distance instead of underflowing to 0.
  void ApplyDetection(const Eigen::Vector3d& z, double sigma_m);
  /// Eq. 14: particles with mask[i] = 1 (visible and unoccluded) get weight 0; the others
  /// keep theirs. Returns the number zeroed.
  int ApplyMiss(const std::vector<uint8_t>& visible_mask);
  /// Eq. 15: w_i *= (1+sim)/2 e^{-d/lambda} + (1-sim)/2 (1 - e^{-d/lambda}), d to `pj`.
  void ApplyCoLocation(const Eigen::Vector3d& pj, double sim, double lambda_m);
  /// Normalises the weights; false (weights untouched) if they all vanished.
  bool Normalize();
  /// Low-variance resampling to N, then Gaussian jitter (per axis, map frame x/y/z [m]),
  /// clipped to the top face. Weights become 1/N.
  void Resample(core::Rng& rng, const Eigen::Vector3d& jitter_sigma_m);

  /// Sum of weights with mask[i] = 1 (= n_seen / N after resampling), eq. 3.
  double VisibleMass(const std::vector<uint8_t>& mask) const;
  /// Sum of weights of particles within `radius_m` (xy distance) of `p`.
  double MassWithin(const Eigen::Vector3d& p, double radius_m) const;
  /// The point clipped onto this filter's top-face plane and rectangle.
  Eigen::Vector3d ClipToTop(const Eigen::Vector3d& p) const;

  int size() const { return static_cast<int>(positions_.size()); }
  int n0() const { return n_; }
  const std::vector<Eigen::Vector3d>& positions() const { return positions_; }
  const std::vector<double>& weights() const { return weights_; }
  const core::Box& surface() const { return surface_; }
  double height_m() const { return height_m_; }
  /// Replaces the particle set (snapshot restore). Sizes must match.
  void Set(std::vector<Eigen::Vector3d> positions, std::vector<double> weights);

 private:
  core::Box surface_;
  int n_ = 0;
  double height_m_ = 0.0;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<double> weights_;
};

}  // namespace coco::estimator
