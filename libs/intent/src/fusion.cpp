#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <type_traits>
#include <vector>

#include <Eigen/Eigenvalues>

#include "intentguide/core/geometry.hpp"
#include "intentguide/intent/predictor.hpp"
#include "probability_utils.hpp"

namespace intentguide::intent {
namespace {

using detail::acceptSample;
using detail::softmaxInPlace;
using detail::uniform;
using detail::validSample;

// The angle rules: p_k ∝ exp(−∠(direction, object k − ee) / scale).
void angleRule(const Eigen::Vector3d& direction, const Sample& s, double scale, double* p) noexcept {
  for (int k = 0; k < s.count; ++k) p[k] = -angleBetween(direction, s.objects[k] - s.ee) / scale;
  softmaxInPlace(p, s.count);
}

// One step of a causal first-order low-pass of x, time constant tau (s), dt (s) since the last.
template <class T>  // double or Eigen::Vector3d
T lowPass(const T& y, const std::type_identity_t<T>& x, double tau, double dt) noexcept {
  return tau + dt > 0 ? T(y + dt / (tau + dt) * (x - y)) : x;  // tau 0: no low-pass, even at dt 0
}

// Interval since the last sample, bounded (first sample, stamps going back, long gaps).
double stepTime(double& last_t, double t) noexcept {
  if (!std::isfinite(t)) return 0.0;
  const double dt = last_t > -1e17 ? std::clamp(t - last_t, 0.0, 1.0) : 0.0;
  last_t = t;
  return dt;
}

// Up for the approach segments from the objects' layout (FusionConfig::infer_up): the normal of
// the plane their centres lie on, toward the hand; +z where the layout does not tell.
Eigen::Vector3d upFromLayout(const Eigen::Vector3d* objects, int n, const Eigen::Vector3d& hand) noexcept {
  constexpr double kMaxThickness = 0.02, kMinSpread = 0.03, kMinSide = 0.1;
  if (n < 4) return Eigen::Vector3d::UnitZ();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int k = 0; k < n; ++k) centre += objects[k];
  centre /= n;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int k = 0; k < n; ++k) cov += (objects[k] - centre) * (objects[k] - centre).transpose();
  cov /= n;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);  // eigenvalues ascending
  if (eig.info() != Eigen::Success || !cov.allFinite()) return Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d& l = eig.eigenvalues();
  if (l(0) > kMaxThickness * kMaxThickness || l(1) < kMinSpread * kMinSpread) return Eigen::Vector3d::UnitZ();
  Eigen::Vector3d normal = eig.eigenvectors().col(0).normalized();
  const double side = normal.dot(hand - centre);
  if (side < 0) normal = -normal;
  if (std::abs(side) < kMinSide || normal.z() >= std::cos(std::numbers::pi / 4)) return Eigen::Vector3d::UnitZ();
  return normal;
}

class Angle final : public Predictor {
 public:
  explicit Angle(const AngleConfig& c) : c_(c) {}
  std::string name() const override { return "angle"; }
  void reset(int n) override { n_ = n; }
  bool update(const Sample& s, double* p) noexcept override {
    if (!validSample(s, n_) || !s.has_rotation) {
      uniform(p, std::max(n_, 1));
      return false;
    }
    angleRule(s.rotation * Eigen::Vector3d::UnitZ(), s, c_.scale, p);
    return true;
  }

 private:
  AngleConfig c_;
  int n_{0};
};

class Heading final : public Predictor {
 public:
  explicit Heading(const HeadingConfig& c) : c_(c) {}
  std::string name() const override { return "heading"; }
  void reset(int n) override {
    n_ = n;
    last_t_ = -1e18;
    velocity_.setZero();
    heading_.setZero();
  }
  bool update(const Sample& s, double* p) noexcept override {
    if (!acceptSample(s, n_, p)) return false;
    const double dt = stepTime(last_t_, s.t);
    if (dt > 0) velocity_ += dt / (c_.tau + dt) * ((s.ee - last_) / dt - velocity_);
    last_ = s.ee;
    if (velocity_.norm() >= c_.min_speed) heading_ = velocity_.normalized();
    if (heading_.squaredNorm() == 0) {
      uniform(p, n_);
      return false;
    }
    angleRule(heading_, s, c_.scale, p);
    return true;
  }

 private:
  HeadingConfig c_;
  int n_{0};
  double last_t_{-1e18};
  Eigen::Vector3d last_{Eigen::Vector3d::Zero()}, velocity_{Eigen::Vector3d::Zero()}, heading_{Eigen::Vector3d::Zero()};
};

