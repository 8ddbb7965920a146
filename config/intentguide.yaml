# intentguide session configuration (intentguide config). Units in the key names; every key optional.
guidance_rate_hz: 1000                   # device loop: the handle force (thesis: 100)
prediction_period_s: 0.01                # prediction every ... (thesis: 0.06)
ee_timeout_s: 0.05                       # no EE pose for longer: the force ramps to zero
prediction_timeout_s: 0.05               # prediction older than this: the force ramps to zero
prediction_mode: inline                  # inline: in the device loop (deterministic) | thread: on its own thread (live)
tcp_m: [0, 0, 0]                         # the tool point the operator steers, EE (tool0) frame: what prediction and guidance read (fingertips: 0 0 0.15)
intent:
  method: fusion                         # fusion (shipped) | lstm | lstm+filter | fusion-lstm (fusion x the low-passed LSTM; these three need a model) | the baselines: bayes (MaxEnt) | javdani | hmm | closing | nearest | heading | angle | trajectron (Robot Trajectron-style; its own model file)
  fusion:
    position_tau_s: 0.05                 # causal low-pass of the EE position
    step_m: 0.005                        # evidence every this much path
    min_step_m: 0                        # the step shrinks to this as the motion's coherence rises (0: step_m always)
    trigger_tau_s: 0.2                   # the step is taken when a slower low-pass has moved step_m (0: off)
    beta_per_m: 160                      # rationality on the progress toward each object
    hazard_per_m: 8                      # change-of-mind rate per metre of path
    hazard_per_s: 0.02                   # and per second
    coherence_gain: 0.6                  # steps count times the low-passed cos between consecutive steps (this gain; 0: off)
    coherence_floor: 0.3                 # the least a step counts (coherence_gain > 0)
    hazard_tau_s: 0.3                    # hazard_per_m counts the path of this slower low-pass (0: position_tau_s's)
    w_heading: 1                         # heading of the last step
    heading_fade_s: 0.5                  # the heading cue fades after the hand stops
    w_curve: 5                           # the way the path bends (a curving reach turns toward its goal)
    curve_gain: 0.8                      # per-step gain of the bend's low-pass
    onset_m: 0.05                        # the step under way counts at once over this much of the reach's onset (0: off)
    onset_noise: 32                      # once the hand has moved this many times the position noise (estimated online; 0: no gate)
    object_tau_s: 0.2                    # causal low-pass of the object positions
    axis_tau_s: 0.1                      # causal low-pass of the EE axis
    score_tau_s: 0                       # causal low-pass of the reported scores
    cue_path_m: 0.06                     # the score's proximity, heading and stopping-point cues low-passed over this much path (0: off)
    cue_rest_speed_m_per_s: 0.01         # that path counts at least this speed (cues follow a scene while the hand stands)
    kappa_axis_per_m: 25                 # EE axis concentration of an informative wrist
    kappa_axis_per_s: 0                  # the same EE axis evidence accrued with time
    wrist_kappa: 150                     # aimed wrist: axis density about the goal (0: off)
    aimed_prior: 0.5                     # share of axis_prior on a wrist aimed within a few degrees
    wrist_outlier: 0.3                   # share of an aimed wrist's readings that point anywhere
    wrist_obs_s: 1                       # one axis reading counts as dt/this observations
    rotation_beta_per_rad: 30            # an informative wrist turns toward the goal: concentration per radian turned (0: off)
    rotation_step_rad: 0.05              # the turn evidence every this much turn
    axis_angle: true                     # the EE axis cue is minus the angle to each object (else its cosine)
    axis_prior: 0.5                      # prior that the wrist points at the goal
    w_axis: 0                            # EE axis in the score, times P(informative)^3
    w_near: 2                            # proximity, -w ln(d + near_m)
    near_from_start: 0                   # share of the proximity at the first sample taken off (how much closer hand and object came; 0: off)
    approach_m: 0                        # each object's goal: the vertical segment from it up to this height above it (a hand comes over, then descends)
    above_prior: 0.1                     # prior that the hand comes over its goal at a height, then descends (a joystick's modes; 0: off)
    above_m: 0.3                         # the goal segments' height under that hypothesis
    infer_up: true                       # up from the objects' layout (the plane of 4+ objects, toward the hand); else +z
    near_m: 0.02                         # proximity softening
    w_stop: 3                            # where the hand would stop at its deceleration, -w ln(|o - stop| + near_m) (0: off)
    stop_max_m: 0.3                      # cap of the predicted stopping distance
    stop_tau_s: 0.2                      # causal low-pass of the stopping point and its weight
    stop_hold_m: 1                       # once the hand no longer decelerates, the stopping point's weight fades by e per this much path (0: over stop_tau_s)
    decel_tau_s: 0.1                     # causal low-pass of the deceleration
    stop_min_speed_m_per_s: 0.02         # no stopping point below this speed
    stop_min_decel_m_per_s2: 0.05        # nor below this deceleration
    stop_velocity_tau_s: 0.1             # causal low-pass of the velocity the stopping point reads (sensor noise differentiated)
    stop_coherent: true                  # the stopping point's weight times the steps' coherence (none in sensor noise)
    tcp_hypotheses: 3                    # points along the EE axis, 0 to tcp_max_m, that the hand may aim (a flange logged for the fingertips; 1: the recorded one)
    tcp_max_m: 0.2                       # the farthest of those points from the recorded one
    tcp_prior: 0.8                       # prior that the hand aims the recorded point
    tcp_turn_rad: 0.3                    # the wrist's coherent turn before those points' evidence counts fully (0: from the start)
    tcp_turn_floor: 0.5                  # share of those points' evidence that counts before the wrist has turned (1: all of it from the start)
    beta_hypotheses: 3                   # filters of rationality beta x beta_spread^(h - (H-1)/2) whose scores are averaged (1: beta alone)
    beta_spread: 4                       # factor between neighbouring hypotheses' beta
  fusion_lstm:
    weight: 0.5                          # exponent of the LSTM in fusion-lstm's product
    tau_s: 0.3                           # causal low-pass of the LSTM's log-probabilities
