#include "intentguide/intent/trajectron.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "intentguide/core/trial.hpp"
#include "intentguide/intent/engine.hpp"

namespace intentguide::intent {

void trajectronFeatures(const Eigen::Vector3d* p, const TrajectronConfig& c, float* out) noexcept {
  const int n = trajectronPositions(c);
  const Eigen::Vector3d& now = p[n - 1];
  // Their derivative_of: backward differences, the first element repeating the second.
  const auto vel = [&](int i) { return ((p[std::max(i, 1)] - p[std::max(i, 1) - 1]) / c.dt).eval(); };
  const auto acc = [&](int i) {
    const int j = std::max(i, 1);
    return ((vel(j) - vel(j - 1)) / c.dt).eval();
  };
  for (int s = 0; s < c.history; ++s) {
    const int i = s + 2;
    const Eigen::Vector3d r = (p[i] - now) / c.position_scale, v = vel(i) / c.velocity_scale, a = acc(i) / c.acceleration_scale;
    float* o = out + static_cast<std::ptrdiff_t>(s) * kTrajectronStateFeatures;
    for (int d = 0; d < 3; ++d) {
      o[d] = static_cast<float>(r[d]);
      o[3 + d] = static_cast<float>(v[d]);
      o[6 + d] = static_cast<float>(a[d]);
    }
  }
}

void trajectronGoalLogDensity(const float* head, const TrajectronConfig& c, const Eigen::Vector3d& current,
                              const Eigen::Vector3d* goals, int count, double* out) noexcept {
  const int K = c.components;
  double max_logit = -1e300;
  for (int k = 0; k < K; ++k) max_logit = std::max(max_logit, static_cast<double>(head[k * kTrajectronComponentOutputs]));
  double z = 0;
  for (int k = 0; k < K; ++k) z += std::exp(static_cast<double>(head[k * kTrajectronComponentOutputs]) - max_logit);
  const double log_z = max_logit + std::log(z);
  const double w2 = (c.goal_window / c.endpoint_scale) * (c.goal_window / c.endpoint_scale);
  for (int g = 0; g < count; ++g) {
    const Eigen::Vector3d u = (goals[g] - current) / c.endpoint_scale;
    double best = -1e300, sum = 0;
    std::array<double, 64> terms{};
    const int kk = std::min(K, static_cast<int>(terms.size()));
    for (int k = 0; k < kk; ++k) {
      const float* h = head + static_cast<std::ptrdiff_t>(k) * kTrajectronComponentOutputs;
      double lp = static_cast<double>(h[0]) - log_z;
      for (int d = 0; d < 3; ++d) {
        const double ls = std::clamp(static_cast<double>(h[4 + d]), static_cast<double>(kTrajectronLogSigmaMin),
                                     static_cast<double>(kTrajectronLogSigmaMax));
        const double var = std::exp(2 * ls) + w2, e = u[d] - static_cast<double>(h[1 + d]);
        lp -= 0.5 * (e * e / var + std::log(var));
      }
      terms[static_cast<std::size_t>(k)] = lp;
      best = std::max(best, lp);
    }
    for (int k = 0; k < kk; ++k) sum += std::exp(terms[static_cast<std::size_t>(k)] - best);
    out[g] = best + std::log(sum);
  }
}

namespace {

// The position held at time `at`: the last row at or before it, the first row before the trial.
const Eigen::Vector3d& heldAt(const Trial& t, double at) {
  const auto it = std::upper_bound(t.t.begin(), t.t.end(), at + 1e-9);
  const auto i = it == t.t.begin() ? 0 : static_cast<std::size_t>(it - t.t.begin()) - 1;
  return t.ee_position[i];
}

}  // namespace

void checkTrajectron(const TrajectronModel& m) {
  if (!m.network) throw std::invalid_argument("trajectron: model has no network");
  const TrajectronConfig& c = m.config;
  if (c.history < 1 || c.components < 1 || c.components > 64 || !(c.dt > 0) || !(c.position_scale > 0) ||
      !(c.velocity_scale > 0) || !(c.acceleration_scale > 0) || !(c.endpoint_scale > 0) || !(c.goal_window >= 0))
    throw std::invalid_argument("trajectron: config out of range (history, components 1-64, positive scales)");
  if (m.network->inputSize() != kTrajectronStateFeatures ||
      m.network->outputSize() != c.components * kTrajectronComponentOutputs || m.network->outputSteps(c.history) != 1)
    throw std::invalid_argument("trajectron: network is not [history][9] -> [components*7]");
}

namespace {

class TrajectronPredictor final : public Predictor {
 public:
  TrajectronPredictor(const TrajectronModel& model, int max_objects)
      : model_((checkTrajectron(model), model)),
        engine_(model_.network, 1, model_.config.history),
        positions_(static_cast<std::size_t>(trajectronPositions(model_.config))),
        input_(static_cast<std::size_t>(model_.config.history) * kTrajectronStateFeatures),
        head_(static_cast<std::size_t>(model_.config.components) * kTrajectronComponentOutputs),
        log_density_(static_cast<std::size_t>(max_objects)),
        max_objects_(max_objects) {}
  std::string name() const override { return "trajectron"; }
  void reset(int n) override {
    if (n < 1 || n > max_objects_) throw std::invalid_argument("trajectron: object count outside [1, max_objects]");
    n_ = n;
    size_ = 0;
    head_i_ = 0;
  }
  bool update(const Sample& s, double* probs) noexcept override {
    const auto uniform = [&] {
      for (int k = 0; k < n_; ++k) probs[k] = 1.0 / n_;
      return false;
    };
    if (s.count != n_ || !std::isfinite(s.t) || !s.ee.allFinite()) return uniform();
    for (int k = 0; k < n_; ++k)
      if (!s.objects[k].allFinite()) return uniform();
    if (size_ > 0 && s.t <= time_[(head_i_ + kRing - 1) % kRing]) return uniform();  // time must advance
    time_[head_i_] = s.t;
    pos_[head_i_] = s.ee;
    head_i_ = (head_i_ + 1) % kRing;
    size_ = std::min(size_ + 1, kRing);
    const TrajectronConfig& c = model_.config;
    const double first = time_[(head_i_ + kRing - size_) % kRing];
    if (s.t - first < c.min_history - 1e-9) return uniform();
    const int n = trajectronPositions(c);
    // The last sample at or before each history time (the oldest kept before it), newest first:
    // one backward pass over the ring.
    int back = 1;
    for (int j = n - 1; j >= 0; --j) {
      const double at = s.t - (n - 1 - j) * c.dt + 1e-9;
      while (back < size_ && time_[slot(back)] > at) ++back;
      positions_[static_cast<std::size_t>(j)] = pos_[slot(back)];
    }
    trajectronFeatures(positions_.data(), c, input_.data());
    if (engine_.forward(input_.data(), 1, c.history, head_.data()) != EngineStatus::Ok) return uniform();
    trajectronGoalLogDensity(head_.data(), c, s.ee, s.objects, n_, log_density_.data());
    const double top = *std::max_element(log_density_.begin(), log_density_.begin() + n_);
    double z = 0;
    for (int k = 0; k < n_; ++k) z += probs[k] = std::exp(log_density_[static_cast<std::size_t>(k)] - top);
    if (!(z > 0) || !std::isfinite(z)) return uniform();
    for (int k = 0; k < n_; ++k) probs[k] /= z;
    return true;
  }

