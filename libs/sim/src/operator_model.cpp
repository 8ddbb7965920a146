#include "intentguide/sim/operator_model.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace intentguide::sim {
namespace {

double minJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 + tau * (-15.0 + 6.0 * tau));
}

Eigen::Vector3d perpendicular(const Eigen::Vector3d& v) {
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ().cross(v);
  if (n.norm() < 1e-9) n = Eigen::Vector3d::UnitX();
  return n.normalized();
}

}  // namespace

const std::vector<std::string>& operatorNames() {
  static const std::vector<std::string> names{"expert", "novice"};
  return names;
}

OperatorProfile operatorProfile(const std::string& name) {
  OperatorProfile p;
  if (name == "expert") return p;
  if (name == "novice") {
    p.name = "novice";
    p.reaction_time = 0.35;
    p.reaction_jitter = 0.08;
    p.fitts_a = 0.9;
    p.fitts_b = 0.70;
    p.duration_cv = 0.20;
    p.curvature = 0.15;
    p.lift = 0.15;
    p.via_distractor_prob = 0.30;
    p.hesitation_prob = 0.35;
    p.hesitation_min = 0.3;
    p.hesitation_max = 0.9;
    p.endpoint_noise = 0.08;
    p.correction_reaction = 0.30;
    p.max_corrections = 10;
    p.change_goal_prob = 0.20;
    p.wrist_alpha_min = 0.15;
    p.wrist_alpha_max = 0.7;
    p.wrist_noise_deg = 8.0;
    p.tremor_amplitude = 0.0004;
    p.arm_stiffness = 180.0;
    p.arm_damping_ratio = 0.6;
    return p;
  }
  throw std::invalid_argument("unknown operator profile '" + name + "' (valid: expert, novice)");
}

OperatorModel::OperatorModel(const OperatorProfile& profile, std::uint64_t seed, int goal, const Pose& handle_rest,
                             double contact_distance)
    : profile_(profile), rng_(seed), goal_(goal), handle_rest_(handle_rest), contact_distance_(contact_distance) {
  for (int axis = 0; axis < 3; ++axis)
    for (int c = 0; c < 3; ++c) {
      tremor_freq_[axis][c] = rng_.uniform(8.0, 12.0);
      tremor_phase_[axis][c] = rng_.uniform(0.0, 2.0 * std::numbers::pi);
    }
  next_decision_ = std::max(0.05, rng_.normal(profile_.reaction_time, profile_.reaction_jitter));
}

double OperatorModel::jittered(double mean, double sd) { return std::max(0.3 * mean, rng_.normal(mean, sd)); }

Eigen::Vector3d OperatorModel::aimPoint(const Object& o) const {
  return o.center + Eigen::Vector3d(0.0, 0.0, 0.5 * o.size.z() + 0.005);
}

double OperatorModel::fittsDuration(double distance, const Object& o) {
  const double width = std::min(o.size.x(), o.size.y()) + 2.0 * contact_distance_;
  const double id = std::log2(distance / width + 1.0);
  const double t = (profile_.fitts_a + profile_.fitts_b * id) * std::exp(rng_.normal(0.0, profile_.duration_cv));
  return std::max(0.25, t);
}

Eigen::Vector3d OperatorModel::plannedEnd() const {
  Eigen::Vector3d p = origin_.position;
  for (const auto& s : segments_) p += s.delta;
  return p;
}

double OperatorModel::lastSegmentEnd() const {
  double end = 0.0;
  for (const auto& s : segments_) end = std::max(end, s.t0 + s.duration);
  return end;
}

void OperatorModel::addSegment(double t0, const Eigen::Vector3d& delta, double duration, double bump_scale, double lift_scale) {
  Segment s;
  s.t0 = t0;
  s.duration = duration;
  s.delta = delta;
  const double d = delta.norm();
  s.bump = perpendicular(delta) * rng_.normal(0.0, profile_.curvature * d) * bump_scale +
           Eigen::Vector3d::UnitZ() * profile_.lift * d * rng_.uniform(0.5, 1.5) * lift_scale;
  segments_.push_back(s);
}

