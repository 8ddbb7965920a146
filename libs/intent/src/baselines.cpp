#include <algorithm>
#include <cmath>
#include <vector>

#include "intentguide/core/geometry.hpp"
#include "intentguide/intent/predictor.hpp"
#include "probability_utils.hpp"

namespace intentguide::intent {
namespace {

using detail::acceptSample;
using detail::softmaxInPlace;

class Nearest final : public Predictor {
 public:
  explicit Nearest(const NearestConfig& c) : c_(c) {}
  std::string name() const override { return "nearest"; }
  void reset(int n) override { n_ = n; }
  bool update(const Sample& s, double* p) noexcept override {
    if (!acceptSample(s, n_, p)) return false;
    for (int k = 0; k < n_; ++k) p[k] = -(s.objects[k] - s.ee).norm() / c_.scale;
    softmaxInPlace(p, n_);
    return true;
  }

 private:
  NearestConfig c_;
  int n_{0};
};

class Closing final : public Predictor {
 public:
  explicit Closing(const ClosingConfig& c) : c_(c) {}
  std::string name() const override { return "closing"; }
  void reset(int n) override {
    n_ = n;
    last_d_.assign(static_cast<std::size_t>(n), 0.0);
    r_.assign(static_cast<std::size_t>(n), 0.0);
    samples_ = 0;
  }
  bool update(const Sample& s, double* p) noexcept override {
    if (!acceptSample(s, n_, p)) return false;
    const double dt = 1.0 / c_.rate;
    const double a = dt / (c_.tau + dt);
    for (int k = 0; k < n_; ++k) {
      const auto K = static_cast<std::size_t>(k);
      const double d = std::max((s.objects[k] - s.ee).norm(), 1e-3);
      if (samples_ > 0) r_[K] += a * ((last_d_[K] - d) / dt / d - r_[K]);
      last_d_[K] = d;
      p[k] = r_[K] / c_.scale;
    }
    ++samples_;
    softmaxInPlace(p, n_);
    return samples_ > 1;
  }

 private:
  ClosingConfig c_;
  int n_{0};
  long samples_{0};
  std::vector<double> last_d_, r_;
};

class Bayes final : public Predictor {
 public:
  explicit Bayes(const BayesConfig& c) : c_(c) {}
  std::string name() const override { return "bayes"; }
  void reset(int n) override {
    n_ = n;
    started_ = false;
  }
  bool update(const Sample& s, double* p) noexcept override {
    if (!acceptSample(s, n_, p)) return false;
    if (!started_) {
      start_ = s.ee;
      started_ = true;
    }
    for (int k = 0; k < n_; ++k) p[k] = c_.beta * ((s.objects[k] - start_).norm() - (s.objects[k] - s.ee).norm());
    softmaxInPlace(p, n_);
    return true;
  }

 private:
  BayesConfig c_;
  int n_{0};
  bool started_{false};
  Eigen::Vector3d start_{Eigen::Vector3d::Zero()};
};

class Javdani final : public Predictor {
 public:
  explicit Javdani(const JavdaniConfig& c) : c_(c) {}
  std::string name() const override { return "javdani"; }
  void reset(int n) override {
    n_ = n;
    log_p_.assign(static_cast<std::size_t>(std::max(n, 1)), -std::log(static_cast<double>(std::max(n, 1))));
    started_ = false;
    velocity_.setZero();
  }
  bool update(const Sample& s, double* p) noexcept override {
    if (!acceptSample(s, n_, p)) return false;
    if (started_ && s.t > last_t_) {
      const double dt = s.t - last_t_;
      velocity_ += dt / (c_.velocity_tau + dt) * ((s.ee - last_) / dt - velocity_);
    }
    const bool had = started_;
    started_ = true;
    last_ = s.ee;
    last_t_ = s.t;
    const Eigen::Vector3d after = s.ee + velocity_ * c_.lookahead;
    for (int k = 0; k < n_; ++k) {
      const double d = (s.objects[k] - s.ee).norm();
      const double q = cost(d) + value((s.objects[k] - after).norm());
      log_p_[static_cast<std::size_t>(k)] += c_.weight * (value(d) - q);
    }
    normaliseAndClip();
    for (int k = 0; k < n_; ++k) p[k] = std::exp(log_p_[static_cast<std::size_t>(k)]);
    return had;
  }

