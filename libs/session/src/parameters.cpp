#include "intentguide/session/parameters.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <map>
#include <set>
#include <stdexcept>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "intentguide/core/yaml_reader.hpp"

namespace intentguide::session {
namespace {

using C = SessionConfig;

// A parameter held in one SessionConfig member of type T, reached by `ref`.
template <class T, class Ref>
Parameter typed(std::string key, ParamType type, std::string unit, double lo, double hi, std::string doc, Ref ref) {
  Parameter p;
  p.key = std::move(key);
  p.type = type;
  p.unit = std::move(unit);
  p.min = lo;
  p.max = hi;
  p.doc = std::move(doc);
  p.get = [ref](const C& c) { return ParamValue(T(ref(const_cast<C&>(c)))); };
  p.set = [ref](C& c, const ParamValue& v) { ref(c) = std::get<T>(v); };
  return p;
}

template <class Ref>
Parameter number(std::string key, std::string unit, double lo, double hi, std::string doc, Ref ref) {
  return typed<double>(std::move(key), ParamType::Number, std::move(unit), lo, hi, std::move(doc), ref);
}
template <class Ref>
Parameter integer(std::string key, int lo, int hi, std::string doc, Ref ref) {
  return typed<int>(std::move(key), ParamType::Integer, "", lo, hi, std::move(doc), ref);
}
template <class Ref>
Parameter boolean(std::string key, std::string doc, Ref ref) {
  return typed<bool>(std::move(key), ParamType::Boolean, "", 0, 0, std::move(doc), ref);
}
template <class Ref>
Parameter vector3(std::string key, std::string unit, double lo, double hi, std::string doc, Ref ref) {
  return typed<Eigen::Vector3d>(std::move(key), ParamType::Vector3, std::move(unit), lo, hi, std::move(doc), ref);
}
template <class Ref>
Parameter rotation(std::string key, std::string doc, Ref ref) {
  return typed<Eigen::Matrix3d>(std::move(key), ParamType::Rotation, "", 0, 0, std::move(doc), ref);
}

template <class Get, class Set>
Parameter choice(std::string key, std::vector<std::string> choices, std::string doc, Get get, Set set) {
  Parameter p;
  p.key = std::move(key);
  p.type = ParamType::Choice;
  p.choices = std::move(choices);
  p.doc = std::move(doc);
  p.get = [get](const C& c) { return ParamValue(std::string(get(c))); };
  p.set = [set](C& c, const ParamValue& v) { set(c, std::get<std::string>(v)); };
  return p;
}

std::vector<Parameter> makeTable() {
  using runtime::Field;
  using runtime::IntentMethod;
  std::vector<Parameter> t;
  // Rates and timeouts.
  t.push_back(number("guidance_rate_hz", "Hz", 10, 10000, "device loop: the handle force (thesis: 100)",
                     [](C& c) -> double& { return c.runtime.guidance_rate; }));
  t.push_back(number("prediction_period_s", "s", 1e-3, 1.0, "prediction every ... (thesis: 0.06)",
                     [](C& c) -> double& { return c.runtime.control.prediction_period; }));
  t.push_back(number("ee_timeout_s", "s", 1e-3, 1.0, "no EE pose for longer: the force ramps to zero",
                     [](C& c) -> double& { return c.runtime.control.ee_timeout; }));
  t.push_back(number("prediction_timeout_s", "s", 1e-3, 2.0, "prediction older than this: the force ramps to zero",
                     [](C& c) -> double& { return c.runtime.control.prediction_timeout; }));
  t.push_back(choice(
      "prediction_mode", {"inline", "thread"}, "inline: in the device loop (deterministic) | thread: on its own thread (live)",
      [](const C& c) { return c.prediction_mode == PredictionMode::Thread ? "thread" : "inline"; },
      [](C& c, const std::string& v) { c.prediction_mode = v == "thread" ? PredictionMode::Thread : PredictionMode::Inline; }));
  t.push_back(
      vector3("tcp_m", "m", -1, 1,
              "the tool point the operator steers, EE (tool0) frame: what prediction and guidance read (fingertips: 0 0 0.15)",
              [](C& c) -> Eigen::Vector3d& { return c.runtime.control.tcp; }));
  // Intent.
  std::vector<std::string> methods;
  for (IntentMethod m : runtime::intentMethods()) methods.emplace_back(runtime::toString(m));
  t.push_back(choice(
      "intent.method", methods,
      "fusion (shipped) | lstm | lstm+filter | fusion-lstm (fusion x the low-passed LSTM; these three need a model) | the "
      "baselines: bayes (MaxEnt) | javdani | hmm | closing | nearest | heading | angle | trajectron (Robot Trajectron-style; "
      "its own model file)",
      [](const C& c) { return runtime::toString(c.runtime.intent.method); },
      [](C& c, const std::string& v) { c.runtime.intent.method = runtime::intentMethodFromString(v); }));
  const auto fusion = [](double intent::FusionConfig::*m) { return [m](C& c) -> double& { return c.runtime.intent.fusion.*m; }; };
  t.push_back(number("intent.fusion.position_tau_s", "s", 0.0, 2.0, "causal low-pass of the EE position",
                     fusion(&intent::FusionConfig::position_tau)));
  t.push_back(
      number("intent.fusion.step_m", "m", 1e-4, 0.1, "evidence every this much path", fusion(&intent::FusionConfig::step)));
  t.push_back(number("intent.fusion.min_step_m", "m", 0.0, 0.1,
                     "the step shrinks to this as the motion's coherence rises (0: step_m always)",
                     fusion(&intent::FusionConfig::min_step)));
  t.push_back(number("intent.fusion.trigger_tau_s", "s", 0.0, 2.0,
                     "the step is taken when a slower low-pass has moved step_m (0: off)",
                     fusion(&intent::FusionConfig::trigger_tau)));
  t.push_back(number("intent.fusion.beta_per_m", "1/m", 0.0, 1e4, "rationality on the progress toward each object",
                     fusion(&intent::FusionConfig::beta)));
  t.push_back(number("intent.fusion.hazard_per_m", "1/m", 0.0, 1e3, "change-of-mind rate per metre of path",
                     fusion(&intent::FusionConfig::hazard_per_m)));
  t.push_back(
      number("intent.fusion.hazard_per_s", "1/s", 0.0, 1e3, "and per second", fusion(&intent::FusionConfig::hazard_per_s)));
  t.push_back(number("intent.fusion.coherence_gain", "", 0.0, 1.0,
                     "steps count times the low-passed cos between consecutive steps (this gain; 0: off)",
                     fusion(&intent::FusionConfig::coherence_gain)));
  t.push_back(number("intent.fusion.coherence_floor", "", 0.0, 1.0, "the least a step counts (coherence_gain > 0)",
                     fusion(&intent::FusionConfig::coherence_floor)));
  t.push_back(number("intent.fusion.hazard_tau_s", "s", 0.0, 5.0,
                     "hazard_per_m counts the path of this slower low-pass (0: position_tau_s's)",
                     fusion(&intent::FusionConfig::hazard_tau)));
  t.push_back(
      number("intent.fusion.w_heading", "", 0.0, 100.0, "heading of the last step", fusion(&intent::FusionConfig::w_heading)));
  t.push_back(number("intent.fusion.heading_fade_s", "s", 1e-3, 60.0, "the heading cue fades after the hand stops",
                     fusion(&intent::FusionConfig::heading_fade)));
  t.push_back(number("intent.fusion.w_curve", "", 0.0, 100.0, "the way the path bends (a curving reach turns toward its goal)",
                     fusion(&intent::FusionConfig::w_curve)));
  t.push_back(number("intent.fusion.curve_gain", "", 0.0, 1.0, "per-step gain of the bend's low-pass",
                     fusion(&intent::FusionConfig::curve_gain)));
  t.push_back(number("intent.fusion.onset_m", "m", 0.0, 10.0,
                     "the step under way counts at once over this much of the reach's onset (0: off)",
                     fusion(&intent::FusionConfig::onset)));
  t.push_back(number("intent.fusion.onset_noise", "", 0.0, 1000.0,
                     "once the hand has moved this many times the position noise (estimated online; 0: no gate)",
                     fusion(&intent::FusionConfig::onset_noise)));
  t.push_back(number("intent.fusion.object_tau_s", "s", 0.0, 5.0, "causal low-pass of the object positions",
                     fusion(&intent::FusionConfig::object_tau)));
  t.push_back(number("intent.fusion.axis_tau_s", "s", 0.0, 5.0, "causal low-pass of the EE axis",
                     fusion(&intent::FusionConfig::axis_tau)));
  t.push_back(number("intent.fusion.score_tau_s", "s", 0.0, 5.0, "causal low-pass of the reported scores",
                     fusion(&intent::FusionConfig::score_tau)));
  t.push_back(number("intent.fusion.cue_path_m", "m", 0.0, 10.0,
                     "the score's proximity, heading and stopping-point cues low-passed over this much path (0: off)",
                     fusion(&intent::FusionConfig::cue_path)));
  t.push_back(number("intent.fusion.cue_rest_speed_m_per_s", "m/s", 0.0, 10.0,
                     "that path counts at least this speed (cues follow a scene while the hand stands)",
                     fusion(&intent::FusionConfig::cue_rest_speed)));
  t.push_back(number("intent.fusion.kappa_axis_per_m", "1/m", 0.0, 1e4, "EE axis concentration of an informative wrist",
                     fusion(&intent::FusionConfig::kappa_axis)));
  t.push_back(number("intent.fusion.kappa_axis_per_s", "1/s", 0.0, 1e4, "the same EE axis evidence accrued with time",
                     fusion(&intent::FusionConfig::kappa_axis_per_s)));
  t.push_back(number("intent.fusion.wrist_kappa", "", 0.0, 1e4, "aimed wrist: axis density about the goal (0: off)",
                     fusion(&intent::FusionConfig::wrist_kappa)));
  t.push_back(number("intent.fusion.aimed_prior", "", 0.0, 1.0, "share of axis_prior on a wrist aimed within a few degrees",
                     fusion(&intent::FusionConfig::aimed_prior)));
  t.push_back(number("intent.fusion.wrist_outlier", "", 0.0, 1.0, "share of an aimed wrist's readings that point anywhere",
                     fusion(&intent::FusionConfig::wrist_outlier)));
  t.push_back(number("intent.fusion.wrist_obs_s", "s", 1e-3, 60.0, "one axis reading counts as dt/this observations",
                     fusion(&intent::FusionConfig::wrist_obs)));
  t.push_back(number("intent.fusion.rotation_beta_per_rad", "1/rad", 0.0, 1e3,
                     "an informative wrist turns toward the goal: concentration per radian turned (0: off)",
                     fusion(&intent::FusionConfig::rotation_beta)));
  t.push_back(number("intent.fusion.rotation_step_rad", "rad", 1e-3, 1.0, "the turn evidence every this much turn",
                     fusion(&intent::FusionConfig::rotation_step)));
  t.push_back(boolean("intent.fusion.axis_angle", "the EE axis cue is minus the angle to each object (else its cosine)",
                      [](C& c) -> bool& { return c.runtime.intent.fusion.axis_angle; }));
  t.push_back(number("intent.fusion.axis_prior", "", 0.0, 1.0, "prior that the wrist points at the goal",
                     fusion(&intent::FusionConfig::axis_prior)));
  t.push_back(number("intent.fusion.w_axis", "", 0.0, 100.0, "EE axis in the score, times P(informative)^3",
                     fusion(&intent::FusionConfig::w_axis)));
  t.push_back(
      number("intent.fusion.w_near", "", 0.0, 100.0, "proximity, -w ln(d + near_m)", fusion(&intent::FusionConfig::w_near)));
  t.push_back(number("intent.fusion.near_from_start", "", 0.0, 1.0,
                     "share of the proximity at the first sample taken off (how much closer hand and object came; 0: off)",
                     fusion(&intent::FusionConfig::near_from_start)));
  t.push_back(
      number("intent.fusion.approach_m", "m", 0.0, 1.0,
             "each object's goal: the vertical segment from it up to this height above it (a hand comes over, then descends)",
             fusion(&intent::FusionConfig::approach_m)));
  t.push_back(number("intent.fusion.above_prior", "", 0.0, 0.99,
                     "prior that the hand comes over its goal at a height, then descends (a joystick's modes; 0: off)",
                     fusion(&intent::FusionConfig::above_prior)));
  t.push_back(number("intent.fusion.above_m", "m", 0.0, 1.0, "the goal segments' height under that hypothesis",
                     fusion(&intent::FusionConfig::above_m)));
  t.push_back(boolean("intent.fusion.infer_up", "up from the objects' layout (the plane of 4+ objects, toward the hand); else +z",
                      [](C& c) -> bool& { return c.runtime.intent.fusion.infer_up; }));
  t.push_back(number("intent.fusion.near_m", "m", 1e-4, 1.0, "proximity softening", fusion(&intent::FusionConfig::near_m)));
  t.push_back(number("intent.fusion.w_stop", "", 0.0, 100.0,
                     "where the hand would stop at its deceleration, -w ln(|o - stop| + near_m) (0: off)",
                     fusion(&intent::FusionConfig::w_stop)));
  t.push_back(number("intent.fusion.stop_max_m", "m", 1e-3, 5.0, "cap of the predicted stopping distance",
                     fusion(&intent::FusionConfig::stop_max)));
  t.push_back(number("intent.fusion.stop_tau_s", "s", 0.0, 5.0, "causal low-pass of the stopping point and its weight",
                     fusion(&intent::FusionConfig::stop_tau)));
  t.push_back(number(
      "intent.fusion.stop_hold_m", "m", 0.0, 100.0,
      "once the hand no longer decelerates, the stopping point's weight fades by e per this much path (0: over stop_tau_s)",
      fusion(&intent::FusionConfig::stop_hold)));
  t.push_back(number("intent.fusion.decel_tau_s", "s", 1e-3, 5.0, "causal low-pass of the deceleration",
                     fusion(&intent::FusionConfig::decel_tau)));
  t.push_back(number("intent.fusion.stop_min_speed_m_per_s", "m/s", 0.0, 10.0, "no stopping point below this speed",
                     fusion(&intent::FusionConfig::stop_min_speed)));
  t.push_back(number("intent.fusion.stop_min_decel_m_per_s2", "m/s^2", 0.0, 100.0, "nor below this deceleration",
                     fusion(&intent::FusionConfig::stop_min_decel)));
  t.push_back(number("intent.fusion.stop_velocity_tau_s", "s", 0.0, 5.0,
                     "causal low-pass of the velocity the stopping point reads (sensor noise differentiated)",
                     fusion(&intent::FusionConfig::stop_velocity_tau)));
  t.push_back(boolean("intent.fusion.stop_coherent",
                      "the stopping point's weight times the steps' coherence (none in sensor noise)",
                      [](C& c) -> bool& { return c.runtime.intent.fusion.stop_coherent; }));
  t.push_back(integer(
      "intent.fusion.tcp_hypotheses", 1, 8,
      "points along the EE axis, 0 to tcp_max_m, that the hand may aim (a flange logged for the fingertips; 1: the recorded one)",
      [](C& c) -> int& { return c.runtime.intent.fusion.tcp_hypotheses; }));
  t.push_back(number("intent.fusion.tcp_max_m", "m", 0.0, 1.0, "the farthest of those points from the recorded one",
                     fusion(&intent::FusionConfig::tcp_max_m)));
  t.push_back(number("intent.fusion.tcp_prior", "", 0.01, 0.99, "prior that the hand aims the recorded point",
                     fusion(&intent::FusionConfig::tcp_prior)));
  t.push_back(number("intent.fusion.tcp_turn_rad", "rad", 0.0, 10.0,
                     "the wrist's coherent turn before those points' evidence counts fully (0: from the start)",
                     fusion(&intent::FusionConfig::tcp_turn_rad)));
  t.push_back(number("intent.fusion.tcp_turn_floor", "", 0.0, 1.0,
                     "share of those points' evidence that counts before the wrist has turned (1: all of it from the start)",
                     fusion(&intent::FusionConfig::tcp_turn_floor)));
  t.push_back(integer("intent.fusion.beta_hypotheses", 1, 5,
                      "filters of rationality beta x beta_spread^(h - (H-1)/2) whose scores are averaged (1: beta alone)",
                      [](C& c) -> int& { return c.runtime.intent.fusion.beta_hypotheses; }));
  t.push_back(number("intent.fusion.beta_spread", "", 1.0, 10.0, "factor between neighbouring hypotheses' beta",
                     fusion(&intent::FusionConfig::beta_spread)));
  t.push_back(number("intent.fusion_lstm.weight", "", 0.0, 10.0, "exponent of the LSTM in fusion-lstm's product",
                     [](C& c) -> double& { return c.runtime.intent.fusion_lstm.weight; }));
  t.push_back(number("intent.fusion_lstm.tau_s", "s", 0.0, 5.0, "causal low-pass of the LSTM's log-probabilities",
                     [](C& c) -> double& { return c.runtime.intent.fusion_lstm.tau; }));
  t.push_back(number("estimate.cap", "", 0.5, 1.0, "top goal probability cap",
                     [](C& c) -> double& { return c.runtime.control.estimate.cap; }));
  t.push_back(number("estimate.hysteresis", "", 0.0, 1.0, "margin to switch goal",
                     [](C& c) -> double& { return c.runtime.control.estimate.hysteresis; }));
  // Guidance.
  std::vector<std::string> kinds;
  for (auto k : {guidance::PotentialKind::Paraboloidal, guidance::PotentialKind::Conical, guidance::PotentialKind::Exponential,
                 guidance::PotentialKind::Gaussian, guidance::PotentialKind::DualPhase})
    kinds.emplace_back(guidance::toString(k));
  t.push_back(choice(
      "potential.kind", kinds, "attractive potential toward the predicted goal",
      [](const C& c) { return guidance::toString(c.runtime.control.potential.kind); },
      [](C& c, const std::string& v) { c.runtime.control.potential.kind = guidance::potentialFromString(v); }));
  t.push_back(number("potential.k", "N/m or N", 0.0, 1000.0, "paraboloidal (N/m) or conical (N) gain",
                     [](C& c) -> double& { return c.runtime.control.potential.k; }));
  t.push_back(number("potential.amplitude_j", "J", 0.0, 100.0, "A of exponential, gaussian, dual_phase",
                     [](C& c) -> double& { return c.runtime.control.potential.amplitude; }));
  t.push_back(number("potential.sigma_m", "m", 1e-3, 10.0, "width of exponential, gaussian, dual_phase",
                     [](C& c) -> double& { return c.runtime.control.potential.sigma; }));
  t.push_back(number("potential.threshold_m", "m", 1e-3, 10.0, "dual_phase switch distance",
                     [](C& c) -> double& { return c.runtime.control.potential.threshold; }));
  t.push_back(number("potential.goal_radius_m", "m", 0.0, 0.5, "the force tapers to zero inside",
                     [](C& c) -> double& { return c.runtime.control.potential.goal_radius; }));
  t.push_back(boolean("agreement.enabled", "pull scaled by how far the operator's own motion heads to the predicted goal",
                      [](C& c) -> bool& { return c.runtime.control.agreement_gating; }));
  t.push_back(number("agreement.min_cos", "", -1.0, 0.99, "cos of the angle at which the pull is zero",
                     [](C& c) -> double& { return c.runtime.control.agreement_cos; }));
  t.push_back(number("agreement.tau_s", "s", 1e-3, 2.0, "velocity low-pass",
                     [](C& c) -> double& { return c.runtime.control.agreement_tau; }));
  t.push_back(number("agreement.speed_m_per_s", "m/s", 0.0, 2.0,
                     "slower: pulled as without gating (0: always gated, a standing hand is not pulled)",
                     [](C& c) -> double& { return c.runtime.control.agreement_speed; }));
  t.push_back(boolean("blend_goals", "pull toward every object weighted by its probability, not the predicted goal alone",
                      [](C& c) -> bool& { return c.runtime.control.blend_goals; }));
  t.push_back(choice(
      "field", {"potential", "harmonic"},
      "potential (straight to the goal) | harmonic (around the other objects, no local minima)",
      [](const C& c) { return runtime::toString(c.runtime.control.field); },
      [](C& c, const std::string& v) { c.runtime.control.field = v == "harmonic" ? Field::Harmonic : Field::Potential; }));
  t.push_back(vector3("harmonic.workspace_min_m", "m", -10, 10, "grid box, world frame (field: harmonic)",
                      [](C& c) -> Eigen::Vector3d& { return c.runtime.control.harmonic.min; }));
  t.push_back(vector3("harmonic.workspace_max_m", "m", -10, 10, "",
                      [](C& c) -> Eigen::Vector3d& { return c.runtime.control.harmonic.max; }));
  t.push_back(number("harmonic.resolution_m", "m", 0.005, 0.2, "per cell",
                     [](C& c) -> double& { return c.runtime.control.harmonic.resolution; }));
  t.push_back(number("harmonic.obstacle_padding_m", "m", 0.0, 0.3, "added around non-goal objects",
                     [](C& c) -> double& { return c.runtime.control.harmonic.obstacle_padding; }));
  t.push_back(integer("harmonic.max_iterations", 1, 1000000, "relaxation sweeps",
                      [](C& c) -> int& { return c.runtime.control.harmonic.max_iterations; }));
  t.push_back(boolean("repulsion.enabled", "Khatib, from non-goal objects (off in thesis mode)",
                      [](C& c) -> bool& { return c.runtime.control.repulsion.enabled; }));
  t.push_back(
      number("repulsion.eta", "N m^2", 0.0, 10.0, "gain", [](C& c) -> double& { return c.runtime.control.repulsion.eta; }));
  t.push_back(number("repulsion.rho0_m", "m", 1e-3, 2.0, "influence distance",
                     [](C& c) -> double& { return c.runtime.control.repulsion.rho0; }));
  t.push_back(number("repulsion.max_force_n", "N", 0.0, 100.0, "cap",
                     [](C& c) -> double& { return c.runtime.control.repulsion.max_force; }));
  t.push_back(choice(
      "shaping.frame", {"mapping", "ee_then_fixed"}, "mapping (R_dr^T F) | ee_then_fixed (thesis G' = R^-1 G, then ee_to_device)",
      [](const C& c) { return c.runtime.control.shaping.frame == guidance::ForceFrame::Mapping ? "mapping" : "ee_then_fixed"; },
      [](C& c, const std::string& v) {
        c.runtime.control.shaping.frame = v == "mapping" ? guidance::ForceFrame::Mapping : guidance::ForceFrame::EeThenFixed;
      }));
  t.push_back(rotation("shaping.device_to_robot", "THE device -> robot rotation (row-major); the clutch mapping uses it too",
                       [](C& c) -> Eigen::Matrix3d& { return c.runtime.control.shaping.device_to_robot; }));
  t.push_back(rotation("shaping.ee_to_device", "for frame: ee_then_fixed",
                       [](C& c) -> Eigen::Matrix3d& { return c.runtime.control.shaping.ee_to_device; }));
  t.push_back(
      number("shaping.gain", "", 0.0, 10.0, "guidance gain", [](C& c) -> double& { return c.runtime.control.shaping.gain; }));
  t.push_back(number("shaping.max_gain", "", 0.0, 10.0, "the gain's ceiling",
                     [](C& c) -> double& { return c.runtime.control.shaping.max_gain; }));
  t.push_back(number("shaping.max_force_n", "N", 0.0, 100.0, "saturation (omega.7: 12 N)",
                     [](C& c) -> double& { return c.runtime.control.shaping.max_force; }));
  t.push_back(number("shaping.slew_rate_n_per_s", "N/s", 1.0, 1e6, "force rate limit",
                     [](C& c) -> double& { return c.runtime.control.shaping.slew_rate; }));
  t.push_back(number("shaping.fault_ramp_time_s", "s", 1e-4, 1.0, "a fault takes the force to zero in this time",
                     [](C& c) -> double& { return c.runtime.control.shaping.fault_ramp_time; }));
  t.push_back(boolean("shaping.confidence_scaling", "force scaled by the goal's probability",
                      [](C& c) -> bool& { return c.runtime.control.shaping.confidence_scaling; }));
  // Robot command.
  t.push_back(number("robot.rate_hz", "Hz", 1.0, 10000.0, "robot command rate (UR CB3: 125, e-series: 500)",
                     [](C& c) -> double& { return c.robot_rate; }));
  t.push_back(number("robot.objects_timeout_s", "s", 1e-3, 60.0, "no object list for longer: no objects, the force ramps to zero",
                     [](C& c) -> double& { return c.objects_timeout; }));
  t.push_back(number("robot.joints_timeout_s", "s", 1e-3, 10.0, "no joint state for longer: zero joint velocities",
                     [](C& c) -> double& { return c.joints_timeout; }));
  t.push_back(number("robot.twist_gain_per_s", "1/s", 1e-3, 100.0, "twist = gain (target - EE), for MoveIt Servo",
                     [](C& c) -> double& { return c.twist_gain; }));
  t.push_back(number("robot.max_twist_speed_m_per_s", "m/s", 1e-3, 5.0, "cap on the linear twist",
                     [](C& c) -> double& { return c.max_twist_speed; }));
  t.push_back(number("robot.joint_gain_per_s", "1/s", 0.1, 100.0, "joint-space P gain of the velocity controller",
                     [](C& c) -> double& { return c.controller.gain; }));
  t.push_back(number("robot.max_joint_jump_rad", "rad", 0.01, 6.3, "IK solutions farther than this from q are rejected",
                     [](C& c) -> double& { return c.controller.max_joint_jump; }));
  t.push_back(number("robot.singularity_slowdown_m3", "m^3", 0.0, 1.0, "manipulability below which the speed is scaled down",
                     [](C& c) -> double& { return c.controller.singularity_slowdown; }));
  t.push_back(number("robot.singularity_min_scale", "", 0.0, 1.0, "speed scale reached at manipulability 0",
                     [](C& c) -> double& { return c.controller.singularity_min_scale; }));
  // Clutch mapping.
  t.push_back(number("mapping.position_scale", "", 0.01, 100.0, "robot metres per handle metre",
                     [](C& c) -> double& { return c.mapping.position_scale; }));
  t.push_back(boolean("mapping.map_orientation", "false: the orientation stays at the clutch press's",
                      [](C& c) -> bool& { return c.mapping.map_orientation; }));
  t.push_back(number("mapping.table_z_m", "m", -5.0, 5.0, "table top height, world frame",
                     [](C& c) -> double& { return c.mapping.workspace.table_z; }));
  t.push_back(number("mapping.min_height_m", "m", 0.0, 2.0, "lowest target above the table",
                     [](C& c) -> double& { return c.mapping.workspace.min_height; }));
  t.push_back(number("mapping.max_height_m", "m", 0.0, 5.0, "highest target above the table",
                     [](C& c) -> double& { return c.mapping.workspace.max_height; }));
  t.push_back(vector3("mapping.shoulder_m", "m", -5, 5, "reach is measured from here (UR5 d1)",
                      [](C& c) -> Eigen::Vector3d& { return c.mapping.workspace.shoulder; }));
  t.push_back(number("mapping.max_reach_m", "m", 0.05, 5.0, "farthest target from the shoulder (UR5 reach 0.85)",
                     [](C& c) -> double& { return c.mapping.workspace.max_reach; }));
  t.push_back(number("mapping.min_reach_m", "m", 0.0, 5.0, "nearest target to the shoulder axis",
                     [](C& c) -> double& { return c.mapping.workspace.min_reach; }));
  return t;
}

std::string joinChoices(const std::vector<std::string>& v) {
  if (v.size() == 2) return v[0] + " or " + v[1];
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? " | " : "") + v[i];
  return s;
}

ParamValue readValue(const YamlReader& r, const Parameter& p, const YAML::Node& n, const std::string& key) {
  switch (p.type) {
    case ParamType::Number: return r.number(n, key, p.min, p.max);
    case ParamType::Integer: return r.integer(n, key, static_cast<int>(p.min), static_cast<int>(p.max));
    case ParamType::Boolean: return r.boolean(n, key);
    case ParamType::Choice: {
      std::string v = r.text(n, key);
      for (const auto& c : p.choices)
        if (c == v) return v;
      r.fail(n, key, fmt::format("expected {}, found '{}'", joinChoices(p.choices), v));
    }
    case ParamType::Vector3: return Eigen::Vector3d(r.vector(n, key, 3, p.min, p.max));
    case ParamType::Rotation: return r.rotation(n, key);
  }
  r.fail(n, key, "unknown parameter type");
}

// Visits the mapping at `path` ("" = the root): its keys are the table's next segments.
void visit(const YamlReader& r, const YAML::Node& node, const std::string& path, SessionConfig& c) {
  const std::string prefix = path.empty() ? "" : path + ".";
  std::map<std::string, YamlReader::KeyHandler> handlers;
  for (const auto& p : sessionParameters()) {
    if (p.key.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = p.key.substr(prefix.size());
    const auto dot = rest.find('.');
    const std::string name = rest.substr(0, dot);
    if (handlers.count(name)) continue;
    if (dot == std::string::npos)
      handlers[name] = [&r, &p, &c](const YAML::Node& n, const std::string& k) { p.set(c, readValue(r, p, n, k)); };
    else
      handlers[name] = [&r, &c](const YAML::Node& n, const std::string& k) { visit(r, n, k, c); };
  }
  r.section(node, path, handlers);
}

std::string valueText(const Parameter& p, const SessionConfig& c) {
  const ParamValue v = p.get(c);
  switch (p.type) {
    case ParamType::Number: return fmt::format("{:g}", std::get<double>(v));
    case ParamType::Integer: return fmt::format("{}", std::get<int>(v));
    case ParamType::Boolean: return std::get<bool>(v) ? "true" : "false";
    case ParamType::Choice: return std::get<std::string>(v);
    case ParamType::Vector3: {
      const auto& x = std::get<Eigen::Vector3d>(v);
      return fmt::format("[{:g}, {:g}, {:g}]", x.x(), x.y(), x.z());
    }
    case ParamType::Rotation: {
      const auto& m = std::get<Eigen::Matrix3d>(v);
      return fmt::format("[{:g}, {:g}, {:g}, {:g}, {:g}, {:g}, {:g}, {:g}, {:g}]", m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1),
                         m(1, 2), m(2, 0), m(2, 1), m(2, 2));
    }
  }
  return {};
}

void crossCheck(const YamlReader& r, const YAML::Node& root, const SessionConfig& c) {
  const auto& s = c.runtime.control;
  if ((s.harmonic.min.array() >= s.harmonic.max.array()).any())
    r.fail(root, "harmonic.workspace_max_m", "must exceed harmonic.workspace_min_m on every axis");
  if (s.shaping.gain > s.shaping.max_gain) r.fail(root, "shaping.gain", "must not exceed shaping.max_gain");
  if (s.shaping.max_force / s.shaping.fault_ramp_time > s.shaping.slew_rate)
    r.fail(root, "shaping.slew_rate_n_per_s", "too low for the fault ramp: max_force_n / fault_ramp_time_s must not exceed it");
  if (c.mapping.workspace.min_height >= c.mapping.workspace.max_height)
    r.fail(root, "mapping.max_height_m", "must exceed mapping.min_height_m");
  if (c.mapping.workspace.min_reach >= c.mapping.workspace.max_reach)
    r.fail(root, "mapping.max_reach_m", "must exceed mapping.min_reach_m");
  try {
    checkSessionConfig(c);
  } catch (const std::invalid_argument& e) {
    r.fail(root, "", e.what());
  }
}

}  // namespace