 private:
  static constexpr int kRing = 1024;  // samples kept: the history's 0.9 s at up to 1.1 kHz
  // The ring slot of the `back`-th newest sample (1: the newest).
  [[nodiscard]] int slot(int back) const noexcept { return (head_i_ + kRing - back) % kRing; }
  TrajectronModel model_;
  InferenceEngine engine_;
  std::vector<Eigen::Vector3d> positions_;
  std::vector<float> input_, head_;
  std::vector<double> log_density_;
  std::array<double, kRing> time_{};
  std::array<Eigen::Vector3d, kRing> pos_{};
  int max_objects_, n_{0}, size_{0}, head_i_{0};
};

}  // namespace

void trajectronExamples(const Trial& trial, const TrajectronConfig& c, double stride_s, std::vector<float>& x,
                        std::vector<float>& y) {
  const std::size_t rows = trial.rows();
  if (rows == 0) return;
  std::vector<std::size_t> run_end(rows);  // last row of each row's run of the same goal
  run_end[rows - 1] = rows - 1;
  for (std::size_t i = rows - 1; i-- > 0;) run_end[i] = trial.goal[i] == trial.goal[i + 1] ? run_end[i + 1] : i;
  const int n = trajectronPositions(c);
  std::vector<Eigen::Vector3d> p(static_cast<std::size_t>(n));
  std::vector<float> in(static_cast<std::size_t>(c.history) * kTrajectronStateFeatures);
  double next = trial.t.front() + c.min_history;
  for (std::size_t i = 0; i < rows; ++i) {
    if (trial.t[i] < next - 1e-9) continue;
    next = trial.t[i] + stride_s;
    if (trial.goal[i] < 0) continue;
    for (int j = 0; j < n; ++j) p[static_cast<std::size_t>(j)] = heldAt(trial, trial.t[i] - (n - 1 - j) * c.dt);
    trajectronFeatures(p.data(), c, in.data());
    x.insert(x.end(), in.begin(), in.end());
    const Eigen::Vector3d target = (trial.ee_position[run_end[i]] - trial.ee_position[i]) / c.endpoint_scale;
    for (int d = 0; d < 3; ++d) y.push_back(static_cast<float>(target[d]));
  }
}

TrajectronModel randomTrajectron(Rng& rng, const TrajectronConfig& c) {
  const auto uniform = [&](int n, double a) {
    std::vector<float> v(static_cast<std::size_t>(n));
    for (auto& x : v) x = static_cast<float>(rng.uniform(-a, a));
    return v;
  };
  constexpr int kUnits = 32, kDense = 64;
  const int out = c.components * kTrajectronComponentOutputs;
  LstmLayer l;
  l.input = kTrajectronStateFeatures;
  l.units = kUnits;
  l.kernel = uniform(l.input * 4 * kUnits, 0.2);
  l.recurrent = uniform(kUnits * 4 * kUnits, 0.2);
  l.bias = uniform(4 * kUnits, 0.1);
  DenseLayer d1{kUnits, kDense, uniform(kUnits * kDense, 0.2), uniform(kDense, 0.1), Activation::Relu};
  DenseLayer d2{kDense, out, uniform(kDense * out, 0.2), uniform(out, 0.1), Activation::Linear};
  return {std::make_shared<const Network>(kTrajectronStateFeatures, std::vector<Layer>{l, d1, d2}), c, {}};
}

std::unique_ptr<Predictor> makeTrajectron(const TrajectronModel& model, int max_objects) {
  return std::make_unique<TrajectronPredictor>(model, max_objects);
}

}  // namespace intentguide::intent