 private:
  // Huber cost-to-go and per-action cost of the distance to a goal.
  [[nodiscard]] double value(double d) const noexcept {
    if (d <= c_.delta) return 0.5 * c_.linear / c_.delta * d * d + c_.constant * d;
    return c_.far_scale * ((c_.linear + c_.constant) * d - 0.5 * c_.linear * c_.delta);
  }
  [[nodiscard]] double cost(double d) const noexcept {
    return c_.step_time * (d > c_.delta ? c_.linear + c_.constant : c_.linear / c_.delta * d + c_.constant);
  }
  void normaliseAndClip() noexcept {
    double mx = log_p_[0];
    int best = 0;
    for (int k = 1; k < n_; ++k)
      if (log_p_[static_cast<std::size_t>(k)] > mx) mx = log_p_[static_cast<std::size_t>(best = k)];
    double sum = 0;
    for (int k = 0; k < n_; ++k) sum += std::exp(log_p_[static_cast<std::size_t>(k)] - mx);
    const double ln_z = mx + std::log(sum);
    for (int k = 0; k < n_; ++k) log_p_[static_cast<std::size_t>(k)] -= ln_z;
    const double top = std::exp(log_p_[static_cast<std::size_t>(best)]);
    if (n_ < 2 || top <= c_.cap) return;
    const double share = (top - c_.cap) / (n_ - 1);  // the excess, spread evenly over the others
    for (int k = 0; k < n_; ++k) {
      auto& l = log_p_[static_cast<std::size_t>(k)];
      l = k == best ? std::log(c_.cap) : std::log(std::exp(l) + share);
    }
  }

  JavdaniConfig c_;
  int n_{0};
  std::vector<double> log_p_;
  bool started_{false};
  double last_t_{0.0};
  Eigen::Vector3d last_{Eigen::Vector3d::Zero()}, velocity_{Eigen::Vector3d::Zero()};
};

class Hmm final : public Predictor {
 public:
  explicit Hmm(const HmmConfig& c) : c_(c) {}
  std::string name() const override { return "hmm"; }
  void reset(int n) override {
    n_ = n;
    belief_.assign(static_cast<std::size_t>(n), 1.0 / n);
    has_last_ = false;
    velocity_.setZero();
  }
  bool update(const Sample& s, double* p) noexcept override {
    if (!acceptSample(s, n_, p)) return false;
    const double dt = 1.0 / c_.rate;
    if (has_last_) velocity_ += dt / (c_.heading_tau + dt) * ((s.ee - last_) / dt - velocity_);
    last_ = s.ee;
    has_last_ = true;
    const double stay = std::exp(-c_.lambda * dt);
    const double move = n_ > 1 ? (1.0 - stay) / (n_ - 1) : 0.0;
    const double speed_w = std::min(1.0, velocity_.norm() / c_.v_ref);
    const Eigen::Vector3d axis =
        s.has_rotation ? Eigen::Vector3d(s.rotation * Eigen::Vector3d::UnitZ()) : Eigen::Vector3d::Zero();
    double total = 0;
    for (int k = 0; k < n_; ++k) total += belief_[static_cast<std::size_t>(k)];
    for (int k = 0; k < n_; ++k) {
      const auto K = static_cast<std::size_t>(k);
      const Eigen::Vector3d rel = s.objects[k] - s.ee;
      double ll = -rel.norm() / c_.sigma_d;
      if (speed_w > 0) ll += c_.kappa_v * speed_w * std::cos(angleBetween(velocity_, rel));
      if (s.has_rotation) ll += c_.kappa_a * std::cos(angleBetween(axis, rel));
      const double prior = stay * belief_[K] + move * (total - belief_[K]);
      p[k] = std::log(std::max(prior, 1e-300)) + ll;
    }
    softmaxInPlace(p, n_);
    for (int k = 0; k < n_; ++k) belief_[static_cast<std::size_t>(k)] = p[k];
    return true;
  }

 private:
  HmmConfig c_;
  int n_{0};
  std::vector<double> belief_;
  bool has_last_{false};
  Eigen::Vector3d last_{Eigen::Vector3d::Zero()}, velocity_{Eigen::Vector3d::Zero()};
};

}  // namespace

std::unique_ptr<Predictor> makeNearest(const NearestConfig& c) { return std::make_unique<Nearest>(c); }
std::unique_ptr<Predictor> makeClosing(const ClosingConfig& c) { return std::make_unique<Closing>(c); }
std::unique_ptr<Predictor> makeBayes(const BayesConfig& c) { return std::make_unique<Bayes>(c); }
std::unique_ptr<Predictor> makeJavdani(const JavdaniConfig& c) { return std::make_unique<Javdani>(c); }
std::unique_ptr<Predictor> makeHmm(const HmmConfig& c) { return std::make_unique<Hmm>(c); }

int GoalEstimator::update(double* p, int n) noexcept {
  if (n < 1) return goal_ = -1;
  int best = 0;
  for (int k = 1; k < n; ++k)
    if (p[k] > p[best]) best = k;
  if (n > 1 && p[best] > config_.cap) {
    const double rest = 1.0 - p[best];
    const double target_rest = 1.0 - config_.cap;
    for (int k = 0; k < n; ++k) p[k] = k == best ? config_.cap : (rest > 0 ? p[k] * target_rest / rest : target_rest / (n - 1));
  }
  if (goal_ < 0 || goal_ >= n) {
    goal_ = best;
  } else if (best != goal_ && p[best] > p[goal_] + config_.hysteresis) {
    goal_ = best;
    ++switches_;
  }
  return goal_;
}

}  // namespace intentguide::intent
