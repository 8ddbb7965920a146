# intentguide runtime configuration. Units in the key names; every key optional.
guidance_rate_hz: 1000        # guidance loop rate (thesis: 100)
prediction_period_s: 0.01     # prediction every ... (thesis: 0.06)
ee_timeout_s: 0.05            # no EE pose for longer: force ramps to zero
prediction_timeout_s: 0.05    # prediction older than this: force ramps to zero
intent:
  method: fusion                # fusion (shipped: leads on held-out operator families) | lstm (needs a model)
  fusion:                     # Bayes goal filter, intent/predictor.hpp FusionConfig
    position_tau_s: 0.05        # causal low-pass of the EE position
    step_m: 0.005               # evidence every this much path
    beta_per_m: 160             # rationality on the progress toward each object
    hazard_per_m: 2            # change-of-mind rate per metre of path
    hazard_per_s: 0.02         # and per second
    w_heading: 1               # heading of the last step
    heading_fade_s: 0.5        # heading cue fades after the hand stops
    kappa_axis_per_m: 50        # EE axis concentration of an informative wrist
    axis_prior: 0.5            # prior that the wrist points at the goal
    w_axis: 0                  # EE axis in the score, times P(informative)^3
    w_near: 2                  # proximity, -w ln(d + near_m)
    near_m: 0.02
estimate:
  cap: 0.99                   # top goal probability cap
  hysteresis: 0.05            # margin to switch goal
potential:
  kind: dual_phase             # paraboloidal | conical | exponential | gaussian | dual_phase
  k: 20                      # N/m (paraboloidal) or N (conical)
  amplitude_j: 2             # A of exponential, gaussian, dual_phase
  sigma_m: 0.15
  threshold_m: 0.5             # dual_phase switch distance
  goal_radius_m: 0.01          # force tapers to zero inside
agreement:                    # pull scaled by how far the operator's own motion heads to the predicted goal
  enabled: true
  min_cos: 0.5                # cos of the angle at which the pull is zero
  tau_s: 0.1                  # velocity low-pass
  speed_m_per_s: 0.02         # slower: no gating
field: potential              # potential (straight to the goal) | harmonic (around the other objects, no local minima)
harmonic:                     # grid for field: harmonic, solved when a scene is set
  workspace_min_m: [0, -0.7, 0]
  workspace_max_m: [0.95, 0.7, 0.6]
  resolution_m: 0.02
  obstacle_padding_m: 0.02
  max_iterations: 3000
repulsion:                    # Khatib, from non-goal objects (off in thesis mode)
  enabled: false
  eta: 0.002                # N m^2
  rho0_m: 0.08
  max_force_n: 4
shaping:
  frame: mapping               # mapping (R_dr^T F) | ee_then_fixed (thesis G' = R^-1 G, then ee_to_device)
  device_to_robot: [1, 0, 0, 0, 1, 0, 0, 0, 1]   # row-major, as the clutch mapping
  ee_to_device: [1, 0, 0, 0, 1, 0, 0, 0, 1]
  gain: 1
  max_gain: 3
  max_force_n: 12               # omega.7: 12 N
  slew_rate_n_per_s: 1500
  fault_ramp_time_s: 0.01
  confidence_scaling: true