class Fusion final : public Predictor {
 public:
  explicit Fusion(const FusionConfig& c) : c_(c) {}
  std::string name() const override { return "fusion"; }
  /// ln p(observations so far): the normalisers of every evidence update, with each step's
  /// path length as MaxEnt's cost (−β·w·|step|), so filters fed the same poses through different
  /// points of the hand can be compared.
  [[nodiscard]] double logEvidence() const noexcept { return log_evidence_; }
  /// rad: how far the wrist has turned so far, each turn times its coherence with the last.
  [[nodiscard]] double turned() const noexcept { return turned_; }
  /// This filter's state becomes `other`'s (same object count): no allocation.
  void copyState(const Fusion& other) noexcept { *this = other; }
  // belief_[m·n + k]: log P(goal k, wrist m), m = 0 uninformative, 1 informative (the axis
  // closer to the goal than to the others), 2 aimed (also within a few degrees of it; only
  // with wrist_kappa > 0).
  void reset(int n) override {
    n_ = n;
    wrists_ = c_.wrist_kappa > 0 ? 3 : 2;
    const double prior = std::clamp(c_.axis_prior, 1e-6, 1.0 - 1e-6);
    const double aimed = wrists_ == 3 ? std::clamp(c_.aimed_prior, 1e-6, 1.0 - 1e-6) : 0.0;
    const double ln_n = std::log(static_cast<double>(std::max(n, 1)));
    approaches_ = c_.above_prior > 0 ? 2 : 1;
    const double above = std::clamp(c_.above_prior, 1e-6, 1.0 - 1e-6);
    belief_.assign(static_cast<std::size_t>(approaches_ * wrists_) * static_cast<std::size_t>(std::max(n, 0)), 0.0);
    axis_cos_.assign(static_cast<std::size_t>(std::max(n, 0)), 0.0);
    for (int a = 0; a < approaches_; ++a) {
      const double ln_a = approaches_ == 1 ? 0.0 : std::log(a == kAbove ? above : 1.0 - above);
      for (int k = 0; k < n; ++k) {
        at(a, kUninformative, k) = ln_a + std::log(1.0 - prior) - ln_n;
        at(a, kRelative, k) = ln_a + std::log(prior * (1.0 - aimed)) - ln_n;
        if (wrists_ == 3) at(a, kAimed, k) = ln_a + std::log(prior * aimed) - ln_n;
      }
    }
    up_ = Eigen::Vector3d::UnitZ();
    last_t_ = -1e18;
    log_evidence_ = 0.0;
    turned_ = 0.0;
    started_ = false;
    scored_ = false;
    cued_ = false;
    moved_ = 0.0;
    cues_.assign(static_cast<std::size_t>(std::max(n, 0)), 0.0);
    near_start_.assign(static_cast<std::size_t>(approaches_) * static_cast<std::size_t>(std::max(n, 0)), 0.0);
    since_step_ = 1e9;
    heading_.setZero();
    coherence_ = step_weight_ = 1.0;
    objects_.assign(static_cast<std::size_t>(std::max(n, 0)), Eigen::Vector3d::Zero());
    to_goal_.assign(static_cast<std::size_t>(approaches_) * static_cast<std::size_t>(std::max(n, 0)), Eigen::Vector3d::Zero());
    axis_.setZero();
    turn_anchor_.setZero();
    last_turn_.setZero();
    turn_coherence_ = 1.0;
    scores_.assign(static_cast<std::size_t>(std::max(n, 0)), 0.0);
    velocity_.setZero();
    stop_.setZero();
    origin_.setZero();
    speed_ = decel_ = stop_weight_ = 0.0;
    stopping_ = moving_ = false;
    bend_.setZero();
    bend_coherence_ = 0.0;
    start_.setZero();
    raw_count_ = 0;
    noise_sq_ = 0.0;
  }
  bool update(const Sample& in, double* p) noexcept override {
    if (!acceptSample(in, n_, p)) return false;
    const double dt = stepTime(last_t_, in.t);
    const double a_obj = c_.object_tau > 0 && started_ ? dt / (c_.object_tau + dt) : 1.0;
    for (int k = 0; k < n_; ++k) {
      auto& o = objects_[static_cast<std::size_t>(k)];
      o += a_obj * (in.objects[k] - o);
    }
    Sample s = in;
    s.objects = objects_.data();
    if (!started_) {
      filtered_ = anchor_ = slow_ = slow_anchor_ = path_ = path_anchor_ = origin_ = start_ = s.ee;
      up_ = c_.infer_up ? upFromLayout(s.objects, n_, s.ee) : Eigen::Vector3d::UnitZ();
      started_ = true;
    } else {
      const Eigen::Vector3d before = filtered_;
      filtered_ = lowPass(filtered_, s.ee, c_.position_tau, dt);
      if (c_.w_stop > 0 && dt > 0) stopPoint(before, dt);
      slow_ = c_.trigger_tau > 0 ? lowPass(slow_, s.ee, c_.trigger_tau, dt) : filtered_;
      const Eigen::Vector3d path_before = path_;
      path_ = c_.hazard_tau > 0 ? lowPass(path_, s.ee, c_.hazard_tau, dt) : filtered_;
      moved_ = (path_ - path_before).norm();
      if (!stopping_ && c_.stop_hold > 0) stop_weight_ *= std::exp(-moved_ / c_.stop_hold);
    }
    if (c_.onset > 0) trackNoise(s.ee, dt);
    since_step_ += dt;
    leak(c_.hazard_per_s * dt);
    const Eigen::Vector3d moved = filtered_ - anchor_;
    const double len = moved.norm();
    for (int a = 0; a < approaches_; ++a)
      for (int k = 0; k < n_; ++k) to_goal_[goalIndex(a, k)] = toGoal(s.objects[k], filtered_, a);
    const Eigen::Vector3d raw_axis = s.rotation * Eigen::Vector3d::UnitZ();
    if (axis_.squaredNorm() == 0 || c_.axis_tau <= 0)
      axis_ = raw_axis;
    else
      axis_ = lowPass(axis_, raw_axis, c_.axis_tau, dt).normalized();
    const Eigen::Vector3d& axis = axis_;
    if (s.has_rotation && c_.kappa_axis_per_s > 0 && dt > 0) axisEvidence(axis, s, c_.kappa_axis_per_s * dt);
    if (s.has_rotation && c_.wrist_kappa > 0 && dt > 0) wristEvidence(axis, s, dt / std::max(c_.wrist_obs, 1e-6));
    if (s.has_rotation && c_.rotation_beta > 0) turnEvidence(axis, s);
    if ((slow_ - slow_anchor_).norm() >= stepLength() && len > 0) {
      const double w = coherenceWeight(coherence_, heading_, moved / len);
      step_weight_ = w;
      log_evidence_ -= w * c_.beta * len;
      leak(w * c_.hazard_per_m * (c_.hazard_tau > 0 ? (path_ - path_anchor_).norm() : len));
      path_anchor_ = path_;
      for (int a = 0; a < approaches_; ++a)
        for (int k = 0; k < n_; ++k) {
          const double progress = w * c_.beta * (toGoal(s.objects[k], anchor_, a).norm() - toGoalNow(a, k).norm());
          for (int m = 0; m < wrists_; ++m) at(a, m, k) += progress;
        }
      if (s.has_rotation && c_.kappa_axis > 0)
        axisEvidence(axis, s, c_.kappa_axis * len);  // per metre travelled
      else
        normalise();
      bendStep(moved / len);
      heading_ = moved / len;
      anchor_ = filtered_;
      slow_anchor_ = slow_;
      since_step_ = 0.0;
    }
    const double step_w =
        heading_.squaredNorm() > 0 ? step_weight_ * std::max(0.0, 1.0 - since_step_ / std::max(c_.heading_fade, 1e-6)) : 0.0;
    const double heading_w = step_w * c_.w_heading;
    const double bend_w = bend_.squaredNorm() > 1e-18 ? step_w * c_.w_curve * bendCoherence() : 0.0;
    const Eigen::Vector3d bend_dir = bend_w > 0 ? Eigen::Vector3d(bend_.normalized()) : Eigen::Vector3d::Zero();
    const double onset_w = onsetWeight(len);
    // p[k] holds P(goal k) first; the score is built on it.
    double informative = 0, total = 0;
    std::array<double, 2> mass{0.0, 0.0};  // P(approach a), unnormalised
    for (int k = 0; k < n_; ++k) {
      p[k] = 0;
      for (int a = 0; a < approaches_; ++a) {
        const double g = onset_w > 0 ? onset_w * (toGoal(s.objects[k], anchor_, a).norm() - toGoalNow(a, k).norm())
                                     : 0.0;  // the step under way (onset)
        double b1 = 0;
        for (int m = kRelative; m < wrists_; ++m) b1 += std::exp(at(a, m, k) + g);
        informative += b1;
        const double pk = std::exp(at(a, kUninformative, k) + g) + b1;
        mass[static_cast<std::size_t>(a)] += pk;
        p[k] += pk;
      }
      total += p[k];
    }
    const double u = moved_ + std::max(c_.cue_rest_speed, 0.0) * dt;  // the cues' low-pass over path
    const double cue_gain = u > 0 ? u / (c_.cue_path + u) : 0.0;
    informative = s.has_rotation && c_.w_axis != 0 && total > 0 ? c_.w_axis * std::pow(informative / total, 3.0) : 0.0;
    for (int k = 0; k < n_; ++k) {
      const Eigen::Vector3d rel = s.objects[k] - filtered_;
      double cues = 0;
      for (int a = 0; a < approaches_; ++a) {  // the cues under each approach, by its posterior
        const double pa = approaches_ == 1 || !(total > 0) ? 1.0 : mass[static_cast<std::size_t>(a)] / total;
        const Eigen::Vector3d& to = toGoalNow(a, k);
        double cue = -c_.w_near * std::log(to.norm() + c_.near_m);
        if (c_.near_from_start != 0) {
          auto& near_start = near_start_[goalIndex(a, k)];
          if (!cued_) near_start = std::log(to.norm() + c_.near_m);  // the first sample: where the hand started
          cue += c_.near_from_start * c_.w_near * near_start;
        }
        if (heading_w > 0) cue += heading_w * cosTo(heading_, to);
        if (bend_w > 0) cue += bend_w * cosTo(bend_dir, to);
        if (stop_weight_ > 0) cue -= stop_weight_ * std::log(toGoal(s.objects[k], stop_, a).norm() + c_.near_m);
        cues += pa * cue;
      }
      if (informative > 0) cues += informative * axisCue(axis, rel);
      if (c_.cue_path > 0) {
        auto& lp = cues_[static_cast<std::size_t>(k)];
        lp = cued_ ? lp + cue_gain * (cues - lp) : cues;
        cues = lp;
      }
      p[k] = std::log(std::max(p[k], 1e-300)) + cues;
    }
    cued_ = true;
    if (c_.score_tau > 0) {  // log-scores relative to their maximum, low-passed (the first sample sets them)
      double mx = p[0];
      for (int k = 1; k < n_; ++k) mx = std::max(mx, p[k]);
      const double a_score = scored_ ? dt / (c_.score_tau + dt) : 1.0;
      for (int k = 0; k < n_; ++k) {
        auto& sc = scores_[static_cast<std::size_t>(k)];
        sc += a_score * (std::max(p[k] - mx, -50.0) - sc);
        p[k] = sc;
      }
      scored_ = true;
    }
    softmaxInPlace(p, n_);
    return true;
  }

