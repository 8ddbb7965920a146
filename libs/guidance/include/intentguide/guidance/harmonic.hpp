#pragma once
// A harmonic potential on a 3D grid over the workspace (Connolly et al. 1990): Laplace's
// equation ∇²φ = 0 solved by successive over-relaxation with φ = 0 on the goal object and
// φ = 1 on the workspace boundary, the table and the other objects (padded). A harmonic
// function has no local minima inside the free space, so following −∇φ always ends at the
// goal and never runs into an obstacle. The field gives the force *direction*; its
// magnitude comes from the configured potential law of the distance to the goal.
#include <Eigen/Core>
#include <vector>

#include "intentguide/core/scene.hpp"
#include "intentguide/guidance/potentials.hpp"

namespace intentguide::guidance {

struct HarmonicConfig {
  Eigen::Vector3d min{0.0, -0.7, 0.0};  ///< workspace box, world frame (m); z min = table
  Eigen::Vector3d max{0.95, 0.7, 0.6};
  double resolution{0.02};        ///< m per cell
  double obstacle_padding{0.02};  ///< m added around non-goal objects
  int max_iterations{3000};
  double tolerance{1e-9};  ///< largest update of an iteration to stop at
  double omega{1.9};       ///< SOR relaxation factor in (1, 2)
};

class HarmonicField {
 public:
  /// Solves the field for `goal` with `obstacles` (the other objects). Allocates and runs at
  /// configure time (about 0.1–1 s), not on the guidance loop.
  HarmonicField(const HarmonicConfig& config, const Object& goal, const std::vector<Object>& obstacles);

  /// φ at x (trilinear; 1 outside the box).
  [[nodiscard]] double value(const Eigen::Vector3d& x) const noexcept;
  /// Unit descent direction −∇φ/|∇φ| at x, zero where undefined (outside, flat, at the goal).
  /// Real-time safe: no allocation, no exceptions, no locks.
  [[nodiscard]] Eigen::Vector3d direction(const Eigen::Vector3d& x) const noexcept;
  /// Force: direction(x) × forceMagnitude(law, |x − goal|) (N, world).
  /// Real-time safe: no allocation, no exceptions, no locks.
  [[nodiscard]] Eigen::Vector3d force(const PotentialConfig& law, const Eigen::Vector3d& x) const noexcept;

  [[nodiscard]] int iterations() const noexcept { return iterations_; }
  [[nodiscard]] double residual() const noexcept { return residual_; }

 private:
  [[nodiscard]] std::size_t index(int i, int j, int k) const noexcept {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(ny_) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(nx_) +
           static_cast<std::size_t>(i);
  }
  [[nodiscard]] double at(int i, int j, int k) const noexcept;
  HarmonicConfig config_;
  Eigen::Vector3d goal_;
  int nx_, ny_, nz_;
  std::vector<double> phi_;
  std::vector<unsigned char> fixed_;
  int iterations_{0};
  double residual_{0.0};
};

}  // namespace intentguide::guidance
