#pragma once
// A simulated human operator who moves the haptic handle like a person reaching for an
// object through a teleoperated robot.
//
// Motion model (all seeded from one Rng, so a seed reproduces a trial exactly):
// - Sub-movements superposed in the robot frame (Flash & Henis 1991): the planned EE path is
//   p(t) = p0 + Σᵢ Δᵢ·s(τᵢ) + cᵢ·4s(τᵢ)(1 − s(τᵢ)),   s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ (minimum jerk),
//   τᵢ = (t − tᵢ)/Tᵢ clipped to [0, 1]. The bump cᵢ (perpendicular to Δᵢ, biased upward)
//   curves the path and vanishes at both ends.
// - Durations from Fitts' law, T = a + b·log2(D/W + 1), with W the object's width plus the
//   contact distance, and log-normal variability.
// - Primary reach after a reaction time; sometimes via a point near a distractor, sometimes
//   split by a hesitation pause; endpoint scatter proportional to distance; corrective
//   sub-movements planned from the *seen* EE position after a reaction time.
// - Occasional change of goal: the `goal` label switches at the decision instant and a new
//   sub-movement toward the new goal is superposed after a reaction time.
// - Wrist: the EE z axis turns only part of the way toward the goal (fraction α per reach)
//   with a random tilt; 8–12 Hz physiological tremor on the handle position.
// - Arm impedance: the hand holds the handle through a mass-spring-damper (m, K, B). The
//   handle is h = h_plan + e with m·ë + B·ė + K·e = F (F: force on the handle, device frame),
//   e(0) = ė(0) = 0, so with F ≡ 0 the handle reproduces the planned motion exactly.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "intentguide/core/geometry.hpp"
#include "intentguide/core/rng.hpp"
#include "intentguide/core/scene.hpp"
#include "intentguide/teleop/clutch_mapping.hpp"

namespace intentguide::sim {

/// Parameters of an operator's style. Use operatorProfile("expert" | "novice").
struct OperatorProfile {
  std::string name{"expert"};
  double reaction_time{0.25};                         ///< s, mean delay before the first movement
  double reaction_jitter{0.05};                       ///< s, standard deviation of reaction times
  double fitts_a{0.6};                                ///< s, Fitts intercept
  double fitts_b{0.45};                               ///< s/bit, Fitts slope
  double duration_cv{0.10};                           ///< coefficient of variation of durations (log-normal)
  double curvature{0.08};                             ///< lateral bump, fraction of the reach distance (std)
  double lift{0.10};                                  ///< upward bump, fraction of the reach distance (mean)
  double via_distractor_prob{0.15};                   ///< probability of passing near a distractor first
  double hesitation_prob{0.10};                       ///< probability of a pause within the primary reach
  double hesitation_min{0.2}, hesitation_max{0.5};    ///< s, pause length range
  double endpoint_noise{0.04};                        ///< endpoint scatter (std), fraction of the reach distance
  double correction_reaction{0.20};                   ///< s, delay before a corrective sub-movement
  int max_corrections{8};                             ///< then the operator stops trying (trial times out)
  double change_goal_prob{0.10};                      ///< probability of switching goal during the primary reach
  double wrist_alpha_min{0.4}, wrist_alpha_max{0.8};  ///< fraction of the turn toward the goal
  double wrist_noise_deg{4.0};                        ///< random wrist tilt (std, degrees)
  double tremor_amplitude{0.00015};                   ///< m, amplitude of each of 3 tremor components per axis (handle)
  double arm_mass{1.0};                               ///< kg, hand + handle
  double arm_stiffness{350.0};                        ///< N/m
  double arm_damping_ratio{0.8};                      ///< ζ, B = 2ζ√(K m)
};

/// "expert" or "novice" (slower, noisier, more erratic); throws std::invalid_argument otherwise.
[[nodiscard]] OperatorProfile operatorProfile(const std::string& name);
[[nodiscard]] const std::vector<std::string>& operatorNames();

/// What the operator does with the handle at one instant.
struct OperatorCommand {
  Pose handle;  ///< handle pose in the device frame
  bool clutch{true};
  int goal{-1};  ///< object the operator intends now (the trial's `goal` column)
};

class OperatorModel {
 public:
  /// `goal`: index into the scene's objects of the first intended object. `handle_rest`:
  /// the handle pose at t = 0 (device frame). `contact_distance`: what counts as touching.
  OperatorModel(const OperatorProfile& profile, std::uint64_t seed, int goal, const Pose& handle_rest, double contact_distance);

  /// Advances by dt (s) to time t. `objects`: the scene now; `ee`: the robot pose the operator
  /// sees; `mapping`: the clutch mapping (to turn a planned robot pose into a handle pose);
  /// `force`: force applied to the handle by the device (N, device frame).
  OperatorCommand step(double t, double dt, const std::vector<Object>& objects, const Pose& ee,
                       const teleop::ClutchMapping& mapping, const Eigen::Vector3d& force);

  /// Planned robot-frame EE pose at the last step (before tremor and impedance).
  [[nodiscard]] const Pose& plannedPose() const noexcept { return planned_; }
  [[nodiscard]] int goal() const noexcept { return goal_; }
  [[nodiscard]] int corrections() const noexcept { return corrections_; }
  [[nodiscard]] int goalChanges() const noexcept { return goal_changes_; }
  /// Handle deviation from the plan caused by the force (m, device frame).
  [[nodiscard]] const Eigen::Vector3d& deviation() const noexcept { return e_; }

 private:
  struct Segment {
    double t0{0.0}, duration{1.0};
    Eigen::Vector3d delta{Eigen::Vector3d::Zero()};
    Eigen::Vector3d bump{Eigen::Vector3d::Zero()};
    Eigen::Vector3d rot_axis{Eigen::Vector3d::UnitZ()};
    double rot_angle{0.0};
  };
  enum class Phase { Start, Moving, Done };

  void planReach(double t, const Eigen::Vector3d& from, const Eigen::Vector3d& aim, const Object& goal_obj, double noise_fraction,
                 const std::vector<Object>& objects, bool allow_detours);
  void addSegment(double t0, const Eigen::Vector3d& delta, double duration, double bump_scale, double lift_scale);
  /// Turns the wrist during the last added segment so its z axis points part-way from `from` to `to`.
  void addWristTurn(const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  [[nodiscard]] Eigen::Vector3d aimPoint(const Object& o) const;
  [[nodiscard]] double fittsDuration(double distance, const Object& o);
  [[nodiscard]] double jittered(double mean, double sd);
  [[nodiscard]] Eigen::Vector3d plannedEnd() const;
  [[nodiscard]] double lastSegmentEnd() const;

  OperatorProfile profile_;
  Rng rng_;
  int goal_;
  Pose handle_rest_;
  double contact_distance_;
  Phase phase_{Phase::Start};
  double next_decision_{0.0};
  double switch_time_{-1.0};
  int switch_goal_{-1};
  int corrections_{0};
  int goal_changes_{0};
  Pose origin_;  // planned pose at the start of the plan
  std::vector<Segment> segments_;
  Pose planned_;
  Eigen::Vector3d tremor_freq_[3], tremor_phase_[3];
  Eigen::Vector3d e_{Eigen::Vector3d::Zero()}, edot_{Eigen::Vector3d::Zero()};
  bool started_{false};
};

}  // namespace intentguide::sim
