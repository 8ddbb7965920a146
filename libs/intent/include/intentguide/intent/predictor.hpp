#pragma once
// One interface for every intent method (the LSTM and the baselines): fed one sample at a
// time at the model rate, causally, it returns a probability per object.
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

namespace intentguide::intent {

/// One synchronised sample at the model rate (100 Hz by default).
struct Sample {
  double t{0.0};                                                ///< s
  Eigen::Vector3d ee{Eigen::Vector3d::Zero()};                  ///< EE position, world (m)
  Eigen::Quaterniond rotation{Eigen::Quaterniond::Identity()};  ///< EE orientation (if has_rotation)
  bool has_rotation{false};
  const Eigen::Vector3d* objects{nullptr};  ///< `count` object centres, world (m)
  int count{0};
};

class Predictor {
 public:
  virtual ~Predictor() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  /// Starts a new trial with `num_objects` objects (allocation happens here, not in update).
  virtual void reset(int num_objects) = 0;
  /// Consumes one sample and writes `count` probabilities (sum 1) to `probs`. Returns false
  /// while the method has too little history (probs then uniform) or on invalid input.
  /// Real-time safe: no allocation, no exceptions, no locks.
  virtual bool update(const Sample& sample, double* probs) noexcept = 0;
};

/// Nearest object: p ∝ exp(−d_k / scale).
struct NearestConfig {
  double scale{0.05};  ///< m
};
/// Fastest relative closing speed r_k = (−ḋ_k)/d_k, low-pass filtered: p ∝ exp(r_k / scale).
struct ClosingConfig {
  double rate{100.0};  ///< Hz of the samples
  double tau{0.15};    ///< s, smoothing of r_k
  double scale{0.3};   ///< 1/s
};
/// MaxEnt goal inference (Dragan & Srinivasa 2013; Javdani et al. 2015) with path-length
/// cost and straight-line value V_g(x) = |g − x|: P(g | ξ_S→U) ∝ exp(β(−C(ξ) − V_g(U) + V_g(S))).
/// C(ξ) is common to all goals and cancels in the normalisation.
struct BayesConfig {
  double beta{25.0};  ///< rationality (1/m)
};
/// Javdani's goal inference as the open shared-control peers run it (ada_assistance_policy,
/// Javdani, Srinivasa & Bagnell 2015; the predictor of Gottardi et al.'s improved-apf): each
/// update the user's action u, applied for `lookahead`, moves the hand from x to x' = x +
/// u·lookahead, and every goal's log-belief gains weight·(V(x) − Q(x, u)), Q = c(x) + V(x'),
/// with the Huber cost-to-go of the distance d = |g − x| (quadratic within `delta`, linear
/// beyond): V(d) = L/(2δ)·d² + a·d for d ≤ δ, else far_scale·((L + a)·d − L·δ/2), and the
/// cost per action c = step_time·(L/δ·d + a) near, step_time·(L + a) far. The belief is then
/// normalised and its largest probability clipped to `cap` (the excess spread over the rest),
/// inside the recursion. Far from every goal this is MaxEnt on the progress (≈ far_scale·(L +
/// a)·lookahead·rate per metre, 9.6/m at 100 Hz); near one it also favours, per update, the
/// goal the hand rests by. The constants are the peers' (their `far_scale` 0.6 included);
/// their u is the joystick's command, here the hand's velocity from the poses, low-passed
/// over `velocity_tau`. Evidence accrues per update: run it at the model rate (100 Hz).
struct JavdaniConfig {
  double linear{1.5};        ///< L, 1/m, TRANSLATION_LINEAR_MULTIPLIER (nats per metre of cost-to-go)
  double delta{0.10};        ///< δ, m: quadratic within this distance of the goal
  double constant{0.1};      ///< a, 1/m, TRANSLATION_CONSTANT_ADD
  double far_scale{0.6};     ///< factor on the value's linear branch, as the peers ship it
  double step_time{0.01};    ///< s, the cost's ACTION_APPLY_TIME
  double lookahead{0.1};     ///< s, how long the user's action is applied to predict x'
  double weight{1.0};        ///< w_sc, weight of each update's V − Q
  double cap{0.99};          ///< largest probability of any goal
  double velocity_tau{0.1};  ///< s, low-pass of the hand's velocity (our stand-in for u)
};
/// HMM over the goal: stay with probability exp(−λ dt), else switch uniformly; observation
/// log-likelihood κ_v·cos(heading→k)·min(1, speed/v_ref) + κ_a·cos(EE axis→k) − d_k/σ_d.
struct HmmConfig {
  double rate{100.0};        ///< Hz
  double lambda{0.5};        ///< 1/s, switching rate
  double kappa_v{3.0};       ///< heading concentration
  double v_ref{0.05};        ///< m/s, speed at which the heading counts fully
  double kappa_a{1.0};       ///< EE-axis concentration (0 when there is no orientation)
  double sigma_d{0.5};       ///< m
  double heading_tau{0.08};  ///< s, velocity smoothing
};

/// Smallest angle between the EE axis (tool z) and the direction to each object:
/// p ∝ exp(−θ_k / scale); uniform (and false) without orientation.
struct AngleConfig {
  double scale{0.15};  ///< rad
};
/// Motion heading: angle θ_k between the low-pass velocity and the direction to each object,
/// p ∝ exp(−θ_k / scale); the last heading is held while slower than `min_speed`.
struct HeadingConfig {
  double tau{0.1};         ///< s, velocity smoothing
  double scale{0.15};      ///< rad
  double min_speed{0.01};  ///< m/s
};

/// The shipped method: a Bayes filter over the goal whose evidence does not depend on who
/// moves or how fast. Per object k it keeps a log-belief L_k:
///  - evidence comes in space, not time: each time the low-pass EE position has moved `step`
///    from the last anchor, L_k += β·(d_k(anchor) − d_k(now)) (MaxEnt's path-length cost,
///    Dragan & Srinivasa 2013, accumulated stroke by stroke; objects at their current
///    positions, so their own motion is no evidence; d_k to the object's approach segment,
///    `approach_m`); standing still, pauses, slow or fast
///    operators, 9 Hz or 200 Hz, give the same evidence for the same path, and sensor noise
///    below `step` gives none;
///  - changes of mind: before each update the belief leaks toward uniform with hazard
///    `hazard_per_m` per metre travelled plus `hazard_per_s` per second;
///  - the EE axis (tool z) is evidence only as far as this operator's wrist has shown to point
///    at the goal: the filter runs over (goal, wrist) pairs, wrist ∈ {uninformative,
///    informative, aimed}, prior `axis_prior` on the last two (`aimed_prior` of it on aimed);
///    each step of length s adds κs·cos θ_k − ln Σ_j exp(κs·cos θ_j) to the informative and aimed
///    states (the axis nearer the goal than the other objects), and with time each reading adds
///    to the aimed states the axis density of a wrist aimed at the goal within a few degrees
///    against that of one pointing anywhere (`wrist_kappa`), and each turn of the axis its
///    direction: toward the goal for an informative wrist, any way for the other
///    (`rotation_beta`: a wrist that turns toward an object at the onset of a reach and keeps
///    tracking it is so told from one that points near it by chance). A wrist that never turns, lags or
///    points elsewhere so loses its weight, one that turns part-way keeps the informative one,
///    and one aimed at an object gains the aimed one while the hand moves or hovers
///    (position-only input: no axis evidence);
///  - how the hand approaches: the filter also runs over (approach, goal) with approach ∈
///    {direct, from above} (`above_prior`): from above, the goals are vertical segments over
///    the objects, so a level stroke to a point over the goal (a joystick's x-y mode, then z)
///    is progress toward it; a reach straight at an object makes this hypothesis fade;
///  - the reported score adds cues that are not accumulated: the heading of the last step
///    (w_heading·cos θ_k, fading over `heading_fade` s once the hand stops), the way the path
///    bends (`w_curve`: a curving reach turns toward its goal), the EE axis as the
///    angle rule reads it (off by default), weighted by the posterior that the wrist is informative
///    (w_axis·P(informative)³·cos θ_k: a wrist that merely follows the motion is not trusted), proximity (−w_near·ln(d_k +
///    near_m); `near_from_start` takes off its value at the first sample), and proximity to where the decelerating hand
///    would stop (`w_stop`); these cues are low-passed over the hand's path (`cue_path`), not time.
/// Inputs are low-passed causally first: the EE position (`position_tau`), each object's
/// position (`object_tau`: perception noise and 1–3 cm flicker otherwise move the cues every
/// sample) and the EE axis (`axis_tau`: orientation noise); `score_tau` optionally smooths the
/// reported scores (steadier goal, later decisions; off by default).
/// With hazards, κ, weights and the low-passes 0 it is MaxEnt inference on the path. β, the
/// hazards and the weights are the values `intentguide experiment generalization` selects on
/// held-out operator families; `step`, `object_tau` and `axis_tau` were chosen on suites apart
/// from the report's (they cut goal switches on trials without a change of mind by a third at
/// the same TPR), the stopping point's parameters on the tuning suites (seeds 21/22).
struct FusionConfig {
  double position_tau{0.05};  ///< s, causal low-pass of the EE position
  double step{0.005};         ///< m, spatial evidence step
  /// m: with coherence_gain > 0, the step shrinks toward this length as the motion's coherence
  /// c (below) rises: step_now = min_step + (step − min_step)·(1 − clamp(c, 0, 1)). A clean
  /// sensor's reach is then read every millimetre or so from its first centimetre on, while a
  /// hand standing in sensor noise (steps back and forth: c ≤ 0) is read every `step`.
  /// 0 (the default): the step is `step`. 1 mm gained 0.5 points on the tuning suites (our UR5
  /// simulator's clean reaches +2.4 to +2.8) and 0.1 in the leave-one-family-out harness, with
  /// more goal switches (hesitant/mixed 2.1 → 3.1 per steady trial): not shipped.
  double min_step{0.0};
  /// s: the step is taken once a slower low-pass of the EE position (this time constant) has
  /// moved `step`, the evidence still from the position_tau one: sensor noise near the step
  /// size (a few mm at a low rate) then seldom fakes a step, with its leak and heading, while
  /// the hand stands. 0: the position_tau low-pass triggers too.
  double trigger_tau{0.2};
  /// Per-step gain g of the motion's coherence c ← c + g·(cos(last step, this step) − c):
  /// each step's progress evidence, leak and heading count w = f + (1 − f)·clamp(c, 0, 1)
  /// times (f = coherence_floor), so the steps a hand standing in sensor noise makes (back and
  /// forth: c ≤ 0) count little, a reach's (c → 1) fully. Noise then flips the goal far less
  /// (an evidence step is 5 mm; millimetres of jitter at a low rate make such steps).
  /// 0: off (every step counts fully).
  double coherence_gain{0.6};
  double coherence_floor{0.3};  ///< the least a step counts, with coherence_gain > 0
  double beta{160.0};           ///< 1/m, rationality on the progress toward each object
  double hazard_per_m{8.0};     ///< 1/m of path, change-of-mind rate
  double hazard_per_s{0.02};    ///< 1/s
  /// s: the path that hazard_per_m counts is that of a low-pass of the EE position with this
  /// time constant: a hand standing in sensor noise then travels (and forgets) little, a
  /// reach the same distance as before, a little later. 0: the position_tau low-pass.
  double hazard_tau{0.3};
  double w_heading{1.0};     ///< weight of cos(last step's heading → k)
  double heading_fade{0.5};  ///< s, the heading cue fades linearly to 0 this long after the last step
  /// Weight of the path's bend: t ← t + curve_gain·(h − h_prev − t) over consecutive steps'
  /// headings h (unit), and the score gains w_curve·w·fade·√clamp(c_t, 0, 1)·cos(t → k), w and
  /// fade the heading cue's, c_t the bend's coherence (low-passed, gain coherence_gain, cos
  /// between consecutive bends; 1 with coherence_gain 0). A curving reach bends toward its goal
  /// while it still heads between it and a nearer object it passes; the accumulated progress and
  /// proximity then favour that object until the hand decelerates. Its coherence keeps the bends
  /// of sensor noise and of hovering between two candidates (which flip side) from counting.
  /// Over seeds 1–8 of the leave-one-family-out harness (60 trials per suite): mean TPR 78.43 →
  /// 78.61 %, our UR5 simulator's static4 66.1 → 67.3 (its gap to the HMM −2.6 → −1.3), steady
  /// switches +0.08 at most; every robustness condition +0.06 to +0.26 (docs/results/log.md,
  /// session 32). 0: off (the scores without it, exactly).
  double w_curve{5.0};
  double curve_gain{0.8};  ///< per-step gain of the bend's low-pass (1: the last bend alone)
  /// m: at a reach's onset the progress of the step under way counts in the reported score at
  /// once, before its `step` is complete: each object gains w·β·(|a − o| − |x − o|), a the last
  /// step's end, x the low-passed EE position, w the last step's weight, times
  /// exp(−|x − start| / onset) and a gate that opens from onset_noise to 2·onset_noise times
  /// the position noise (the RMS length of the noise vector, estimated online from the samples'
  /// second differences, low-passed over 1 s). The first step waits for the trigger's low-pass
  /// to move 5 mm (a third of a second and 17 mm into a clean 2 s reach), while an HMM's
  /// per-sample evidence reads the reach at once. A hand that stands in millimetres of noise (a
  /// teleoperator's pause before the reach) gets none of it: from the first, noisy sample its
  /// step under way holds an offset that the highest β makes a nat or two among near-tied
  /// objects. Over seeds 1–8 of the leave-one-family-out harness: mean TPR 78.61 → 78.80 %, our
  /// UR5 simulator's static4 67.3 → 68.2 (its gap to the HMM −1.3 → −0.4), steady switches
  /// +0.12 at most (docs/results/log.md, session 33). 0: off (the scores without it, exactly).
  double onset{0.05};
  double onset_noise{32.0};  ///< the gate of `onset` opens from this many times the position noise (0: no gate)
  double object_tau{0.2};    ///< s, causal low-pass of each object's position (perception noise, flicker)
  double axis_tau{0.1};      ///< s, causal low-pass of the EE axis (orientation noise)
  double score_tau{0.0};     ///< s, causal low-pass of the reported log-scores (steadier, later)
  /// m of path: the cues of the reported score that are not accumulated (proximity, heading,
  /// stopping point, EE axis) are low-passed over the hand's path instead of time: each sample
  /// moves them toward their present value by u/(cue_path + u), u = the path the hazard_tau
  /// low-pass of the EE position made since the last sample + cue_rest_speed·dt. A reach at
  /// 0.3 m/s reads them within 0.2 s; a hand making 1–2 cm corrections over its goal (slow
  /// joystick teleoperation), or standing in sensor noise, sways them a fraction as much, so a
  /// near tie between accumulated evidence and proximity no longer flips the goal each sample.
  /// Over seeds 1–4 and 5–8 of the leave-one-family-out harness (60 trials per suite): mean TPR
  /// +0.07 / +0.22 points, goal switches per steady trial joystick 4.34 / 3.05 → 3.07 / 2.12,
  /// hesitant 2.62 / 2.36 → 1.96 / 1.82. 0: the cues as they are each sample.
  double cue_path{0.06};
  /// m/s: the path u counts at least this speed, so cues still follow objects that move (or a
  /// new scene) while the hand stands: a time constant of cue_path/cue_rest_speed (6 s).
  double cue_rest_speed{0.01};
  double kappa_axis{25.0};       ///< 1/m of path: concentration of an informative wrist's axis on the goal
  double kappa_axis_per_s{0.0};  ///< 1/s: the same evidence accrued with time (a wrist aimed while the hand hovers)
  /// Concentration κ_w of an aimed wrist's axis about the direction to the goal, as a density
  /// (von Mises–Fisher, ≈ κ_w/2π·exp(κ_w(cos θ − 1))) against a uniform one over the hemisphere
  /// the tool points into (1/2π), with a share `wrist_outlier` of readings that point anywhere:
  /// each reading adds ln((1 − ε)·κ_w·exp(κ_w(cos θ_k − 1)) + ε), times dt/wrist_obs, to the
  /// aimed states of goal k. A wrist that points within a few degrees of one object is so told
  /// from one that merely points nearer it than the others (the per-metre evidence above
  /// compares the objects only with each other), and it is evidence while the hand hovers.
  /// 0: off (two wrist hypotheses).
  double wrist_kappa{150.0};
  double aimed_prior{0.5};    ///< share of axis_prior on the aimed wrist hypothesis (with wrist_kappa > 0)
  double wrist_outlier{0.3};  ///< share of an aimed wrist's readings that point anywhere (a turn not yet made)
  double wrist_obs{1.0};      ///< s: one axis reading counts as dt/wrist_obs of an independent observation
  /// 1/rad: an informative wrist turns toward the goal. Each time the low-passed axis has
  /// turned `rotation_step` (rad), the turn's direction is evidence: ln p_k = rotation_beta·
  /// (∠(axis before, r_k) − ∠(axis now, r_k)) − ln I₀(rotation_beta·turn), r_k the direction
  /// from the hand to object k now, against a wrist that turns any way; rotation_beta is
  /// scaled by the coherence of consecutive turns as the steps are (coherence_gain,
  /// coherence_floor), so orientation noise, which turns the axis a few degrees every way,
  /// counts little. A wrist that never turns gives none, whatever it points at. 0: off.
  double rotation_beta{30.0};
  double rotation_step{0.05};  ///< rad of the low-passed axis's turn per piece of turn evidence
  bool axis_angle{true};       ///< the axis cue is −∠(axis, object k) in rad (sharper near the goal) instead of its cosine
  double axis_prior{0.5};      ///< prior probability that the wrist points at the goal
  /// Weight of the EE axis cue in the reported score, times P(informative wrist)³. 0 (the
  /// default): the axis is evidence through the wrist hypotheses only. The harness selects 0 on
  /// every fold and on all families; over seeds 1–4 (60 trials per suite) 5 cost 0.27 points on
  /// average and was below 0 on the oriented trials of 11 of 14 held-out suites; on the tuning
  /// suites' oriented trials it cost 3.3 points on lagging wrists and 1.6 on fixed ones and
  /// gained 0.1 on wrists that lead (`scripts/generalization_seeds.sh`).
  double w_axis{0.0};
  double w_near{2.0};  ///< weight of −ln(d_k + near_m)
  /// Share of the start's proximity taken off the proximity cue, which is
  /// −w_near·[ln(d_k + near_m) − near_from_start·ln(d⁰_k + near_m)], d⁰_k the distance (to the
  /// approach segment) of object k at the first sample after reset(): how much closer hand and
  /// object have come, as a ratio. Where a trial starts says nothing of its goal, yet the plain
  /// cue favours the object nearest the start until the path's evidence outweighs it; with 1
  /// every object ties at the start, and at the end the goal the hand came to leads its
  /// neighbours by less where they started farther. A trade, measured (docs/results/log.md,
  /// session 42): 1 gains in the leave-one-family-out harness (seeds 1–6 × 60: 78.76 → 79.17 %,
  /// 12 of 14 suites up, joystick/mixed steady switches 2.73 → 3.02), on Kinect-like hand
  /// joints (1 cm at 30 Hz, 6 objects: +1.4 to +4.0), shelves at three heights (+2.5) and the
  /// robustness suites' clean, rate, position-only and tool conditions (+0.2 to +0.6), but loses
  /// where the hand ends above the objects' recorded centres (−1.4 / −1.6 at 0.1 / 0.2 m), on
  /// slow noisy trackers' hesitant and joystick reaches (9.4 Hz, 3 mm: −2.8 / −0.7, joystick
  /// switches 2.7 → 3.4) and our UR5 simulator's clean trials (−0.7). The runtime resets the
  /// predictor on each new scene or task: a session that goes on from reach to reach without
  /// one measures from the first reach's start. 0 (the default): the plain cue.
  double near_from_start{0.0};
  /// m: each object's goal is the vertical segment from its centre up to approach_m above it
  /// (+z of the world frame up: a table-mounted arm), for operators who bring the hand over an
  /// object at a height and then descend: progress, heading, proximity and the stopping point
  /// are measured to the segment's point nearest the hand. Measured to the centre, a level
  /// stroke to a point 21 cm above the goal makes more progress toward a farther object ahead
  /// than toward the one below. 0 (the default; the console sets its pointer plane's height):
  /// the centre — 0.1 cost 1.7 points in the leave-one-family-out harness, whose operators
  /// reach for the objects directly.
  double approach_m{0.0};
  /// Prior probability that this operator brings the hand over the goal at a height first and
  /// then descends (a joystick's x-y mode, then z; a pointer in a plane): the filter also runs
  /// over that hypothesis, whose goals are the vertical segments up to `above_m` above each
  /// object (as approach_m), and infers it from the path's progress as it infers the wrist;
  /// proximity, heading and the stopping point are each hypothesis's cue weighted by its
  /// posterior. A reach straight at an object makes more progress toward its centre than
  /// toward the point level with the hand above it, so the hypothesis fades there. 0.1 took
  /// the held-out joystick family from 61.9 / 57.7 to 68.5 / 66.9 % (seed 1; +4.0 / +8.9 over
  /// seeds 1–4) for −0.2 points on the other families' suites; 0: off (one hypothesis).
  double above_prior{0.1};
  double above_m{0.3};  ///< m, the segments' height under the from-above hypothesis (at least approach_m)
  /// Which way is up for the approach segments (approach_m, the from-above hypothesis): +z of
  /// the frame the poses come in, unless the objects' layout says otherwise. With this on, at
  /// the first sample of a trial, 4 or more objects whose centres lie within 2 cm (RMS) of one
  /// plane spread over at least 3 cm (RMS) both ways, with the hand 10 cm or more off that
  /// plane, make it the table: up is its normal toward the hand, unless that normal is within
  /// 45° of +z (then +z, so a table-up frame keeps it). A camera's axes (y down, z forward, or
  /// looking straight down) so get the table's up. 3 objects, objects at several heights, a
  /// hand near their plane: +z. false: always +z. Position-only 4-object trials of every family
  /// seen in a camera's axes (x right, y down, z forward; seed 19 × 60, 50 Hz, 1 mm): joystick
  /// 59.1 → 63.8 % (66.6 in the table's axes), the others within ±1.0; in the table's axes
  /// (the leave-one-family-out harness, seeds 1–4 × 60) every suite within ±0.1.
  bool infer_up{true};
  double near_m{0.02};  ///< m
  /// Weight of −ln(|o_k − e| + near_m) in the reported score, e the point where the hand would
  /// stop: a reach decelerates into its goal (minimum jerk: a bell-shaped speed), so while the
  /// speed v falls at a rate a (m/s²), e = x + v̂·min(v²/2a, |x − x₀|, stop_max), x the
  /// low-passed position, x₀ where the hand last moved slower than stop_min_speed (the stroke's
  /// start), v the position_tau low-pass of x's derivative, a the decel_tau low-pass of −d|v|/dt.
  /// From 70 % of a minimum-jerk stroke's duration on, v²/2a is within 1 % of the stroke's
  /// length of the distance left; just after the peak speed it points far beyond (a → 0), hence
  /// the cap |x − x₀|: a bell-shaped stroke has no more left after its peak than behind it. It
  /// tells apart objects along the same line, which the progress evidence cannot until the hand
  /// has stopped. e and the term's weight (toward w_stop while decelerating) are low-passed over
  /// stop_tau; after that the weight is held (stop_hold). 0: off.
  double w_stop{3.0};
  double stop_max{0.3};  ///< m, cap of the predicted stopping distance
  double stop_tau{0.2};  ///< s, causal low-pass of the stopping point and of its weight while decelerating
  /// m: once the hand no longer decelerates, the stopping point keeps its weight, which fades
  /// by e per stop_hold of the hand's path (the hazard_tau low-pass's: sensor noise at rest
  /// travels little): the hand has arrived where it decelerated toward, and that stays
  /// evidence while it rests there, until it moves on or decelerates toward another point. A
  /// distractor beyond the goal on the reach's line, or a wrist that keeps turning past the
  /// goal, otherwise takes the belief once the hand rests. Leave-one-family-out harness (seeds
  /// 1–8 × 60): 1 m 77.46 → 77.91 %, joystick/mixed 62.0 → 64.2 % with steady switches
  /// 3.06 → 2.82, our UR5 simulator +1.1 / +0.5, hesitant/static4 −0.8 (a hover decelerates
  /// toward the wrong candidate too); 0.4 m and 100 m (held until the next deceleration) within
  /// 0.1 of it on seeds 1–4. 0: the weight fades over stop_tau (before).
  double stop_hold{1.0};
  double decel_tau{0.1};        ///< s, causal low-pass of the speed's rate of change
  double stop_min_speed{0.02};  ///< m/s: slower, no stopping point
  double stop_min_decel{0.05};  ///< m/s²: decelerating less, no stopping point
  /// s: causal low-pass of the velocity the stopping point reads (its speed, deceleration and
  /// direction), slower than position_tau: differentiated, 1–3 mm of sensor noise at 10–30 Hz
  /// reads as decelerations that move the stopping point every sample.
  double stop_velocity_tau{0.1};
  /// The stopping point's weight is w_stop·clamp(c, 0, 1), c the steps' coherence (with
  /// coherence_gain > 0), as the progress evidence is weighted: a hand standing or creeping in
  /// sensor noise has no stopping point. On a 9.4 Hz tracker with 3 mm of noise (slow
  /// teleoperation, 4 objects) this and stop_velocity_tau took goal switches per trial from 3.87
  /// to 2.83 at the same TPR.
  bool stop_coherent{true};
  /// Where on the tool the hand aims, when a file records another point of it (the flange,
  /// `tool0`, not the fingertips): with orientation present, one filter per point 0, …,
  /// tcp_max_m along the EE axis (tool +z) from the recorded one, and the scores their mixture
  /// by each point's evidence ln p(poses | point): MaxEnt's path cost (β per metre of each
  /// step, beside its progress) makes a point that the wrist's turns swing explain the poses
  /// worse than the one the hand carries straight. Until the wrist has turned `tcp_turn_rad`
  /// (coherent turns; orientation noise does not count), the mixture leans toward the recorded
  /// point in proportion, down to `tcp_turn_floor`: a wrist that never turns moves every point
  /// alike, so only the progress tells them apart (where each point's reach ends). With the
  /// fingertips 0.2 m ahead of the recorded point (`scripts/robustness.py`, static 4-object
  /// trials of six families, seeds 19 and 23 × 60): 76.8 → 80.1 %, 0.1 m 81.1 → 82.0, the
  /// fingertips' own files 83.5 → 83.5; the leave-one-family-out harness (seeds 1–4 × 60)
  /// 77.69 → 77.74. 1: the recorded point only.
  int tcp_hypotheses{3};
  double tcp_max_m{0.2};     ///< m, the farthest point from the recorded one
  double tcp_prior{0.8};     ///< prior probability of the recorded point (the others share the rest)
  double tcp_turn_rad{0.3};  ///< rad of coherent wrist turn before the mixture trusts the points' evidence fully
  /// Share of the points' evidence that counts before the wrist has turned (0: the recorded
  /// point alone until it turns; 1: all of it from the start). Robustness suites (seeds 19 / 23
  /// × 60, six families, fingertips 0.2 m ahead of the recorded point) 0 → 0.5: 80.35 → 80.85 %
  /// (every family up, the joystick's never-turning tool 60.9 → 62.0; steady switches down),
  /// 0.1 m 82.39 → 82.53, the fingertips' own files 83.96 → 84.00; harness (seeds 1–8 × 60,
  /// where every file records the fingertips) 78.80 → 78.78, each suite within ±0.1. 1: 81.11 on
  /// the 0.2 m files but the harness (seeds 1–4) 79.11 → 78.98 and joystick/mixed's steady
  /// switches 2.92 → 3.27 (late in a long trial the points' evidence swings by a few nats).
  double tcp_turn_floor{0.5};
  /// How rational the operator is, not known in advance: the score is the mean of
  /// `beta_hypotheses` filters (an equal, fixed prior over β), filter h with
  /// β_h = beta·beta_spread^(h − (H − 1)/2) (3, 4: 40, 160, 640 per metre). A high β reads a
  /// straight reach sharply; a low one leans on the cues and forgives a detour, a hesitation or
  /// a noisy hand; their mean is sharp where they agree. β's posterior is not inferred: the
  /// steps of one reach are far from independent, so each step's likelihood under MaxEnt
  /// overstates what it tells about β, and the posterior settles on the highest β at once
  /// (inferred, tempered by 0.1, β 80–320: 77.67 % in the harness against 78.04 for β alone).
  /// Leave-one-family-out harness (`scripts/generalization_seeds.sh`, 60 trials per suite): seeds
  /// 1–4 78.04 → 78.71 %, seeds 5–8 77.76 → 78.16, no suite below −0.9 (our UR5 simulator);
  /// spread 2 / 3 / 6: 78.16 / 78.55 / 78.81 on seeds 1–4, 6 with more goal switches (hesitant
  /// 1.80 → 2.23 per steady trial); 5 filters, spread 2 (40 … 640): 78.67. It costs H times one
  /// filter's time (with tcp_hypotheses: H per point). 1: beta alone.
  int beta_hypotheses{3};
  double beta_spread{4.0};  ///< factor between neighbouring hypotheses' β
};

/// A temporal filter on top of any scorer (an HMM whose observation likelihood is the
/// scorer's probability): b_k ← (stay·b_k + (1 − stay)/N)·p_k^(dt/obs_tau), stay = exp(−λ dt).
struct GoalFilterConfig {
  double switch_rate{0.5};  ///< λ, 1/s
  double obs_tau{0.2};      ///< s: one scorer output counts as dt/obs_tau of an observation
};

[[nodiscard]] std::unique_ptr<Predictor> makeNearest(const NearestConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeClosing(const ClosingConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeBayes(const BayesConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeJavdani(const JavdaniConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeHmm(const HmmConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeAngle(const AngleConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeHeading(const HeadingConfig& c = {});
[[nodiscard]] std::unique_ptr<Predictor> makeFusion(const FusionConfig& c = {});
/// `inner` filtered; named "<inner>+filter". Sized for up to `max_objects`.
[[nodiscard]] std::unique_ptr<Predictor> makeGoalFilter(std::unique_ptr<Predictor> inner, const GoalFilterConfig& c = {},
                                                        int max_objects = 16);
/// A product of experts: P(k) ∝ P_a(k) · P̃_b(k)^weight_b (b's output ignored until it is
/// ready); named "<a>×<b>". P̃_b is P_b, or with `tau_b` > 0 (s) P_b's log-probabilities
/// low-passed causally, so that a flickering expert sways the product less. Sized for up to
/// `max_objects`.
[[nodiscard]] std::unique_ptr<Predictor> makeProduct(std::unique_ptr<Predictor> a, std::unique_ptr<Predictor> b,
                                                     double weight_b = 1.0, int max_objects = 16, double tau_b = 0.0);

/// Turns scores into the reported estimate: top probability capped at `cap` (the rest
/// rescaled), and a predicted goal that only changes when another object beats the current
/// one by `hysteresis`. Counts switches.
struct GoalEstimateConfig {
  double cap{0.99};
  double hysteresis{0.0};
};
/// What the runtime runs (SharedControlConfig::estimate) and so what `evaluate` scores by default.
inline constexpr GoalEstimateConfig kRuntimeGoalEstimate{0.99, 0.1};
class GoalEstimator {
 public:
  explicit GoalEstimator(const GoalEstimateConfig& c = {}) : config_(c) {}
  void reset() noexcept {
    goal_ = -1;
    switches_ = 0;
  }
  /// Caps `probs` in place (count values) and returns the predicted goal.
  /// Real-time safe: no allocation, no exceptions, no locks.
  int update(double* probs, int count) noexcept;
  [[nodiscard]] int goal() const noexcept { return goal_; }
  [[nodiscard]] int switches() const noexcept { return switches_; }

 private:
  GoalEstimateConfig config_;
  int goal_{-1};
  int switches_{0};
};

}  // namespace intentguide::intent
