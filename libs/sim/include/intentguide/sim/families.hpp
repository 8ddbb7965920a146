#pragma once
// Operator families for generalization tests: trial generators that differ from each other
// (and from the UR5 simulator in operator_model.hpp) in *how* a person moves, not only in
// parameters, each from the motor-control or teleoperation literature, plus the sensor
// conditions a real setup adds on top. They write the EE trajectory directly (no robot):
// what a tracker or the arm's joint encoders would report.
//
// Families (all reach from a start pose to the goal object's approach point):
//  - MinJerk   (Flash & Hogan 1985): one minimum-jerk stroke, Fitts'-law duration, a lateral
//               bow of the path, a corrective sub-movement superposed near the end
//               (Flash & Henis 1991).
//  - Ofc       (Todorov & Jordan 2002): stochastic optimal feedback control of a point mass
//               driven through a first-order muscle filter, finite-horizon LQR with effort
//               cost, signal-dependent (multiplicative) motor noise; the controller keeps
//               correcting toward the target it currently holds.
//  - ViaPoint  (Todorov & Jordan 1998, via-point minimum jerk): the path detours through a
//               via-point, over or around a distractor lying near the straight line, else
//               sideways; the early heading points at the via-point, not the goal.
//  - Hesitant: a first stroke toward a point between the goal and a distractor, a hover of
//               0.5–2.5 s with a slow drift, then the committing stroke.
//  - Teleop:   slow clutch teleoperation (the thesis's trials took 31–33 s): a long pause
//               before moving, then strokes of 20–55 % of the remaining distance with a
//               heading error, separated by clutch pauses in which the arm stands still;
//               trials of 4–60 s (a last stroke when 60 s pass).
//  - Joystick  (Herlant, Holladay & Srinivasa 2016; Newman et al. 2018, HARMONIC): a 2-axis
//               stick in one mode at a time (x-y or z) commands the EE velocity through the
//               arm's first-order lag: a long pause, then constant-speed segments along the
//               mode's axes toward the goal's coordinates (both axes with a direction error, or
//               one axis at a time), each released when the rest looks covered, corrected to
//               1-2 cm, a pause at each mode switch; x-y first in 3 of 4 trials, often a last
//               x-y pass; the tool never turns (its modes are left out); trials of 10-60 s.
// Wrist (EE axis = tool z), drawn per trial (Joystick: Fixed): Lead, half the trials (turns to the goal within
// 0.2–0.5 s of onset), Lag, a quarter (turns part-way toward the motion direction with a 1–3 s
// time constant), Fixed, a quarter (never turns).
// Changes of mind: the goal switches at 25–60 % of the reach; the new reach is superposed
// on the aborted one (velocity blend), or the controller takes the new target (Ofc, Teleop).
#include <cstdint>
#include <string>
#include <vector>

#include "intentguide/core/rng.hpp"
#include "intentguide/core/trial.hpp"

namespace intentguide::sim {

enum class Family { MinJerk, Ofc, ViaPoint, Hesitant, Teleop, Joystick };
enum class Wrist { Lead, Lag, Fixed };

[[nodiscard]] const char* toString(Family f) noexcept;
[[nodiscard]] const char* toString(Wrist w) noexcept;
/// Parses "minjerk", "ofc", "viapoint", "hesitant", "teleop", "joystick"; throws std::invalid_argument.
[[nodiscard]] Family familyFromString(const std::string& name);
/// Every family, in declaration order.
[[nodiscard]] std::vector<Family> allFamilies();

/// What a sensor chain adds to the true motion. All noise is Gaussian and seeded.
struct SensorConditions {
  double rate_hz{100.0};           ///< sample rate of the recording
  double jitter{0.0};              ///< timestamp noise, fraction of the period (σ)
  double drop_probability{0.0};    ///< each sample lost with this probability
  double position_noise_m{0.0};    ///< σ of white EE position noise (m)
  double drift_m_per_sqrt_s{0.0};  ///< EE position random walk (m/√s)
  double orientation_noise_rad{0.0};
  double object_noise_m{0.0};       ///< σ of white object position noise (perception)
  double flicker_probability{0.0};  ///< per object and sample: a 1–3 cm jump held 2–8 samples
  bool position_only{false};        ///< no orientation columns
};

/// Randomised sensor conditions across the ranges of real setups: rate 20–200 Hz (log),
/// position noise 0.5–3 mm with drift, orientation noise 1–5°, jitter up to 20 %, up to 5 %
/// dropped samples, perception noise 1–4 mm and flicker, position only in 30 % of trials.
[[nodiscard]] SensorConditions randomSensorConditions(Rng& rng);

struct FamilyTrialOptions {
  Family family{Family::MinJerk};
  int min_objects{3}, max_objects{7};  ///< object count, uniform in [min, max]
  double change_of_mind_probability{0.2};
  double moving_probability{0.2};  ///< objects translate at 1–4 cm/s, bouncing off the table edges
  bool random_sensors{true};       ///< randomSensorConditions(); else `sensors`
  SensorConditions sensors{};
};

/// One trial of `family`, reproducible from `seed`; metadata records family, wrist, sensor
/// conditions and whether the goal changed. Goal column = the goal held at that time.
[[nodiscard]] Trial generateFamilyTrial(const FamilyTrialOptions& options, std::uint64_t seed);

/// `count` trials from seeds derived from `batch_seed`.
[[nodiscard]] std::vector<Trial> generateFamilySuite(const FamilyTrialOptions& options, int count, std::uint64_t batch_seed);

}  // namespace intentguide::sim