estimate:
  cap: 0.99                              # top goal probability cap
  hysteresis: 0.1                        # margin to switch goal
potential:
  kind: dual_phase                       # attractive potential toward the predicted goal (paraboloidal | conical | exponential | gaussian | dual_phase)
  k: 20                                  # paraboloidal (N/m) or conical (N) gain
  amplitude_j: 2                         # A of exponential, gaussian, dual_phase
  sigma_m: 0.15                          # width of exponential, gaussian, dual_phase
  threshold_m: 0.5                       # dual_phase switch distance
  goal_radius_m: 0.01                    # the force tapers to zero inside
agreement:
  enabled: true                          # pull scaled by how far the operator's own motion heads to the predicted goal
  min_cos: 0.75                          # cos of the angle at which the pull is zero
  tau_s: 0.1                             # velocity low-pass
  speed_m_per_s: 0                       # slower: pulled as without gating (0: always gated, a standing hand is not pulled)
blend_goals: true                        # pull toward every object weighted by its probability, not the predicted goal alone
field: potential                         # potential (straight to the goal) | harmonic (around the other objects, no local minima)
harmonic:
  workspace_min_m: [0, -0.7, 0]          # grid box, world frame (field: harmonic)
  workspace_max_m: [0.95, 0.7, 0.6]
  resolution_m: 0.02                     # per cell
  obstacle_padding_m: 0.02               # added around non-goal objects
  max_iterations: 3000                   # relaxation sweeps
repulsion:
  enabled: false                         # Khatib, from non-goal objects (off in thesis mode)
  eta: 0.002                             # gain
  rho0_m: 0.08                           # influence distance
  max_force_n: 4                         # cap
shaping:
  frame: mapping                         # mapping (R_dr^T F) | ee_then_fixed (thesis G' = R^-1 G, then ee_to_device)
  device_to_robot: [1, 0, 0, 0, 1, 0, 0, 0, 1] # THE device -> robot rotation (row-major); the clutch mapping uses it too
  ee_to_device: [1, 0, 0, 0, 1, 0, 0, 0, 1] # for frame: ee_then_fixed
  gain: 1                                # guidance gain
  max_gain: 3                            # the gain's ceiling
  max_force_n: 12                        # saturation (omega.7: 12 N)
  slew_rate_n_per_s: 1500                # force rate limit
  fault_ramp_time_s: 0.01                # a fault takes the force to zero in this time
  confidence_scaling: true               # force scaled by the goal's probability
robot:
  rate_hz: 125                           # robot command rate (UR CB3: 125, e-series: 500)
  objects_timeout_s: 1                   # no object list for longer: no objects, the force ramps to zero
  joints_timeout_s: 0.1                  # no joint state for longer: zero joint velocities
  twist_gain_per_s: 4                    # twist = gain (target - EE), for MoveIt Servo
  max_twist_speed_m_per_s: 0.25          # cap on the linear twist
  joint_gain_per_s: 8                    # joint-space P gain of the velocity controller
  max_joint_jump_rad: 0.6                # IK solutions farther than this from q are rejected
  singularity_slowdown_m3: 0.02          # manipulability below which the speed is scaled down
  singularity_min_scale: 0.2             # speed scale reached at manipulability 0
mapping:
  position_scale: 5                      # robot metres per handle metre
  map_orientation: true                  # false: the orientation stays at the clutch press's
  table_z_m: 0                           # table top height, world frame
  min_height_m: 0.02                     # lowest target above the table
  max_height_m: 0.9                      # highest target above the table
  shoulder_m: [0, 0, 0.089159]           # reach is measured from here (UR5 d1)
  max_reach_m: 0.8                       # farthest target from the shoulder (UR5 reach 0.85)
  min_reach_m: 0.15                      # nearest target to the shoulder axis