void OperatorModel::addWristTurn(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  // Current planned end orientation: all earlier turns applied to the origin.
  Eigen::Quaterniond end = origin_.orientation;
  for (const auto& s : segments_) end = Eigen::Quaterniond(Eigen::AngleAxisd(s.rot_angle, s.rot_axis)) * end;
  const Eigen::Vector3d z_end = end * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d neutral = origin_.orientation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d u = (to - from).normalized();
  const double alpha = rng_.uniform(profile_.wrist_alpha_min, profile_.wrist_alpha_max);
  Eigen::Vector3d z_des = ((1.0 - alpha) * neutral + alpha * u).normalized();
  const double tilt = rng_.normal(0.0, profile_.wrist_noise_deg * std::numbers::pi / 180.0);
  const Eigen::Vector3d tilt_axis = perpendicular(z_des).normalized();
  z_des = Eigen::AngleAxisd(tilt, Eigen::AngleAxisd(rng_.uniform(0.0, 2.0 * std::numbers::pi), z_des) * tilt_axis) * z_des;
  const Eigen::AngleAxisd turn(Eigen::Quaterniond::FromTwoVectors(z_end, z_des));
  Segment& s = segments_.back();
  s.rot_axis = turn.axis();
  s.rot_angle = turn.angle();
}

void OperatorModel::planReach(double t, const Eigen::Vector3d& from, const Eigen::Vector3d& aim_exact, const Object& goal_obj,
                              double noise_fraction, const std::vector<Object>& objects, bool allow_detours) {
  const double dist = (aim_exact - from).norm();
  const double sd = noise_fraction * dist;
  const Eigen::Vector3d aim = aim_exact + Eigen::Vector3d(rng_.normal(0.0, sd), rng_.normal(0.0, sd), rng_.normal(0.0, 0.5 * sd));
  const Eigen::Vector3d delta = aim - from;
  const double bump = allow_detours ? 1.0 : 0.3;
  const double lift = allow_detours ? 1.0 : 0.0;
  if (allow_detours && objects.size() > 1 && rng_.bernoulli(profile_.via_distractor_prob)) {
    // Pass near the distractor closest to the straight path's midpoint.
    const Eigen::Vector3d mid = from + 0.5 * delta;
    const Object* best = nullptr;
    for (const auto& o : objects)
      if (o.id != goal_obj.id && (!best || (o.center - mid).norm() < (best->center - mid).norm())) best = &o;
    const Eigen::Vector3d via = aimPoint(*best) + Eigen::Vector3d(0.0, 0.0, rng_.uniform(0.05, 0.10)) +
                                rng_.uniform(0.15, 0.35) * (aim - aimPoint(*best));
    const double t1 = fittsDuration((via - from).norm(), *best);
    addSegment(t, via - from, t1, bump, lift);
    addWristTurn(from, aimPoint(*best));
    const double t2_start = t + rng_.uniform(0.6, 0.9) * t1;
    addSegment(t2_start, aim - via, fittsDuration((aim - via).norm(), goal_obj), bump, 0.3 * lift);
    addWristTurn(via, aim_exact);
  } else if (allow_detours && rng_.bernoulli(profile_.hesitation_prob)) {
    const double f = rng_.uniform(0.4, 0.7);
    const double t1 = fittsDuration(f * dist, goal_obj);
    addSegment(t, f * delta, t1, bump, lift);
    addWristTurn(from, aim_exact);
    const double pause = rng_.uniform(profile_.hesitation_min, profile_.hesitation_max);
    addSegment(t + t1 + pause, (1.0 - f) * delta, fittsDuration((1.0 - f) * dist, goal_obj), 0.5 * bump, 0.0);
  } else {
    addSegment(t, delta, fittsDuration(dist, goal_obj), bump, lift);
    addWristTurn(from, aim_exact);
  }
  if (allow_detours && objects.size() > 1 && goal_changes_ == 0 && rng_.bernoulli(profile_.change_goal_prob)) {
    switch_time_ = t + rng_.uniform(0.25, 0.6) * segments_.front().duration;
    int other = rng_.index(static_cast<int>(objects.size()) - 1);
    if (other >= goal_) ++other;
    switch_goal_ = other;
  }
}

