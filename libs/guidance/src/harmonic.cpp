#include "intentguide/guidance/harmonic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace intentguide::guidance {

HarmonicField::HarmonicField(const HarmonicConfig& c, const Object& goal, const std::vector<Object>& obstacles)
    : config_(c), goal_(goal.center) {
  if (!(c.resolution > 0.0) || !((c.max - c.min).array() > c.resolution * 2).all())
    throw std::invalid_argument("HarmonicField: workspace box must span at least two cells per axis");
  nx_ = static_cast<int>(std::ceil((c.max.x() - c.min.x()) / c.resolution)) + 1;
  ny_ = static_cast<int>(std::ceil((c.max.y() - c.min.y()) / c.resolution)) + 1;
  nz_ = static_cast<int>(std::ceil((c.max.z() - c.min.z()) / c.resolution)) + 1;
  if (static_cast<double>(nx_) * ny_ * nz_ > 5e7)
    throw std::invalid_argument("HarmonicField: grid too large; raise the resolution");
  phi_.assign(static_cast<std::size_t>(nx_) * ny_ * nz_, 1.0);
  fixed_.assign(phi_.size(), 0);
  Object padded_goal = goal;
  padded_goal.size += Eigen::Vector3d::Constant(c.resolution);  // at least one cell
  for (int k = 0; k < nz_; ++k)
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const std::size_t n = index(i, j, k);
        const Eigen::Vector3d p = c.min + c.resolution * Eigen::Vector3d(i, j, k);
        const bool boundary = i == 0 || j == 0 || k == 0 || i == nx_ - 1 || j == ny_ - 1 || k == nz_ - 1;
        bool obstacle = false;
        for (const auto& o : obstacles) obstacle = obstacle || distanceToObject(o, p) <= c.obstacle_padding;
        if (distanceToObject(padded_goal, p) <= 0.5 * c.resolution) {
          phi_[n] = 0.0;
          fixed_[n] = 1;
        } else if (boundary || obstacle) {
          phi_[n] = 1.0;
          fixed_[n] = 1;
        }
      }
  // Start from a distance-based guess; SOR (Gauss-Seidel with over-relaxation).
  for (int k = 1; k < nz_ - 1; ++k)
    for (int j = 1; j < ny_ - 1; ++j)
      for (int i = 1; i < nx_ - 1; ++i)
        if (!fixed_[index(i, j, k)]) phi_[index(i, j, k)] = 0.99;
  const std::size_t sx = 1, sy = static_cast<std::size_t>(nx_), sz = static_cast<std::size_t>(nx_) * ny_;
  for (iterations_ = 1; iterations_ <= c.max_iterations; ++iterations_) {
    double biggest = 0.0;
    for (int k = 1; k < nz_ - 1; ++k)
      for (int j = 1; j < ny_ - 1; ++j)
        for (int i = 1; i < nx_ - 1; ++i) {
          const std::size_t n = index(i, j, k);
          if (fixed_[n]) continue;
          const double avg = (phi_[n - sx] + phi_[n + sx] + phi_[n - sy] + phi_[n + sy] + phi_[n - sz] + phi_[n + sz]) / 6.0;
          const double delta = c.omega * (avg - phi_[n]);
          phi_[n] += delta;
          biggest = std::max(biggest, std::abs(delta));
        }
    residual_ = biggest;
    if (biggest < c.tolerance) break;
  }
  iterations_ = std::min(iterations_, c.max_iterations);
}

double HarmonicField::at(int i, int j, int k) const noexcept {
  i = std::clamp(i, 0, nx_ - 1);
  j = std::clamp(j, 0, ny_ - 1);
  k = std::clamp(k, 0, nz_ - 1);
  return phi_[index(i, j, k)];
}

double HarmonicField::value(const Eigen::Vector3d& x) const noexcept {
  if (!x.allFinite()) return 1.0;
  const Eigen::Vector3d g = (x - config_.min) / config_.resolution;
  if ((g.array() < 0).any() || g.x() > nx_ - 1 || g.y() > ny_ - 1 || g.z() > nz_ - 1) return 1.0;
  const int i = std::min(static_cast<int>(g.x()), nx_ - 2), j = std::min(static_cast<int>(g.y()), ny_ - 2),
            k = std::min(static_cast<int>(g.z()), nz_ - 2);
  const double fx = g.x() - i, fy = g.y() - j, fz = g.z() - k;
  double v = 0.0;
  for (int dz = 0; dz < 2; ++dz)
    for (int dy = 0; dy < 2; ++dy)
      for (int dx = 0; dx < 2; ++dx)
        v += at(i + dx, j + dy, k + dz) * (dx ? fx : 1 - fx) * (dy ? fy : 1 - fy) * (dz ? fz : 1 - fz);
  return v;
}

Eigen::Vector3d HarmonicField::direction(const Eigen::Vector3d& x) const noexcept {
  const double h = 0.5 * config_.resolution;
  Eigen::Vector3d grad;
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = h;
    grad[a] = (value(x + e) - value(x - e)) / (2 * h);
  }
  const double n = grad.norm();
  if (!(n > 1e-12) || !std::isfinite(n)) return Eigen::Vector3d::Zero();
  return -grad / n;
}

Eigen::Vector3d HarmonicField::force(const PotentialConfig& law, const Eigen::Vector3d& x) const noexcept {
  return direction(x) * forceMagnitude(law, (x - goal_).norm());
}

}  // namespace intentguide::guidance