const std::vector<Parameter>& sessionParameters() {
  static const std::vector<Parameter> table = makeTable();
  return table;
}

SessionConfig parseSessionConfig(const std::string& yaml, const std::string& source, const SessionConfig& base) {
  SessionConfig c = base;
  const YamlReader r{source};
  const YAML::Node root = r.load(yaml);
  if (root.IsNull()) return c;
  r.guard([&] { visit(r, root, "", c); });
  crossCheck(r, root, c);
  return c;
}

SessionConfig loadSessionConfig(const std::string& path) {
  return parseSessionConfig(readWholeFile(path, kMaxConfigBytes), path);
}

void setParameter(SessionConfig& config, const std::string& key, const std::string& yaml_value, const std::string& source) {
  const YamlReader r{source};
  for (const auto& p : sessionParameters()) {
    if (p.key != key) continue;
    const YAML::Node n = r.load(yaml_value);
    r.guard([&] { p.set(config, readValue(r, p, n, key)); });
    return;
  }
  throw InputError(source, 0, key, "unknown parameter", "key");
}

std::string formatSessionConfig(const SessionConfig& c) {
  std::string y = "# intentguide session configuration (intentguide config). Units in the key names; every key optional.\n";
  std::vector<std::string> open;  // the sections written so far, outermost first
  for (const auto& p : sessionParameters()) {
    std::vector<std::string> parts;
    for (std::size_t a = 0, b; a <= p.key.size(); a = b + 1) {
      b = p.key.find('.', a);
      if (b == std::string::npos) b = p.key.size();
      parts.push_back(p.key.substr(a, b - a));
    }
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (std::size_t d = common; d + 1 < parts.size(); ++d) {
      y += fmt::format("{:{}}{}:\n", "", 2 * d, parts[d]);
      open.push_back(parts[d]);
    }
    const std::string line = fmt::format("{:{}}{}: {}", "", 2 * (parts.size() - 1), parts.back(), valueText(p, c));
    std::string comment = p.doc;
    if (p.type == ParamType::Choice && p.doc.find('|') == std::string::npos) comment += " (" + joinChoices(p.choices) + ")";
    if (comment.empty())
      y += line + "\n";
    else
      y += fmt::format("{:<40} # {}\n", line, comment);
  }
  return y;
}

}  // namespace intentguide::session