 private:
  // The wrist's evidence, concentration `kappa`: the informative hypothesis gains
  // kappa·cue_k − ln Σ exp(kappa·cue), the uninformative one −ln n (the axis uniform over goals).
  void axisEvidence(const Eigen::Vector3d& axis, const Sample& s, double kappa) noexcept {
    double mx = -1e300;
    for (int k = 0; k < n_; ++k) {
      axis_cos_[static_cast<std::size_t>(k)] = axisCue(axis, s.objects[k] - filtered_);
      mx = std::max(mx, kappa * axis_cos_[static_cast<std::size_t>(k)]);
    }
    double sum = 0;
    for (int k = 0; k < n_; ++k) sum += std::exp(kappa * axis_cos_[static_cast<std::size_t>(k)] - mx);
    const double ln_z = mx + std::log(sum), ln_n = std::log(static_cast<double>(n_));
    for (int a = 0; a < approaches_; ++a)
      for (int k = 0; k < n_; ++k) {
        at(a, kUninformative, k) -= ln_n;
        for (int m = kRelative; m < wrists_; ++m) at(a, m, k) += kappa * axis_cos_[static_cast<std::size_t>(k)] - ln_z;
      }
    normalise();
  }
  // From x to the nearest point of object o's approach segment under approach hypothesis a (o
  // up to approach_m above it; from above: up to above_m).
  [[nodiscard]] Eigen::Vector3d toGoal(const Eigen::Vector3d& o, const Eigen::Vector3d& x, int a) const noexcept {
    const Eigen::Vector3d g =
        o + up_ * std::clamp(up_.dot(x - o), 0.0, a == kAbove ? std::max(c_.above_m, c_.approach_m) : c_.approach_m);
    return g - x;
  }
  // toGoal(object k, filtered_, a), computed once per sample (update).
  [[nodiscard]] const Eigen::Vector3d& toGoalNow(int a, int k) const noexcept { return to_goal_[goalIndex(a, k)]; }
  [[nodiscard]] std::size_t goalIndex(int a, int k) const noexcept {
    return static_cast<std::size_t>(a) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(k);
  }
  // The point where the hand would stop at its present deceleration, and the weight of its cue.
  void stopPoint(const Eigen::Vector3d& before, double dt) noexcept {
    velocity_ = lowPass(velocity_, (filtered_ - before) / dt, c_.stop_velocity_tau, dt);
    const double speed = velocity_.norm();
    if (moving_) decel_ = lowPass(decel_, (speed_ - speed) / dt, c_.decel_tau, dt);
    speed_ = speed;
    moving_ = true;
    if (speed <= c_.stop_min_speed) origin_ = filtered_;
    const bool stopping = speed > c_.stop_min_speed && decel_ > c_.stop_min_decel;
    if (stopping) {
      // A bell-shaped stroke has no more left after its peak speed than it has behind it.
      const double left = std::min({c_.stop_max, speed * speed / (2.0 * decel_), (filtered_ - origin_).norm()});
      const Eigen::Vector3d e = filtered_ + velocity_ / speed * left;
      stop_ = stop_weight_ > 0 ? lowPass(stop_, e, c_.stop_tau, dt) : e;
    }
    const double coherent = c_.stop_coherent && c_.coherence_gain > 0 ? std::clamp(coherence_, 0.0, 1.0) : 1.0;
    stopping_ = stopping;
    if (stopping || c_.stop_hold <= 0)  // else held: it fades with the path (update)
      stop_weight_ = lowPass(stop_weight_, stopping ? c_.w_stop * coherent : 0.0, c_.stop_tau, dt);
  }
  // The position noise: the low-passed squared length of the samples' second differences
  // (6σ² per axis for white noise; motion adds a·dt², which errs toward more noise).
  void trackNoise(const Eigen::Vector3d& x, double dt) noexcept {
    if (raw_count_ >= 2) {
      const double e2 = (x - 2.0 * raw_[0] + raw_[1]).squaredNorm();
      noise_sq_ = raw_count_ == 2 ? e2 : lowPass(noise_sq_, e2, kNoiseTau, dt);
    }
    raw_[1] = raw_[0];
    raw_[0] = x;
    raw_count_ = std::min(raw_count_ + 1, 3);
  }
  // The onset's weight on the step under way (FusionConfig::onset): β·w, fading with the
  // distance from the start, gated by the displacement `len` against the noise.
  [[nodiscard]] double onsetWeight(double len) const noexcept {
    if (c_.onset <= 0 || raw_count_ < 3) return 0.0;
    const double noise = std::sqrt(noise_sq_ / 6.0);  // the RMS length of the noise vector
    const double gate = std::clamp(len / (c_.onset_noise * noise + 1e-9) - 1.0, 0.0, 1.0);
    return gate * std::exp(-(filtered_ - start_).norm() / c_.onset) * step_weight_ * c_.beta;
  }
  // The step: `step`, or with min_step > 0 from min_step (coherent motion) up to step (steps
  // that go back and forth: sensor noise).
  [[nodiscard]] double stepLength() const noexcept {
    if (c_.coherence_gain <= 0 || c_.min_step <= 0 || c_.min_step >= c_.step) return c_.step;
    return c_.min_step + (c_.step - c_.min_step) * (1.0 - std::clamp(coherence_, 0.0, 1.0));
  }
  // How much a step (or a turn) in direction `now` (unit) counts: c ← c + g·(cos(last, now) − c)
  // (no last one yet: c kept), then f + (1 − f)·clamp(c, 0, 1); 1 with coherence_gain 0.
  [[nodiscard]] double coherenceWeight(double& c, const Eigen::Vector3d& last, const Eigen::Vector3d& now) const noexcept {
    if (c_.coherence_gain <= 0) return 1.0;
    if (last.squaredNorm() > 0) c += std::clamp(c_.coherence_gain, 0.0, 1.0) * (last.dot(now) - c);
    const double fl = std::clamp(c_.coherence_floor, 0.0, 1.0);
    return fl + (1.0 - fl) * std::clamp(c, 0.0, 1.0);
  }
  // The path's bend from the last heading to `now` (unit), low-passed, and its coherence.
  void bendStep(const Eigen::Vector3d& now) noexcept {
    if (heading_.squaredNorm() == 0) return;
    const Eigen::Vector3d d = now - heading_;
    if (d.squaredNorm() > 1e-18 && bend_.squaredNorm() > 1e-18)
      bend_coherence_ += std::clamp(c_.coherence_gain, 0.0, 1.0) * (d.normalized().dot(bend_.normalized()) - bend_coherence_);
    bend_ += std::clamp(c_.curve_gain, 0.0, 1.0) * (d - bend_);
  }
  [[nodiscard]] double bendCoherence() const noexcept {
    return c_.coherence_gain > 0 ? std::sqrt(std::clamp(bend_coherence_, 0.0, 1.0)) : 1.0;
  }
  // The wrist's turns: once the low-passed axis has turned rotation_step from the last turn's
  // end, an informative wrist's turn direction is a von Mises density about the way to the goal
  // on the sphere, concentration κ = rotation_beta·turn (against a uniform one for the
  // uninformative wrist): ln p_k = rotation_beta·(∠(before, r_k) − ∠(now, r_k)) − ln I₀(κ),
  // r_k the way to object k from the hand now (the hand's own motion does not count).
  void turnEvidence(const Eigen::Vector3d& axis, const Sample& s) noexcept {
    if (turn_anchor_.squaredNorm() == 0) {
      turn_anchor_ = axis;
      return;
    }
    const double turned = angleBetween(turn_anchor_, axis);
    if (!(turned >= c_.rotation_step)) return;                        // (also NaN)
    const Eigen::Vector3d turn = (axis - turn_anchor_).normalized();  // the turn's direction (≈ tangent)
    const double beta = c_.rotation_beta * coherenceWeight(turn_coherence_, last_turn_, turn);
    last_turn_ = turn;
    turned_ += turned * std::clamp(turn_coherence_, 0.0, 1.0);
    const double kappa = beta * turned;
    const double ln_i0 =
        kappa > 50 ? kappa - 0.5 * std::log(2.0 * std::numbers::pi * kappa) : std::log(std::cyl_bessel_i(0.0, kappa));
    for (int k = 0; k < n_; ++k) {
      const Eigen::Vector3d rel = s.objects[k] - filtered_;
      const double toward = angleBetween(turn_anchor_, rel) - angleBetween(axis, rel);
      for (int a = 0; a < approaches_; ++a)
        for (int m = kRelative; m < wrists_; ++m) at(a, m, k) += beta * toward - ln_i0;
    }
    normalise();
    turn_anchor_ = axis;
  }
  // The aimed wrist's axis density about the direction to each object (von Mises–Fisher, a
  // share of outliers) against a uniform density over the hemisphere it points into.
  void wristEvidence(const Eigen::Vector3d& axis, const Sample& s, double weight) noexcept {
    const double kappa = c_.wrist_kappa, eps = std::clamp(c_.wrist_outlier, 0.0, 1.0);
    for (int k = 0; k < n_; ++k) {
      const double vmf = kappa * std::exp(kappa * (cosTo(axis, s.objects[k] - filtered_) - 1.0));
      const double e = weight * std::log((1.0 - eps) * vmf + eps + 1e-300);
      for (int a = 0; a < approaches_; ++a) at(a, kAimed, k) += e;
    }
    normalise();
  }
  static constexpr int kUninformative = 0, kRelative = 1, kAimed = 2;
  static constexpr int kAbove = 1;  ///< approach hypothesis: over the goal at a height, then down
  // log P(approach a, wrist m, goal k).
  double& at(int a, int m, int k) noexcept {
    return belief_[static_cast<std::size_t>(a * wrists_ + m) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(k)];
  }
  static double cosTo(const Eigen::Vector3d& unit, const Eigen::Vector3d& rel) noexcept {
    const double d = rel.norm();
    return d > 1e-9 ? unit.dot(rel) / d : 0.0;
  }
  // How well the EE axis points at an object: cos of the angle, or minus the angle (rad).
  [[nodiscard]] double axisCue(const Eigen::Vector3d& unit, const Eigen::Vector3d& rel) const noexcept {
    const double c = cosTo(unit, rel);
    return c_.axis_angle ? -std::acos(std::clamp(c, -1.0, 1.0)) : c;
  }
  // Within each wrist hypothesis: belief ← stay·belief + (1 − stay)·(its mass)/n, in log space.
  void leak(double hazard) noexcept {
    if (hazard <= 0 || n_ < 2) return;
    const double stay = std::exp(-hazard);
    for (int m = 0; m < approaches_ * wrists_; ++m) {  // each (approach, wrist) block
      double* b = belief_.data() + static_cast<std::ptrdiff_t>(m) * n_;
      double mass = 0;
      for (int k = 0; k < n_; ++k) mass += std::exp(b[k]);
      const double move = (1.0 - stay) * mass / n_;
      for (int k = 0; k < n_; ++k) b[k] = std::log(stay * std::exp(b[k]) + move + 1e-300);
    }
  }
  void normalise() noexcept {
    double mx = belief_[0];
    for (double l : belief_) mx = std::max(mx, l);
    double sum = 0;
    for (double l : belief_) sum += std::exp(l - mx);
    const double log_z = mx + std::log(sum);
    log_evidence_ += log_z;
    for (auto& l : belief_) l = std::max(l - log_z, -700.0);
  }

