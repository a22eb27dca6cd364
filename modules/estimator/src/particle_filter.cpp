#include "coco/estimator/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace coco::estimator {

SurfaceParticleFilter::SurfaceParticleFilter(const core::Box& surface, int n, double height_m)
    : surface_(surface), n_(n), height_m_(height_m) {
  if (n <= 0) throw std::invalid_argument("particle filter needs at least one particle");
}

void SurfaceParticleFilter::InitUniform(core::Rng& rng) {
  std::uniform_real_distribution<double> ux(-surface_.half.x(), surface_.half.x());
  std::uniform_real_distribution<double> uy(-surface_.half.y(), surface_.half.y());
  positions_.resize(n_);
  weights_.assign(n_, 1.0 / n_);
  const double z = surface_.half.z() + height_m_;
  for (int i = 0; i < n_; ++i) {
    const double x = ux(rng);
    const double y = uy(rng);
    positions_[i] = surface_.ToWorld(Eigen::Vector3d(x, y, z));
  }
}

void SurfaceParticleFilter::InitFromCells(core::Rng& rng, int nx, int ny,
                                          const std::vector<double>& cell_weights) {
  InitFromCells(rng, nx, ny, cell_weights, -1, Eigen::Vector3d::Zero(), 0.0);
}

void SurfaceParticleFilter::InitFromCells(core::Rng& rng, int nx, int ny,
                                          const std::vector<double>& cell_weights, int focus_cell,
                                          const Eigen::Vector3d& focus, double focus_sigma_m) {
  if (nx < 1 || ny < 1 || cell_weights.size() != static_cast<size_t>(nx) * ny)
    throw std::invalid_argument("InitFromCells: " + std::to_string(cell_weights.size()) +
                                " weights for a " + std::to_string(nx) + " x " +
                                std::to_string(ny) + " grid");
  std::vector<double> cum(cell_weights.size());
  double sum = 0.0;
  for (size_t c = 0; c < cell_weights.size(); ++c) cum[c] = sum += std::max(0.0, cell_weights[c]);
  if (!(sum > 0.0)) return InitUniform(rng);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  positions_.resize(n_);
  weights_.assign(n_, 1.0 / n_);
  const double lx = 2.0 * surface_.half.x() / nx, ly = 2.0 * surface_.half.y() / ny;
  const double z = surface_.half.z() + height_m_;
  for (int i = 0; i < n_; ++i) {
    const size_t c =
        std::min(cum.size() - 1,
                 static_cast<size_t>(std::upper_bound(cum.begin(), cum.end(), u01(rng) * sum) -
                                     cum.begin()));
    if (static_cast<int>(c) == focus_cell) {
      std::normal_distribution<double> g(0.0, 1.0);
      Eigen::Vector3d p = focus;
      p.x() += focus_sigma_m * g(rng);
      p.y() += focus_sigma_m * g(rng);
      Eigen::Vector3d l = surface_.ToLocal(ClipToTop(p));
      l.z() = z;
      positions_[i] = surface_.ToWorld(l);
      continue;
    }
    const int cx = static_cast<int>(c) % nx, cy = static_cast<int>(c) / nx;
    const double x = -surface_.half.x() + (cx + u01(rng)) * lx;
    const double y = -surface_.half.y() + (cy + u01(rng)) * ly;
    positions_[i] = surface_.ToWorld(Eigen::Vector3d(x, y, z));
  }
}

void SurfaceParticleFilter::ApplyDetection(const Eigen::Vector3d& z, double sigma_m) {
  const double inv = 1.0 / (2.0 * sigma_m * sigma_m);
  std::vector<double> logw(positions_.size());
  double best = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < positions_.size(); ++i) {
    // Zero-weight particles (removed by an earlier miss this step) stay removed.
    logw[i] = weights_[i] > 0.0 ? -(positions_[i] - z).squaredNorm() * inv
                                : -std::numeric_limits<double>::infinity();
    best = std::max(best, logw[i]);
  }
  for (size_t i = 0; i < positions_.size(); ++i)
    weights_[i] = std::isfinite(logw[i]) ? std::exp(logw[i] - best) : 0.0;
}

