#pragma once
// Attractive potential fields toward the predicted goal (thesis §4.3), with analytic
// gradients. d = |x − g| (m); the force is F = −∇U = −U'(d)·(x − g)/d, i.e. toward g with
// magnitude U'(d).
//
//   paraboloidal   U = ½ k d²                 |F| = k d
//   conical        U = k d                    |F| = k
//   exponential    U = −A e^(−d/σ)            |F| = (A/σ) e^(−d/σ)
//   gaussian       U = −A e^(−d²/2σ²)         |F| = (A d/σ²) e^(−d²/2σ²)
//   dual_phase     the thesis's law: exponential inside the threshold d_t; beyond it
//                  |F| = 1/(k_att d) with k_att = σ e^(d_t/σ) / (A d_t), so the force is
//                  continuous at d_t; U = U_exp(d_t) + ln(d/d_t)/k_att there.
// Laws whose force does not vanish at d = 0 (conical, exponential, dual_phase) are tapered
// inside `goal_radius` by the smoothstep s(d/r) = 3(d/r)² − 2(d/r)³, so the force is zero
// and continuous at the goal.
#include <Eigen/Core>
#include <string>

namespace intentguide::guidance {

enum class PotentialKind { Paraboloidal, Conical, Exponential, Gaussian, DualPhase };
[[nodiscard]] const char* toString(PotentialKind k) noexcept;
/// "paraboloidal", "conical", "exponential", "gaussian", "dual_phase"; throws std::invalid_argument.
[[nodiscard]] PotentialKind potentialFromString(const std::string& s);

struct PotentialConfig {
  PotentialKind kind{PotentialKind::DualPhase};
  double k{20.0};            ///< paraboloidal N/m, conical N
  double amplitude{2.0};     ///< A (J): exponential, gaussian, dual_phase
  double sigma{0.15};        ///< σ (m)
  double threshold{0.5};     ///< d_t (m), dual_phase
  double goal_radius{0.01};  ///< r (m), taper at the goal
};

/// Potential energy U(d) (J) of the configured law, including the taper's effect only on
/// the force (U itself is untapered).
[[nodiscard]] double potential(const PotentialConfig& c, double d) noexcept;
/// |F| = |∇U| at distance d (N), tapered near the goal.
/// Real-time safe: no allocation, no exceptions, no locks.
[[nodiscard]] double forceMagnitude(const PotentialConfig& c, double d) noexcept;
/// Force on the EE at x toward goal g (N, world frame). Real-time safe: no allocation, no
/// exceptions, no locks.
[[nodiscard]] Eigen::Vector3d attractiveForce(const PotentialConfig& c, const Eigen::Vector3d& x,
                                              const Eigen::Vector3d& g) noexcept;
/// k_att of the dual-phase law (1/(N·m)).
[[nodiscard]] double dualPhaseKatt(const PotentialConfig& c) noexcept;

/// Khatib repulsion from an obstacle at distance rho (m) with influence rho0:
/// |F| = η (1/ρ − 1/ρ0) / ρ² for ρ < ρ0, directed away from the obstacle.
struct RepulsionConfig {
  bool enabled{false};    ///< off in thesis mode
  double eta{0.002};      ///< N·m²
  double rho0{0.08};      ///< m
  double max_force{4.0};  ///< N, cap per obstacle
};
/// Real-time safe: no allocation, no exceptions, no locks.
[[nodiscard]] Eigen::Vector3d repulsiveForce(const RepulsionConfig& c, const Eigen::Vector3d& x,
                                             const Eigen::Vector3d& obstacle) noexcept;

}  // namespace intentguide::guidance