  FusionConfig c_;
  int n_{0};
  int wrists_{2};                                 ///< wrist hypotheses: uninformative, informative (, aimed)
  int approaches_{1};                             ///< approach hypotheses: direct (, from above: above_prior > 0)
  Eigen::Vector3d up_{Eigen::Vector3d::UnitZ()};  ///< up for the approach segments (infer_up)
  std::vector<double> belief_;
  std::vector<double> axis_cos_;  ///< axisCue(EE axis → k) of the current step
  double last_t_{-1e18};
  double log_evidence_{0.0};  ///< ln p(observations) (logEvidence)
  double turned_{0.0};        ///< rad, the low-passed axis's coherent turns so far (turned)
  bool started_{false};
  double since_step_{1e9};
  Eigen::Vector3d filtered_{Eigen::Vector3d::Zero()}, anchor_{Eigen::Vector3d::Zero()}, heading_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d slow_{Eigen::Vector3d::Zero()}, slow_anchor_{Eigen::Vector3d::Zero()};  ///< the step's trigger
  Eigen::Vector3d path_{Eigen::Vector3d::Zero()}, path_anchor_{Eigen::Vector3d::Zero()};  ///< the hazard's path
  double coherence_{1.0};                                 ///< low-passed cos between consecutive steps
  double step_weight_{1.0};                               ///< how much the last step counted
  std::vector<Eigen::Vector3d> objects_;                  ///< low-passed object centres
  std::vector<Eigen::Vector3d> to_goal_;                  ///< [a·n + k]: toGoal(object k, filtered_, a), this sample
  Eigen::Vector3d axis_{Eigen::Vector3d::Zero()};         ///< low-passed EE axis (unit)
  Eigen::Vector3d turn_anchor_{Eigen::Vector3d::Zero()};  ///< the axis at the end of the last turn
  Eigen::Vector3d last_turn_{Eigen::Vector3d::Zero()};    ///< direction of the last turn
  double turn_coherence_{1.0};                            ///< low-passed cos between consecutive turns
  std::vector<double> scores_;                            ///< low-passed log-scores (max 0)
  bool scored_{false};
  std::vector<double> cues_;        ///< the score's cues per object, low-passed over path (cue_path)
  std::vector<double> near_start_;  ///< [a·n + k]: ln(d_k + near_m) at the first sample (near_from_start)
  bool cued_{false};
  double moved_{0.0};                                  ///< m, the hazard_tau low-pass's path since the last sample
  Eigen::Vector3d velocity_{Eigen::Vector3d::Zero()};  ///< low-passed EE velocity (m/s)
  Eigen::Vector3d stop_{Eigen::Vector3d::Zero()};      ///< low-passed stopping point
  Eigen::Vector3d origin_{Eigen::Vector3d::Zero()};    ///< where the hand last stood (the stroke's start)
  double speed_{0.0}, decel_{0.0};                     ///< |velocity_|, low-passed −d|v|/dt (m/s²)
  double stop_weight_{0.0};                            ///< low-passed weight of the stopping-point cue
  bool moving_{false};                                 ///< velocity_ has a previous value
  bool stopping_{false};                               ///< the hand decelerates (stopPoint)
  Eigen::Vector3d bend_{Eigen::Vector3d::Zero()};      ///< low-passed change of heading per step
  double bend_coherence_{0.0};                         ///< low-passed cos between consecutive bends
  static constexpr double kNoiseTau = 1.0;             ///< s, low-pass of the noise estimate
  Eigen::Vector3d start_{Eigen::Vector3d::Zero()};     ///< where the hand started (onset)
  std::array<Eigen::Vector3d, 2> raw_{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< the last two samples
  int raw_count_{0};      ///< samples in raw_ (up to 3: the noise estimate is set)
  double noise_sq_{0.0};  ///< low-passed squared second difference (m²)
};

// Fusion over where on the tool the hand aims and over how rational the operator is: one filter
// per (point h, β_b). The points' scores are mixed by P(h) ∝ prior_h·p(poses | h) (the central
// β's evidence), blended with the recorded point alone until the wrist has turned tcp_turn_rad
// (a wrist that never turns moves every point alike: only the progress tells them apart), a
// share tcp_turn_floor of the mixture following the evidence from the start; each point's
// score is the mean over its β filters (a fixed, equal prior over β: FusionConfig::beta_hypotheses).
class Mixture final : public Predictor {
 public:
  explicit Mixture(const FusionConfig& c)
      : c_(c), points_(std::clamp(c.tcp_hypotheses, 1, kMaxPoints)), betas_(std::clamp(c.beta_hypotheses, 1, kMaxBetas)) {
    FusionConfig one = c;
    one.tcp_hypotheses = one.beta_hypotheses = 1;
    filters_.reserve(static_cast<std::size_t>(points_) * static_cast<std::size_t>(betas_));
    for (int h = 0; h < points_; ++h) {
      const double prior = h == 0 ? c.tcp_prior : (1.0 - c.tcp_prior) / (points_ - 1);
      ln_prior_[static_cast<std::size_t>(h)] = std::log(std::clamp(prior, 1e-9, 1.0));
      for (int b = 0; b < betas_; ++b) {
        one.beta = c.beta * std::pow(std::max(c.beta_spread, 1.0), b - 0.5 * (betas_ - 1));
        filters_.emplace_back(one);
      }
    }
  }
  std::string name() const override { return "fusion"; }
  void reset(int n) override {
    n_ = n;
    for (auto& f : filters_) f.reset(n);
    scratch_.assign(filters_.size() * static_cast<std::size_t>(std::max(n, 1)), 0.0);
    split_ = false;
  }
  bool update(const Sample& in, double* p) noexcept override {
    if (!split_ && in.has_rotation) {  // every point reads the recorded one until the first orientation
      for (int h = 1; h < points_; ++h)
        for (int b = 0; b < betas_; ++b) filter(h, b).copyState(filter(0, b));
      split_ = true;
    }
    const int points = split_ ? points_ : 1;
    const Eigen::Vector3d axis = in.rotation * Eigen::Vector3d::UnitZ();
    std::array<double, kMaxPoints> w{};
    bool ok = false;
    double mx = -1e300;
    for (int h = 0; h < points; ++h) {
      Sample s = in;
      if (in.has_rotation && h > 0) s.ee = in.ee + offset(h) * axis;
      for (int b = 0; b < betas_; ++b) {
        const bool ok_i = filter(h, b).update(s, row(h, b));
        ok = h == 0 && b == 0 ? ok_i : ok;
      }
      w[static_cast<std::size_t>(h)] = ln_prior_[static_cast<std::size_t>(h)] + filter(h, betas_ / 2).logEvidence();
      mx = std::max(mx, w[static_cast<std::size_t>(h)]);
    }
    double total = 0;
    for (int h = 0; h < points; ++h) total += (w[static_cast<std::size_t>(h)] = std::exp(w[static_cast<std::size_t>(h)] - mx));
    const double turned = c_.tcp_turn_rad > 0 ? filter(0, 0).turned() / c_.tcp_turn_rad : 1.0;
    const double gate = points == 1 ? 1.0 : std::clamp(std::max(turned, c_.tcp_turn_floor), 0.0, 1.0);
    for (int h = 0; h < points; ++h) w[static_cast<std::size_t>(h)] *= gate / total / betas_;
    w[0] += (1.0 - gate) / betas_;
    for (int k = 0; k < n_; ++k) {
      double pk = 0;
      for (int h = 0; h < points; ++h)
        for (int b = 0; b < betas_; ++b) pk += w[static_cast<std::size_t>(h)] * row(h, b)[k];
      p[k] = pk;
    }
    return ok;
  }