int SurfaceParticleFilter::ApplyMiss(const std::vector<uint8_t>& visible_mask) {
  if (visible_mask.size() != positions_.size()) throw std::logic_error("mask size mismatch");
  int zeroed = 0;
  for (size_t i = 0; i < weights_.size(); ++i) {
    if (visible_mask[i] && weights_[i] > 0.0) {
      weights_[i] = 0.0;
      ++zeroed;
    }
  }
  return zeroed;
}

void SurfaceParticleFilter::ApplyCoLocation(const Eigen::Vector3d& pj, double sim,
                                            double lambda_m) {
  const double a = 0.5 * (1.0 + sim), b = 0.5 * (1.0 - sim);
  for (size_t i = 0; i < weights_.size(); ++i) {
    if (weights_[i] == 0.0) continue;
    const double e = std::exp(-(positions_[i] - pj).norm() / lambda_m);
    weights_[i] *= a * e + b * (1.0 - e);
  }
}

bool SurfaceParticleFilter::Normalize() {
  double sum = 0.0;
  for (double w : weights_) sum += w;
  if (!(sum > 0.0) || !std::isfinite(sum)) return false;
  for (double& w : weights_) w /= sum;
  return true;
}

Eigen::Vector3d SurfaceParticleFilter::ClipToTop(const Eigen::Vector3d& p) const {
  Eigen::Vector3d l = surface_.ToLocal(p);
  l.x() = std::clamp(l.x(), -surface_.half.x(), surface_.half.x());
  l.y() = std::clamp(l.y(), -surface_.half.y(), surface_.half.y());
  // z may jitter upwards a little (config), never below the top face.
  l.z() = std::max(l.z(), surface_.half.z());
  return surface_.ToWorld(l);
}

void SurfaceParticleFilter::Resample(core::Rng& rng, const Eigen::Vector3d& jitter) {
  const int n = n_;
  std::vector<Eigen::Vector3d> out(n);
  std::uniform_real_distribution<double> u01(0.0, 1.0 / n);
  const double r = u01(rng);
  double c = weights_.empty() ? 0.0 : weights_[0];
  size_t i = 0;
  for (int m = 0; m < n; ++m) {
    const double target = r + static_cast<double>(m) / n;
    while (target > c && i + 1 < weights_.size()) c += weights_[++i];
    out[m] = positions_[i];
  }
  std::normal_distribution<double> g(0.0, 1.0);
  const bool jx = jitter.x() > 0, jy = jitter.y() > 0, jz = jitter.z() > 0;
  if (jx || jy || jz) {
    for (auto& p : out) {
      if (jx) p.x() += jitter.x() * g(rng);
      if (jy) p.y() += jitter.y() * g(rng);
      if (jz) p.z() += jitter.z() * g(rng);
      p = ClipToTop(p);
    }
  }
  positions_ = std::move(out);
  weights_.assign(n, 1.0 / n);
}

double SurfaceParticleFilter::VisibleMass(const std::vector<uint8_t>& mask) const {
  double m = 0.0;
  for (size_t i = 0; i < weights_.size(); ++i)
    if (mask[i]) m += weights_[i];
  return std::min(1.0, m);
}

double SurfaceParticleFilter::MassWithin(const Eigen::Vector3d& p, double radius_m) const {
  const double r2 = radius_m * radius_m;
  double m = 0.0;
  for (size_t i = 0; i < weights_.size(); ++i) {
    const Eigen::Vector2d d = positions_[i].head<2>() - p.head<2>();
    if (d.squaredNorm() <= r2) m += weights_[i];
  }
  return std::min(1.0, m);
}

void SurfaceParticleFilter::Set(std::vector<Eigen::Vector3d> positions,
                                std::vector<double> weights) {
  if (positions.size() != weights.size() || static_cast<int>(positions.size()) != n_)
    throw std::invalid_argument("particle set size does not match N");
  positions_ = std::move(positions);
  weights_ = std::move(weights);
}

}  // namespace coco::estimator
