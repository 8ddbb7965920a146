// Plugs a predictor of your own into the session core: the session runs it at the prediction
// period, turns its probabilities into a goal (cap, hysteresis), pulls the handle toward that
// goal and commands the UR5; here a simulated operator holds the handle and the UR5 is
// kinematic (sim::runTrial runs session::runClosedLoop with them).
//
//   custom_predictor
//
// The predictor: the object the hand's recent motion points at most directly,
// p_k ∝ exp(κ · cos(angle between the smoothed velocity and the direction to object k)).
#include <intentguide/intent/predictor.hpp>
#include <intentguide/session/session.hpp>
#include <intentguide/sim/operator_model.hpp>
#include <intentguide/sim/scenes.hpp>
#include <intentguide/sim/trial_runner.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>

namespace ig = intentguide;

class ConePredictor final : public ig::intent::Predictor {
 public:
  [[nodiscard]] std::string name() const override { return "cone"; }
  void reset(int /*num_objects*/) override {
    have_last_ = false;
    velocity_.setZero();
  }
  // Real-time rules of Predictor::update: no allocation, no exception, no lock.
  bool update(const ig::intent::Sample& s, double* probs) noexcept override {
    const int n = s.count;
    if (have_last_ && s.t > last_t_) {
      const double dt = s.t - last_t_;
      const double a = dt / (0.1 + dt);  // 0.1 s low-pass of the velocity
      velocity_ += a * ((s.ee - last_ee_) / dt - velocity_);
    }
    have_last_ = true;
    last_t_ = s.t;
    last_ee_ = s.ee;
    const double speed = velocity_.norm();
    if (speed < 0.01 || n < 1) {  // standing still: no evidence
      for (int k = 0; k < n; ++k) probs[k] = 1.0 / n;
      return false;
    }
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d to = s.objects[k] - s.ee;
      const double cos = to.dot(velocity_) / (std::max(to.norm(), 1e-6) * speed);
      probs[k] = std::exp(8.0 * cos);
      sum += probs[k];
    }
    for (int k = 0; k < n; ++k) probs[k] /= sum;
    return true;
  }

 private:
  bool have_last_{false};
  double last_t_{0.0};
  Eigen::Vector3d last_ee_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d velocity_{Eigen::Vector3d::Zero()};
};

int main() {
  try {
    ig::Rng rng(7);
    const ig::sim::SceneSpec scene = ig::sim::makeScene("training", rng);
    const ig::sim::OperatorProfile novice = ig::sim::operatorProfile("novice");
    ig::sim::SimConfig sim;  // the simulator's session settings: 1 kHz device, 125 Hz UR5, guidance on

    // One session for several trials, as a real setup keeps it running between reaches.
    ig::session::Session session(std::make_unique<ConePredictor>(), sim.session);
    double clock = 0.0;
    bool reached_all = true;
    for (int goal = 0; goal < static_cast<int>(scene.objects.size()); ++goal) {
      double next_print = 0.0;
      const auto observe = [&](const ig::session::LoopEvent& e) {
        if (e.t >= next_print) {
          const auto& c = e.out.control;
          std::printf("  t %5.2f s  goal %2d  p %.2f  |F| %5.2f N\n", e.t, c.goal,
                      c.goal >= 0 ? e.out.probabilities[c.goal] : 0.0, c.force.norm());
          next_print += 0.5;
        }
        return true;
      };
      std::printf("trial %d: reaching for %s\n", goal, scene.objects[static_cast<std::size_t>(goal)].object.name.c_str());
      const ig::sim::TrialResult r =
          ig::sim::runTrial(scene, novice, goal, 100 + static_cast<unsigned>(goal), sim, session, observe, clock);
      clock += r.duration + 1.0;
      const bool reached = r.outcome == ig::sim::TrialOutcome::Reached;
      reached_all = reached_all && reached;
      std::printf("  %s after %.2f s, %d corrections\n", reached ? "reached" : "timed out", r.duration, r.corrections);
    }
    const auto tick = session.stats().tick.compute();
    std::printf("session: %zu ticks, compute p50 %.1f us, p99 %.1f us\n", tick.samples, tick.p50_us, tick.p99_us);
    return reached_all ? 0 : 1;  // 1: some trial timed out
  } catch (const std::exception& e) {
    std::fprintf(stderr, "custom_predictor: %s\n", e.what());
    return 1;
  }
  return 0;
}