 private:
  static constexpr int kMaxPoints = 8, kMaxBetas = 5;
  [[nodiscard]] std::size_t index(int h, int b) const noexcept {
    return static_cast<std::size_t>(h) * static_cast<std::size_t>(betas_) + static_cast<std::size_t>(b);
  }
  Fusion& filter(int h, int b) noexcept { return filters_[index(h, b)]; }
  [[nodiscard]] double offset(int h) const noexcept {
    return points_ > 1 ? c_.tcp_max_m * h / static_cast<double>(points_ - 1) : 0.0;
  }
  double* row(int h, int b) noexcept { return scratch_.data() + static_cast<std::ptrdiff_t>(index(h, b)) * std::max(n_, 1); }

  FusionConfig c_;
  int points_, betas_;
  std::vector<Fusion> filters_;                ///< (point h, β_b) at h·betas_ + b
  std::array<double, kMaxPoints> ln_prior_{};  ///< ln P(h)
  int n_{0};
  std::vector<double> scratch_;  ///< each filter's scores, n_ apart
  bool split_{false};            ///< an orientation came: the points read different places
};

class GoalFilter final : public Predictor {
 public:
  GoalFilter(std::unique_ptr<Predictor> inner, const GoalFilterConfig& c, int max_objects)
      : inner_(std::move(inner)), c_(c), scratch_(static_cast<std::size_t>(std::max(max_objects, 1))) {}
  std::string name() const override { return inner_->name() + "+filter"; }
  void reset(int n) override {
    inner_->reset(n);
    n_ = n;
    if (scratch_.size() < static_cast<std::size_t>(n)) scratch_.resize(static_cast<std::size_t>(n));
    belief_.assign(static_cast<std::size_t>(n), 1.0 / std::max(n, 1));
    last_t_ = -1e18;
  }
  bool update(const Sample& s, double* p) noexcept override {
    const bool ok = inner_->update(s, scratch_.data());
    const double dt = stepTime(last_t_, s.t);
    if (!ok || n_ < 1 || static_cast<std::size_t>(n_) > scratch_.size()) {
      for (int k = 0; k < n_; ++k) p[k] = belief_[static_cast<std::size_t>(k)];
      return false;
    }
    const double stay = std::exp(-c_.switch_rate * dt);
    const double alpha = dt / std::max(c_.obs_tau, 1e-6);
    double sum = 0;
    for (int k = 0; k < n_; ++k) {
      auto& b = belief_[static_cast<std::size_t>(k)];
      b = (stay * b + (1.0 - stay) / n_) * std::pow(std::max(scratch_[static_cast<std::size_t>(k)], 1e-6), alpha);
      sum += b;
    }
    for (int k = 0; k < n_; ++k) p[k] = belief_[static_cast<std::size_t>(k)] /= sum;
    return true;
  }

