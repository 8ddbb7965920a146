#include "intentguide/guidance/potentials.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace intentguide::guidance {

const char* toString(PotentialKind k) noexcept {
  switch (k) {
    case PotentialKind::Paraboloidal: return "paraboloidal";
    case PotentialKind::Conical: return "conical";
    case PotentialKind::Exponential: return "exponential";
    case PotentialKind::Gaussian: return "gaussian";
    case PotentialKind::DualPhase: return "dual_phase";
  }
  return "?";
}

PotentialKind potentialFromString(const std::string& s) {
  for (PotentialKind k : {PotentialKind::Paraboloidal, PotentialKind::Conical, PotentialKind::Exponential,
                          PotentialKind::Gaussian, PotentialKind::DualPhase})
    if (s == toString(k)) return k;
  throw std::invalid_argument("unknown potential '" + s + "' (valid: paraboloidal, conical, exponential, gaussian, dual_phase)");
}

double dualPhaseKatt(const PotentialConfig& c) noexcept {
  return c.sigma * std::exp(c.threshold / c.sigma) / (c.amplitude * c.threshold);
}

double potential(const PotentialConfig& c, double d) noexcept {
  d = std::max(d, 0.0);
  switch (c.kind) {
    case PotentialKind::Paraboloidal: return 0.5 * c.k * d * d;
    case PotentialKind::Conical: return c.k * d;
    case PotentialKind::Exponential: return -c.amplitude * std::exp(-d / c.sigma);
    case PotentialKind::Gaussian: return -c.amplitude * std::exp(-d * d / (2 * c.sigma * c.sigma));
    case PotentialKind::DualPhase:
      if (d <= c.threshold) return -c.amplitude * std::exp(-d / c.sigma);
      return -c.amplitude * std::exp(-c.threshold / c.sigma) + std::log(d / c.threshold) / dualPhaseKatt(c);
  }
  return 0.0;
}

namespace {
double rawMagnitude(const PotentialConfig& c, double d) noexcept {
  switch (c.kind) {
    case PotentialKind::Paraboloidal: return c.k * d;
    case PotentialKind::Conical: return c.k;
    case PotentialKind::Exponential: return c.amplitude / c.sigma * std::exp(-d / c.sigma);
    case PotentialKind::Gaussian: return c.amplitude * d / (c.sigma * c.sigma) * std::exp(-d * d / (2 * c.sigma * c.sigma));
    case PotentialKind::DualPhase:
      if (d <= c.threshold) return c.amplitude / c.sigma * std::exp(-d / c.sigma);
      return 1.0 / (dualPhaseKatt(c) * d);
  }
  return 0.0;
}
}  // namespace

double forceMagnitude(const PotentialConfig& c, double d) noexcept {
  if (!(d > 0.0) || !std::isfinite(d)) return 0.0;
  double m = rawMagnitude(c, d);
  const bool vanishes = c.kind == PotentialKind::Paraboloidal || c.kind == PotentialKind::Gaussian;
  if (!vanishes && c.goal_radius > 0.0 && d < c.goal_radius) {
    const double s = d / c.goal_radius;
    m *= s * s * (3.0 - 2.0 * s);
  }
  return m;
}

Eigen::Vector3d attractiveForce(const PotentialConfig& c, const Eigen::Vector3d& x, const Eigen::Vector3d& g) noexcept {
  const Eigen::Vector3d r = g - x;
  const double d = r.norm();
  if (!(d > 1e-12) || !std::isfinite(d)) return Eigen::Vector3d::Zero();
  return r * (forceMagnitude(c, d) / d);
}

Eigen::Vector3d repulsiveForce(const RepulsionConfig& c, const Eigen::Vector3d& x, const Eigen::Vector3d& obstacle) noexcept {
  if (!c.enabled) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d r = x - obstacle;
  const double rho = r.norm();
  if (!(rho > 1e-9) || rho >= c.rho0 || !std::isfinite(rho)) return Eigen::Vector3d::Zero();
  const double m = std::min(c.max_force, c.eta * (1.0 / rho - 1.0 / c.rho0) / (rho * rho));
  return r * (m / rho);
}

}  // namespace intentguide::guidance
