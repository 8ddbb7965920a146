#include "intentguide/runtime/config.hpp"

#include <fmt/format.h>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "intentguide/core/yaml_reader.hpp"

namespace intentguide::runtime {

RuntimeConfig parseRuntimeConfig(const std::string& yaml, const std::string& source) {
  RuntimeConfig c;
  const YamlReader r{source};
  const YAML::Node root = r.load(yaml);
  if (root.IsNull()) return c;
  auto& s = c.control;
  r.guard([&] {
    r.section(
        root, "",
        {{"guidance_rate_hz", [&](const YAML::Node& n, const std::string& k) { c.guidance_rate = r.number(n, k, 10, 10000); }},
         {"prediction_period_s",
          [&](const YAML::Node& n, const std::string& k) { s.prediction_period = r.number(n, k, 1e-3, 1.0); }},
         {"ee_timeout_s", [&](const YAML::Node& n, const std::string& k) { s.ee_timeout = r.number(n, k, 1e-3, 1.0); }},
         {"prediction_timeout_s",
          [&](const YAML::Node& n, const std::string& k) { s.prediction_timeout = r.number(n, k, 1e-3, 2.0); }},
         {"intent",
          [&](const YAML::Node& n, const std::string& k) {
            auto& f = c.intent.fusion;
            r.section(
                n, k,
                {{"method",
                  [&](const YAML::Node& m, const std::string& q) {
                    const std::string v = r.text(m, q);
                    if (v == "fusion")
                      c.intent.method = IntentMethod::Fusion;
                    else if (v == "lstm")
                      c.intent.method = IntentMethod::Lstm;
                    else
                      r.fail(m, q, "expected fusion or lstm, found '" + v + "'");
                  }},
                 {"fusion", [&](const YAML::Node& m, const std::string& q) {
                    r.section(
                        m, q,
                        {{"position_tau_s",
                          [&](const YAML::Node& x, const std::string& y) { f.position_tau = r.number(x, y, 0.0, 2.0); }},
                         {"step_m", [&](const YAML::Node& x, const std::string& y) { f.step = r.number(x, y, 1e-4, 0.1); }},
                         {"beta_per_m", [&](const YAML::Node& x, const std::string& y) { f.beta = r.number(x, y, 0.0, 1e4); }},
                         {"hazard_per_m",
                          [&](const YAML::Node& x, const std::string& y) { f.hazard_per_m = r.number(x, y, 0.0, 1e3); }},
                         {"hazard_per_s",
                          [&](const YAML::Node& x, const std::string& y) { f.hazard_per_s = r.number(x, y, 0.0, 1e3); }},
                         {"w_heading",
                          [&](const YAML::Node& x, const std::string& y) { f.w_heading = r.number(x, y, 0.0, 100.0); }},
                         {"heading_fade_s",
                          [&](const YAML::Node& x, const std::string& y) { f.heading_fade = r.number(x, y, 1e-3, 60.0); }},
                         {"kappa_axis_per_m",
                          [&](const YAML::Node& x, const std::string& y) { f.kappa_axis = r.number(x, y, 0.0, 1e4); }},
                         {"axis_prior",
                          [&](const YAML::Node& x, const std::string& y) { f.axis_prior = r.number(x, y, 0.0, 1.0); }},
                         {"w_axis", [&](const YAML::Node& x, const std::string& y) { f.w_axis = r.number(x, y, 0.0, 100.0); }},
                         {"w_near", [&](const YAML::Node& x, const std::string& y) { f.w_near = r.number(x, y, 0.0, 100.0); }},
                         {"near_m", [&](const YAML::Node& x, const std::string& y) { f.near_m = r.number(x, y, 1e-4, 1.0); }}});
                  }}});
          }},
         {"estimate",
          [&](const YAML::Node& n, const std::string& k) {
            r.section(n, k,
                      {{"cap", [&](const YAML::Node& m, const std::string& q) { s.estimate.cap = r.number(m, q, 0.5, 1.0); }},
                       {"hysteresis",
                        [&](const YAML::Node& m, const std::string& q) { s.estimate.hysteresis = r.number(m, q, 0.0, 1.0); }}});
          }},
         {"potential",
          [&](const YAML::Node& n, const std::string& k) {
            auto& p = s.potential;
            r.section(
                n, k,
                {{"kind",
                  [&](const YAML::Node& m, const std::string& q) {
                    try {
                      p.kind = guidance::potentialFromString(r.text(m, q));
                    } catch (const std::invalid_argument& e) {
                      r.fail(m, q, e.what());
                    }
                  }},
                 {"k", [&](const YAML::Node& m, const std::string& q) { p.k = r.number(m, q, 0.0, 1000.0); }},
                 {"amplitude_j", [&](const YAML::Node& m, const std::string& q) { p.amplitude = r.number(m, q, 0.0, 100.0); }},
                 {"sigma_m", [&](const YAML::Node& m, const std::string& q) { p.sigma = r.number(m, q, 1e-3, 10.0); }},
                 {"threshold_m", [&](const YAML::Node& m, const std::string& q) { p.threshold = r.number(m, q, 1e-3, 10.0); }},
                 {"goal_radius_m",
                  [&](const YAML::Node& m, const std::string& q) { p.goal_radius = r.number(m, q, 0.0, 0.5); }}});
          }},
         {"agreement",
          [&](const YAML::Node& n, const std::string& k) {
            r.section(
                n, k,
                {{"enabled", [&](const YAML::Node& m, const std::string& q) { s.agreement_gating = r.boolean(m, q); }},
                 {"min_cos", [&](const YAML::Node& m, const std::string& q) { s.agreement_cos = r.number(m, q, -1.0, 0.99); }},
                 {"tau_s", [&](const YAML::Node& m, const std::string& q) { s.agreement_tau = r.number(m, q, 1e-3, 2.0); }},
                 {"speed_m_per_s",
                  [&](const YAML::Node& m, const std::string& q) { s.agreement_speed = r.number(m, q, 0.0, 2.0); }}});
          }},
         {"field",
          [&](const YAML::Node& n, const std::string& k) {
            const std::string f = r.text(n, k);
            if (f == "potential")
              s.field = Field::Potential;
            else if (f == "harmonic")
              s.field = Field::Harmonic;
            else
              r.fail(n, k, "expected potential or harmonic, found '" + f + "'");
          }},
         {"harmonic",
          [&](const YAML::Node& n, const std::string& k) {
            auto& h = s.harmonic;
            r.section(
                n, k,
                {{"workspace_min_m", [&](const YAML::Node& m, const std::string& q) { h.min = r.vector(m, q, 3, -10, 10); }},
                 {"workspace_max_m", [&](const YAML::Node& m, const std::string& q) { h.max = r.vector(m, q, 3, -10, 10); }},
                 {"resolution_m", [&](const YAML::Node& m, const std::string& q) { h.resolution = r.number(m, q, 0.005, 0.2); }},
                 {"obstacle_padding_m",
                  [&](const YAML::Node& m, const std::string& q) { h.obstacle_padding = r.number(m, q, 0.0, 0.3); }},
                 {"max_iterations",
                  [&](const YAML::Node& m, const std::string& q) { h.max_iterations = r.integer(m, q, 1, 1000000); }}});
          }},
         {"repulsion",
          [&](const YAML::Node& n, const std::string& k) {
            auto& p = s.repulsion;
            r.section(
                n, k,
                {{"enabled", [&](const YAML::Node& m, const std::string& q) { p.enabled = r.boolean(m, q); }},
                 {"eta", [&](const YAML::Node& m, const std::string& q) { p.eta = r.number(m, q, 0.0, 10.0); }},
                 {"rho0_m", [&](const YAML::Node& m, const std::string& q) { p.rho0 = r.number(m, q, 1e-3, 2.0); }},
                 {"max_force_n", [&](const YAML::Node& m, const std::string& q) { p.max_force = r.number(m, q, 0.0, 100.0); }}});
          }},
         {"shaping", [&](const YAML::Node& n, const std::string& k) {
            auto& p = s.shaping;
            r.section(
                n, k,
                {{"frame",
                  [&](const YAML::Node& m, const std::string& q) {
                    const std::string f = r.text(m, q);
                    if (f == "mapping")
                      p.frame = guidance::ForceFrame::Mapping;
                    else if (f == "ee_then_fixed")
                      p.frame = guidance::ForceFrame::EeThenFixed;
                    else
                      r.fail(m, q, "expected mapping or ee_then_fixed, found '" + f + "'");
                  }},
                 {"device_to_robot", [&](const YAML::Node& m, const std::string& q) { p.device_to_robot = r.rotation(m, q); }},
                 {"ee_to_device", [&](const YAML::Node& m, const std::string& q) { p.ee_to_device = r.rotation(m, q); }},
                 {"gain", [&](const YAML::Node& m, const std::string& q) { p.gain = r.number(m, q, 0.0, 10.0); }},
                 {"max_gain", [&](const YAML::Node& m, const std::string& q) { p.max_gain = r.number(m, q, 0.0, 10.0); }},
                 {"max_force_n", [&](const YAML::Node& m, const std::string& q) { p.max_force = r.number(m, q, 0.0, 100.0); }},
                 {"slew_rate_n_per_s",
                  [&](const YAML::Node& m, const std::string& q) { p.slew_rate = r.number(m, q, 1.0, 1e6); }},
                 {"fault_ramp_time_s",
                  [&](const YAML::Node& m, const std::string& q) { p.fault_ramp_time = r.number(m, q, 1e-4, 1.0); }},
                 {"confidence_scaling",
                  [&](const YAML::Node& m, const std::string& q) { p.confidence_scaling = r.boolean(m, q); }}});
          }}});
  });
  if ((s.harmonic.min.array() >= s.harmonic.max.array()).any())
    r.fail(root, "harmonic.workspace_max_m", "must exceed harmonic.workspace_min_m on every axis");
  if (s.shaping.gain > s.shaping.max_gain) r.fail(root, "shaping.gain", "must not exceed shaping.max_gain");
  if (s.shaping.max_force / s.shaping.fault_ramp_time > s.shaping.slew_rate)
    r.fail(root, "shaping.slew_rate_n_per_s", "too low for the fault ramp: max_force_n / fault_ramp_time_s must not exceed it");
  return c;
}

RuntimeConfig loadRuntimeConfig(const std::string& path) { return parseRuntimeConfig(readWholeFile(path), path); }

std::string formatRuntimeConfig(const RuntimeConfig& c) {
  const auto& s = c.control;
  auto rot = [](const Eigen::Matrix3d& m) {
    return fmt::format("[{:g}, {:g}, {:g}, {:g}, {:g}, {:g}, {:g}, {:g}, {:g}]", m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1),
                       m(1, 2), m(2, 0), m(2, 1), m(2, 2));
  };
  std::string y = "# intentguide runtime configuration. Units in the key names; every key optional.\n";
  y += fmt::format("guidance_rate_hz: {:g}        # guidance loop rate (thesis: 100)\n", c.guidance_rate);
  y += fmt::format("prediction_period_s: {:g}     # prediction every ... (thesis: 0.06)\n", s.prediction_period);
  y += fmt::format("ee_timeout_s: {:g}            # no EE pose for longer: force ramps to zero\n", s.ee_timeout);
  y += fmt::format("prediction_timeout_s: {:g}    # prediction older than this: force ramps to zero\n", s.prediction_timeout);
  const auto& f = c.intent.fusion;
  y += fmt::format(
      "intent:\n  method: {}                # fusion (shipped: leads on held-out operator families) | lstm (needs a model)\n"
      "  fusion:                     # Bayes goal filter, intent/predictor.hpp FusionConfig\n"
      "    position_tau_s: {:g}        # causal low-pass of the EE position\n"
      "    step_m: {:g}               # evidence every this much path\n"
      "    beta_per_m: {:g}             # rationality on the progress toward each object\n"
      "    hazard_per_m: {:g}            # change-of-mind rate per metre of path\n"
      "    hazard_per_s: {:g}         # and per second\n"
      "    w_heading: {:g}               # heading of the last step\n"
      "    heading_fade_s: {:g}        # heading cue fades after the hand stops\n"
      "    kappa_axis_per_m: {:g}        # EE axis concentration of an informative wrist\n"
      "    axis_prior: {:g}            # prior that the wrist points at the goal\n"
      "    w_axis: {:g}                  # EE axis in the score, times P(informative)^3\n"
      "    w_near: {:g}                  # proximity, -w ln(d + near_m)\n"
      "    near_m: {:g}\n",
      toString(c.intent.method), f.position_tau, f.step, f.beta, f.hazard_per_m, f.hazard_per_s, f.w_heading, f.heading_fade,
      f.kappa_axis, f.axis_prior, f.w_axis, f.w_near, f.near_m);
  y += fmt::format(
      "estimate:\n  cap: {:g}                   # top goal probability cap\n  hysteresis: {:g}            # margin to switch "
      "goal\n",
      s.estimate.cap, s.estimate.hysteresis);
  y += fmt::format("potential:\n  kind: {}             # paraboloidal | conical | exponential | gaussian | dual_phase\n",
                   guidance::toString(s.potential.kind));
  y += fmt::format(
      "  k: {:g}                      # N/m (paraboloidal) or N (conical)\n  amplitude_j: {:g}             # A of exponential, "
      "gaussian, dual_phase\n",
      s.potential.k, s.potential.amplitude);
  y += fmt::format(
      "  sigma_m: {:g}\n  threshold_m: {:g}             # dual_phase switch distance\n  goal_radius_m: {:g}          # force "
      "tapers to zero inside\n",
      s.potential.sigma, s.potential.threshold, s.potential.goal_radius);
  y += fmt::format(
      "agreement:                    # pull scaled by how far the operator's own motion heads to the predicted goal\n"
      "  enabled: {}\n  min_cos: {:g}                # cos of the angle at which the pull is zero\n"
      "  tau_s: {:g}                  # velocity low-pass\n  speed_m_per_s: {:g}         # slower: no gating\n",
      s.agreement_gating, s.agreement_cos, s.agreement_tau, s.agreement_speed);
  const auto& h = s.harmonic;
  y += fmt::format(
      "field: {}              # potential (straight to the goal) | harmonic (around the other objects, no local minima)\n"
      "harmonic:                     # grid for field: harmonic, solved when a scene is set\n  workspace_min_m: [{:g}, {:g}, "
      "{:g}]\n"
      "  workspace_max_m: [{:g}, {:g}, {:g}]\n  resolution_m: {:g}\n  obstacle_padding_m: {:g}\n  max_iterations: {}\n",
      toString(s.field), h.min.x(), h.min.y(), h.min.z(), h.max.x(), h.max.y(), h.max.z(), h.resolution, h.obstacle_padding,
      h.max_iterations);
  y += fmt::format(
      "repulsion:                    # Khatib, from non-goal objects (off in thesis mode)\n  enabled: {}\n  eta: {:g}            "
      "    # N m^2\n  rho0_m: {:g}\n  max_force_n: {:g}\n",
      s.repulsion.enabled, s.repulsion.eta, s.repulsion.rho0, s.repulsion.max_force);
  y += fmt::format(
      "shaping:\n  frame: {}               # mapping (R_dr^T F) | ee_then_fixed (thesis G' = R^-1 G, then ee_to_device)\n",
      s.shaping.frame == guidance::ForceFrame::Mapping ? "mapping" : "ee_then_fixed");
  y += fmt::format("  device_to_robot: {}   # row-major, as the clutch mapping\n  ee_to_device: {}\n",
                   rot(s.shaping.device_to_robot), rot(s.shaping.ee_to_device));
  y += fmt::format(
      "  gain: {:g}\n  max_gain: {:g}\n  max_force_n: {:g}               # omega.7: 12 N\n  slew_rate_n_per_s: {:g}\n  "
      "fault_ramp_time_s: {:g}\n  confidence_scaling: {}\n",
      s.shaping.gain, s.shaping.max_gain, s.shaping.max_force, s.shaping.slew_rate, s.shaping.fault_ramp_time,
      s.shaping.confidence_scaling);
  return y;
}

}  // namespace intentguide::runtime