 private:
  std::unique_ptr<Predictor> inner_;
  GoalFilterConfig c_;
  int n_{0};
  std::vector<double> scratch_, belief_;
  double last_t_{-1e18};
};

class Product final : public Predictor {
 public:
  Product(std::unique_ptr<Predictor> a, std::unique_ptr<Predictor> b, double weight_b, int max_objects, double tau_b)
      : a_(std::move(a)),
        b_(std::move(b)),
        w_(weight_b),
        tau_(tau_b),
        scratch_(static_cast<std::size_t>(std::max(max_objects, 1))),
        log_b_(scratch_.size(), 0.0) {}
  std::string name() const override { return a_->name() + "×" + b_->name(); }
  void reset(int n) override {
    a_->reset(n);
    b_->reset(n);
    n_ = n;
    if (scratch_.size() < static_cast<std::size_t>(n)) scratch_.resize(static_cast<std::size_t>(n));
    log_b_.assign(scratch_.size(), 0.0);
    last_t_ = -1e18;
    smoothed_ = false;
  }
  bool update(const Sample& s, double* p) noexcept override {
    const bool ok_a = a_->update(s, p);
    const bool ok_b = b_->update(s, scratch_.data());
    const double dt = stepTime(last_t_, s.t);
    if (!ok_b || n_ < 1 || static_cast<std::size_t>(n_) > scratch_.size()) return ok_a;
    // ln P_b relative to its maximum, low-passed from the first ready output on.
    double mx = -1e300;
    for (int k = 0; k < n_; ++k) mx = std::max(mx, std::log(std::max(scratch_[static_cast<std::size_t>(k)], 1e-12)));
    const double alpha = tau_ > 0 && smoothed_ ? dt / (tau_ + dt) : 1.0;
    smoothed_ = true;
    double sum = 0;
    for (int k = 0; k < n_; ++k) {
      auto& l = log_b_[static_cast<std::size_t>(k)];
      l += alpha * (std::log(std::max(scratch_[static_cast<std::size_t>(k)], 1e-12)) - mx - l);
      sum += (p[k] = std::max(p[k], 1e-12) * std::exp(w_ * l));
    }
    for (int k = 0; k < n_; ++k) p[k] /= sum;
    return true;
  }

