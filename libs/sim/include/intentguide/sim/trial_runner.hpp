#pragma once
// One simulated teleoperation trial: the seeded operator model at the handle, the kinematic
// UR5 as the plant, the shared-control session between them (session::runClosedLoop),
// recorded in the trial file contract at the robot rate.
#include <cstdint>
#include <memory>
#include <string>

#include "intentguide/core/trial.hpp"
#include "intentguide/intent/predictor.hpp"
#include "intentguide/session/closed_loop.hpp"
#include "intentguide/sim/operator_model.hpp"
#include "intentguide/sim/scenes.hpp"

namespace intentguide::sim {

/// The session of a simulated trial: the operator faces the robot (device x/y point the
/// opposite way to the robot's: device_to_robot = Rz(π)), the UR5 CB3's 125 Hz, a 1 kHz device.
[[nodiscard]] session::SessionConfig simSessionConfig();

struct SimConfig {
  session::SessionConfig session{simSessionConfig()};  ///< rates, frames, mapping, controller, guidance
  double timeout{30.0};                                ///< s, trial ends unreached after this
  double contact_distance{0.02};                       ///< m, EE within this of the goal's surface = touched
  double start_jitter{0.03};                           ///< m, random offset of the start position (std per axis)
  Eigen::Vector3d start_position{0.25, 0.11, 0.40};    ///< m, nominal EE start (tool pointing down)
};

/// The operator model at the handle of a session.
class SimulatedOperator final : public session::Operator {
 public:
  SimulatedOperator(const OperatorProfile& profile, std::uint64_t seed, int goal, const Pose& handle_rest,
                    double contact_distance)
      : model_(profile, seed, goal, handle_rest, contact_distance) {}
  session::HandleCommand step(const session::OperatorView& v) override {
    const OperatorCommand c = model_.step(v.t, v.dt, v.objects, v.ee, v.mapping, v.force);
    return {c.handle, c.clutch, c.goal};
  }
  [[nodiscard]] const OperatorModel& model() const noexcept { return model_; }

 private:
  OperatorModel model_;
};

enum class TrialOutcome { Reached, Timeout };
[[nodiscard]] const char* toString(TrialOutcome o) noexcept;

struct TrialResult {
  Trial trial;  ///< recorded at the robot rate, contract columns + extras
  TrialOutcome outcome{TrialOutcome::Timeout};
  double duration{0.0};  ///< s, until contact or timeout
  int final_goal{-1};
  int goal_changes{0};
  int corrections{0};
  double path_length{0.0};  ///< m, EE path
  int ik_failures{0};       ///< control periods where the target could not be tracked
  double min_manipulability{0.0};
};

/// The UR5's joints at the start of a trial: tool down at config.start_position with the
/// seeded jitter (draws three normals from `rng`). Throws std::runtime_error if unreachable.
[[nodiscard]] robot::Joints startJoints(const SimConfig& config, Rng& rng);

/// Runs one trial of `profile` reaching first for object `goal` of `scene`, seeded by `seed`.
/// With a `predictor` the session guides the handle (config.session's guidance settings);
/// without one the handle feels no force. `observer` sees every device period (return false
/// to stop: the trial ends as a timeout at that instant).
[[nodiscard]] TrialResult runTrial(const SceneSpec& scene, const OperatorProfile& profile, int goal, std::uint64_t seed,
                                   const SimConfig& config = {}, std::unique_ptr<intent::Predictor> predictor = nullptr,
                                   const session::LoopObserver& observer = {});
/// The same trial in a session that outlives it (the ROS node's sim mode, soak runs): the
/// session's clock reads t0 + the trial's time; its prediction restarts at the trial's start.
/// `config.session` is not used (the session has its own).
[[nodiscard]] TrialResult runTrial(const SceneSpec& scene, const OperatorProfile& profile, int goal, std::uint64_t seed,
                                   const SimConfig& config, session::Session& session, const session::LoopObserver& observer,
                                   double t0);

}  // namespace intentguide::sim