OperatorCommand OperatorModel::step(double t, double dt, const std::vector<Object>& objects, const Pose& ee,
                                    const teleop::ClutchMapping& mapping, const Eigen::Vector3d& force) {
  if (goal_ < 0 || goal_ >= static_cast<int>(objects.size())) throw std::out_of_range("OperatorModel: goal index out of range");
  OperatorCommand cmd;
  cmd.clutch = true;
  if (!started_) {
    started_ = true;
    origin_ = ee;
    planned_ = ee;
    cmd.handle = handle_rest_;
    cmd.goal = goal_;
    return cmd;
  }
  // Decisions (the operator sees the scene and the robot).
  if (switch_time_ >= 0.0 && t >= switch_time_) {
    goal_ = switch_goal_;
    ++goal_changes_;
    switch_time_ = -1.0;
    phase_ = Phase::Start;  // replan toward the new goal after a reaction time
    next_decision_ = t + jittered(profile_.reaction_time, profile_.reaction_jitter);
  }
  const Object& target = objects[static_cast<std::size_t>(goal_)];
  if (phase_ == Phase::Start && t >= next_decision_) {
    const bool first = segments_.empty();
    planReach(t, plannedEnd(), aimPoint(target), target, profile_.endpoint_noise, objects, first);
    phase_ = Phase::Moving;
  } else if (phase_ == Phase::Moving && switch_time_ < 0.0 && t >= lastSegmentEnd() + profile_.correction_reaction) {
    if (distanceToObject(target, ee.position) <= contact_distance_ || corrections_ >= profile_.max_corrections) {
      phase_ = Phase::Done;
    } else {
      ++corrections_;
      const Eigen::Vector3d seen_error = aimPoint(target) - ee.position;
      planReach(t, plannedEnd(), plannedEnd() + seen_error, target, 0.6 * profile_.endpoint_noise, objects, false);
    }
  }
  // Planned pose: superposed sub-movements.
  planned_.position = origin_.position;
  planned_.orientation = origin_.orientation;
  for (const auto& s : segments_) {
    const double sv = minJerk((t - s.t0) / s.duration);
    planned_.position += s.delta * sv + s.bump * (4.0 * sv * (1.0 - sv));
    planned_.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(s.rot_angle * sv, s.rot_axis)) * planned_.orientation;
  }
  planned_.orientation.normalize();
  // Arm impedance: deviation from the plan driven by the handle force.
  const double k = profile_.arm_stiffness;
  const double m = profile_.arm_mass;
  const double b = 2.0 * profile_.arm_damping_ratio * std::sqrt(k * m);
  const Eigen::Vector3d acc = (force - b * edot_ - k * e_) / m;
  edot_ += acc * dt;
  e_ += edot_ * dt;
  // Tremor, faded in over the first 0.2 s so the clutch anchor is the rest pose.
  Eigen::Vector3d tremor = Eigen::Vector3d::Zero();
  const double envelope = profile_.tremor_amplitude * (1.0 - std::exp(-t / 0.2));
  for (int axis = 0; axis < 3; ++axis)
    for (int c = 0; c < 3; ++c)
      tremor[axis] += envelope * std::sin(2.0 * std::numbers::pi * tremor_freq_[axis][c] * t + tremor_phase_[axis][c]);
  cmd.handle = mapping.handleFor(planned_);
  cmd.handle.position += tremor + e_;
  cmd.goal = goal_;
  return cmd;
}

}  // namespace intentguide::sim