 private:
  std::unique_ptr<Predictor> a_, b_;
  double w_, tau_;
  int n_{0};
  std::vector<double> scratch_;
  std::vector<double> log_b_;  ///< low-passed ln P_b − max
  double last_t_{-1e18};
  bool smoothed_{false};
};

}  // namespace

std::unique_ptr<Predictor> makeProduct(std::unique_ptr<Predictor> a, std::unique_ptr<Predictor> b, double weight_b,
                                       int max_objects, double tau_b) {
  return std::make_unique<Product>(std::move(a), std::move(b), weight_b, max_objects, tau_b);
}

std::unique_ptr<Predictor> makeAngle(const AngleConfig& c) { return std::make_unique<Angle>(c); }
std::unique_ptr<Predictor> makeHeading(const HeadingConfig& c) { return std::make_unique<Heading>(c); }
std::unique_ptr<Predictor> makeFusion(const FusionConfig& c) {
  if (c.tcp_hypotheses > 1 || c.beta_hypotheses > 1) return std::make_unique<Mixture>(c);
  return std::make_unique<Fusion>(c);
}
std::unique_ptr<Predictor> makeGoalFilter(std::unique_ptr<Predictor> inner, const GoalFilterConfig& c, int max_objects) {
  return std::make_unique<GoalFilter>(std::move(inner), c, max_objects);
}

}  // namespace intentguide::intent
