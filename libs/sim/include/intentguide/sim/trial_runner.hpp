#pragma once
// One simulated teleoperation trial: operator → handle → clutch mapping → velocity control →
// kinematic UR5, recorded in the trial file contract at the robot rate.
#include <cstdint>
#include <functional>
#include <string>

#include "intentguide/core/trial.hpp"
#include "intentguide/robot/velocity_controller.hpp"
#include "intentguide/sim/operator_model.hpp"
#include "intentguide/sim/scenes.hpp"
#include "intentguide/teleop/clutch_mapping.hpp"

namespace intentguide::sim {

struct SimConfig {
  double device_rate{1000.0};                        ///< Hz, operator/handle/force loop
  double robot_rate{125.0};                          ///< Hz, UR5 CB3 control rate (e-series: 500)
  double timeout{30.0};                              ///< s, trial ends unreached after this
  double contact_distance{0.02};                     ///< m, EE within this of the goal's surface = touched
  double start_jitter{0.03};                         ///< m, random offset of the start position (std per axis)
  Eigen::Vector3d start_position{0.25, 0.11, 0.40};  ///< m, nominal EE start (tool pointing down)
  teleop::ClutchMappingConfig mapping{[] {
    teleop::ClutchMappingConfig m;
    // Operator faces the robot: device x/y point the opposite way to the robot's.
    m.device_to_robot = Eigen::AngleAxisd(3.14159265358979323846, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return m;
  }()};
  robot::VelocityControllerConfig controller{};
};

/// State handed to a force source at each device step.
struct HandleState {
  double t{0.0};
  Pose handle;  ///< device frame
  Pose ee;      ///< world frame
  const std::vector<Object>* objects{nullptr};
};
/// Force on the handle (N, device frame); an empty function means no force.
using ForceSource = std::function<Eigen::Vector3d(const HandleState&)>;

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

/// Runs one trial of `profile` reaching first for object `goal` of `scene`, seeded by `seed`.
[[nodiscard]] TrialResult runTrial(const SceneSpec& scene, const OperatorProfile& profile, int goal, std::uint64_t seed,
                                   const SimConfig& config = {}, const ForceSource& force = {});

}  // namespace intentguide::sim
