#pragma once
// UR5 (CB3) kinematics on Orocos KDL, from the DH table in ../shared/DESIGN.md.
//
// Frames exposed (ur_kinematics convention, as in ur_description):
//   base_link  = the world frame of this project: B * (DH base), B = diag(-1, -1, 1).
//   tool0      = the DH flange frame: z out of the flange (the EE approach direction used
//                by features and guidance). fk() returns base_link -> tool0.
//   ee_link    = tool0 * E with E = [[0,-1,0],[0,0,-1],[1,0,0]]: x out of the flange
//                (ur_description's ee_link). fkEeLink() returns base_link -> ee_link.
// tool0 and ee_link share their origin, so the published FK position vectors hold for both.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>

#include "intentguide/core/geometry.hpp"

namespace intentguide::robot {

inline constexpr int kJoints = 6;
using Joints = Eigen::Matrix<double, kJoints, 1>;
using Jacobian = Eigen::Matrix<double, 6, kJoints>;

/// Geometry and limits of the arm. Defaults: UR5 CB3.
struct Ur5Params {
  double d1{0.089159}, a2{-0.425}, a3{-0.39225}, d4{0.10915}, d5{0.09465}, d6{0.0823};  ///< DH (m)
  Joints lower{Joints::Constant(-2.0 * 3.14159265358979323846)};                        ///< joint position limits (rad)
  Joints upper{Joints::Constant(2.0 * 3.14159265358979323846)};                         ///< joint position limits (rad)
  Joints max_velocity{Joints::Constant(3.14159265358979323846)};  ///< joint speed limits (rad/s), CB3: 180 deg/s
};

/// Inverse kinematics settings (KDL ChainIkSolverPos_LMA).
struct IkConfig {
  double eps{1e-10};                   ///< LMA stop criterion on the weighted squared error
  int max_iterations{500};             ///< LMA iterations per attempt
  int random_restarts{5};              ///< extra attempts from random seeds after the seeded one fails
  double position_tolerance{1e-5};     ///< accepted residual position error (m)
  double orientation_tolerance{1e-4};  ///< accepted residual orientation error (rad)
  std::uint64_t seed{1};               ///< seed of the restart generator (deterministic)
};

enum class IkResult {
  Success,        ///< solution within tolerance and joint limits
  NoConvergence,  ///< no attempt reached the tolerance (pose out of reach or singular)
  OutsideLimits,  ///< converged only outside the joint limits
};
[[nodiscard]] const char* toString(IkResult r) noexcept;

/// Not thread-safe (KDL solvers keep scratch state): one instance per thread.
class Ur5Kinematics {
 public:
  explicit Ur5Kinematics(const Ur5Params& params = {}, const IkConfig& ik = {});
  ~Ur5Kinematics();
  Ur5Kinematics(const Ur5Kinematics&) = delete;
  Ur5Kinematics& operator=(const Ur5Kinematics&) = delete;

  /// base_link -> tool0.
  [[nodiscard]] Pose fk(const Joints& q) const;
  /// base_link -> ee_link (tool0 * E).
  [[nodiscard]] Pose fkEeLink(const Joints& q) const;
  /// Geometric Jacobian (rows: linear m/s, angular rad/s; base_link frame, reference point tool0 origin).
  [[nodiscard]] Jacobian jacobian(const Joints& q) const;
  /// Yoshikawa manipulability sqrt(det(J Jᵀ)); 0 at a singularity.
  [[nodiscard]] double manipulability(const Joints& q) const;

  /// Solves for joints reaching `target` (base_link -> tool0), seeded from `seed` (e.g. the
  /// current joints), then from random seeds up to `random_restarts` times. The solution is
  /// wrapped by multiples of 2π to lie nearest the seed within the limits.
  [[nodiscard]] IkResult ik(const Pose& target, const Joints& seed, Joints& solution) const;
  /// As ik(), with a per-call number of random restarts (0: seeded attempt only).
  [[nodiscard]] IkResult ik(const Pose& target, const Joints& seed, Joints& solution, int random_restarts) const;

  [[nodiscard]] const Ur5Params& params() const noexcept { return params_; }
  [[nodiscard]] bool withinLimits(const Joints& q) const noexcept;

  /// Frames after each joint: [0] = base_link -> DH base, [k] = base_link -> DH frame k
  /// (k = 1..6, [6] = tool0). Origins lie on the joint axes, not on the link surfaces.
  [[nodiscard]] std::array<Pose, kJoints + 1> jointFrames(const Joints& q) const;

  /// Rotation E of tool0 -> ee_link.
  [[nodiscard]] static Eigen::Matrix3d eeLinkRotation();

 private:
  struct Impl;
  Ur5Params params_;
  IkConfig ik_config_;
  std::unique_ptr<Impl> impl_;
};

/// A capsule: every point within `radius` of the segment a-b (world frame, m).
struct Capsule {
  Eigen::Vector3d a{Eigen::Vector3d::Zero()};
  Eigen::Vector3d b{Eigen::Vector3d::Zero()};
  double radius{0.0};
  /// Distance from `p` to the segment a-b (m).
  [[nodiscard]] double axisDistance(const Eigen::Vector3d& p) const noexcept;
};

inline constexpr int kUr5Capsules = 9;
/// Capsules enclosing the UR5 links (base, shoulder, upper arm, elbow, forearm, wrists 1-3,
/// flange) at joints `q`, from the ur_description link geometry (shoulder offset 0.13585 m,
/// elbow offset 0.1197 m along the joint axes) with each radius grown by `padding` (m).
[[nodiscard]] std::array<Capsule, kUr5Capsules> ur5LinkCapsules(const Ur5Kinematics& kinematics, const Joints& q, double padding);

}  // namespace intentguide::robot
