#include "intentguide/robot/ur5.hpp"

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "intentguide/core/rng.hpp"

namespace intentguide::robot {
namespace {

KDL::JntArray toKdl(const Joints& q) {
  KDL::JntArray out(kJoints);
  out.data = q;
  return out;
}

Pose fromKdl(const KDL::Frame& f) {
  Pose p;
  p.position = Eigen::Vector3d(f.p.x(), f.p.y(), f.p.z());
  double x = 0, y = 0, z = 0, w = 1;
  f.M.GetQuaternion(x, y, z, w);
  p.orientation = Eigen::Quaterniond(w, x, y, z).normalized();
  return p;
}

KDL::Frame toKdl(const Pose& p) {
  const Eigen::Quaterniond q = p.orientation.normalized();
  return KDL::Frame(KDL::Rotation::Quaternion(q.x(), q.y(), q.z(), q.w()),
                    KDL::Vector(p.position.x(), p.position.y(), p.position.z()));
}

}  // namespace

const char* toString(IkResult r) noexcept {
  switch (r) {
    case IkResult::Success: return "success";
    case IkResult::NoConvergence: return "no convergence";
    case IkResult::OutsideLimits: return "outside joint limits";
  }
  return "unknown";
}

// The LMA solver keeps a reference to the chain: Impl owns both and never moves.
struct Ur5Kinematics::Impl {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> lma;
  Rng rng{1};
};

Ur5Kinematics::Ur5Kinematics(const Ur5Params& params, const IkConfig& ik)
    : params_(params), ik_config_(ik), impl_(std::make_unique<Impl>()) {
  using KDL::Frame;
  using KDL::Joint;
  using KDL::Segment;
  constexpr double half_pi = std::numbers::pi / 2.0;
  auto& c = impl_->chain;
  c.addSegment(Segment("base_link_to_dh", Joint(Joint::None), Frame(KDL::Rotation(-1, 0, 0, 0, -1, 0, 0, 0, 1))));
  c.addSegment(Segment("shoulder", Joint(Joint::RotZ), Frame::DH(0.0, half_pi, params.d1, 0.0)));
  c.addSegment(Segment("upper_arm", Joint(Joint::RotZ), Frame::DH(params.a2, 0.0, 0.0, 0.0)));
  c.addSegment(Segment("forearm", Joint(Joint::RotZ), Frame::DH(params.a3, 0.0, 0.0, 0.0)));
  c.addSegment(Segment("wrist1", Joint(Joint::RotZ), Frame::DH(0.0, half_pi, params.d4, 0.0)));
  c.addSegment(Segment("wrist2", Joint(Joint::RotZ), Frame::DH(0.0, -half_pi, params.d5, 0.0)));
  c.addSegment(Segment("wrist3", Joint(Joint::RotZ), Frame::DH(0.0, 0.0, params.d6, 0.0)));
  impl_->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(c);
  impl_->jac = std::make_unique<KDL::ChainJntToJacSolver>(c);
  // All-ones task weights: the default (1,1,1,.01,.01,.01) leaves ~1e-3 rad orientation error.
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
  impl_->lma = std::make_unique<KDL::ChainIkSolverPos_LMA>(c, weights, ik.eps, ik.max_iterations);
  impl_->rng = Rng(ik.seed);
}

Ur5Kinematics::~Ur5Kinematics() = default;

Pose Ur5Kinematics::fk(const Joints& q) const {
  KDL::Frame f;
  impl_->fk->JntToCart(toKdl(q), f);
  return fromKdl(f);
}

std::array<Pose, kJoints + 1> Ur5Kinematics::jointFrames(const Joints& q) const {
  std::array<Pose, kJoints + 1> frames;
  const KDL::JntArray j = toKdl(q);
  for (int k = 0; k <= kJoints; ++k) {
    KDL::Frame f;
    impl_->fk->JntToCart(j, f, k + 1);  // segment 0 is the fixed base_link -> DH base
    frames[static_cast<std::size_t>(k)] = fromKdl(f);
  }
  return frames;
}

double Capsule::axisDistance(const Eigen::Vector3d& p) const noexcept {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

std::array<Capsule, kUr5Capsules> ur5LinkCapsules(const Ur5Kinematics& kinematics, const Joints& q, double padding) {
  constexpr double shoulder_offset = 0.13585;  // ur_description: upper arm along the joint-2 axis
  constexpr double elbow_offset = 0.1197;      // forearm back toward the base along the joint-3 axis
  const auto f = kinematics.jointFrames(q);
  const auto& p = kinematics.params();
  auto at = [&](int k, double x, double y, double z) -> Eigen::Vector3d {
    return f[static_cast<std::size_t>(k)].position + f[static_cast<std::size_t>(k)].orientation * Eigen::Vector3d(x, y, z);
  };
  const double fore_z = shoulder_offset - elbow_offset;
  return {{
      {at(0, 0, 0, 0), at(0, 0, 0, p.d1), 0.075 + padding},                              // base and shoulder pan
      {at(1, 0, 0, 0), at(1, 0, 0, shoulder_offset), 0.075 + padding},                   // shoulder housing
      {at(2, -p.a2, 0, shoulder_offset), at(2, 0, 0, shoulder_offset), 0.06 + padding},  // upper arm
      {at(2, 0, 0, fore_z), at(2, 0, 0, shoulder_offset), 0.06 + padding},               // elbow housing
      {at(3, -p.a3, 0, fore_z), at(3, 0, 0, fore_z), 0.05 + padding},                    // forearm
      {at(3, 0, 0, fore_z), at(3, 0, 0, p.d4), 0.045 + padding},                         // wrist 1
      {at(4, 0, 0, 0), at(4, 0, 0, p.d5), 0.045 + padding},                              // wrist 2
      {at(5, 0, 0, 0), at(5, 0, 0, p.d6), 0.045 + padding},                              // wrist 3
      {at(6, 0, 0, 0), at(6, 0, 0, 0.02), 0.04 + padding},                               // flange / tool mount
  }};
}

Eigen::Matrix3d Ur5Kinematics::eeLinkRotation() {
  Eigen::Matrix3d e;
  e << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return e;
}

Pose Ur5Kinematics::fkEeLink(const Joints& q) const {
  Pose p = fk(q);
  p.orientation = Eigen::Quaterniond(p.orientation.toRotationMatrix() * eeLinkRotation()).normalized();
  return p;
}

Jacobian Ur5Kinematics::jacobian(const Joints& q) const {
  KDL::Jacobian j(kJoints);
  impl_->jac->JntToJac(toKdl(q), j);
  return j.data;
}

double Ur5Kinematics::manipulability(const Joints& q) const {
  const Jacobian j = jacobian(q);
  return std::sqrt(std::max((j * j.transpose()).determinant(), 0.0));
}

bool Ur5Kinematics::withinLimits(const Joints& q) const noexcept {
  return ((q.array() >= params_.lower.array()) && (q.array() <= params_.upper.array())).all();
}

IkResult Ur5Kinematics::ik(const Pose& target, const Joints& seed, Joints& solution) const {
  return ik(target, seed, solution, ik_config_.random_restarts);
}

IkResult Ur5Kinematics::ik(const Pose& target, const Joints& seed, Joints& solution, int random_restarts) const {
  const KDL::Frame goal = toKdl(target);
  bool converged_outside = false;
  Joints start = seed;
  KDL::JntArray out(kJoints);
  for (int attempt = 0; attempt <= random_restarts; ++attempt) {
    if (attempt > 0)
      for (int i = 0; i < kJoints; ++i) start[i] = impl_->rng.uniform(-std::numbers::pi, std::numbers::pi);
    impl_->lma->CartToJnt(toKdl(start), goal, out);
    Joints q = out.data;
    // Wrap each joint by 2π to the representative nearest the caller's seed.
    for (int i = 0; i < kJoints; ++i) {
      const double two_pi = 2.0 * std::numbers::pi;
      q[i] = seed[i] + std::remainder(q[i] - seed[i], two_pi);
      if (q[i] > params_.upper[i]) q[i] -= two_pi;
      if (q[i] < params_.lower[i]) q[i] += two_pi;
    }
    const Pose reached = fk(q);
    const bool ok = (reached.position - target.position).norm() <= ik_config_.position_tolerance &&
                    rotationDistance(reached.orientation, target.orientation) <= ik_config_.orientation_tolerance;
    if (!ok) continue;
    if (!withinLimits(q)) {
      converged_outside = true;
      continue;
    }
    solution = q;
    return IkResult::Success;
  }
  return converged_outside ? IkResult::OutsideLimits : IkResult::NoConvergence;
}

}  // namespace intentguide::robot
