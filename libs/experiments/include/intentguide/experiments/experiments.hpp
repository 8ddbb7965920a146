#pragma once
// The experiments and the demo as a library: the CLI (apps/) only parses options and calls these.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>
#include "intentguide/core/trial.hpp"
#include "intentguide/intent/model_file.hpp"
#include "intentguide/intent/predictor.hpp"
#include "intentguide/report/svg_plot.hpp"
#include "intentguide/runtime/settings.hpp"

namespace intentguide::runtime {
class SharedControl;
}

namespace intentguide::experiments {

struct DemoOptions {
  std::string out{"intentguide-demo"};
  std::uint64_t seed{9000};  ///< evaluation seeds: never used for the shipped models' training data
  int trials{8};             ///< per scene and operator
};

/// The demo: simulated suites, every method scored, figures and OUT/report.md.
int runDemo(const DemoOptions& options);

struct BenchOptions {
  bool json{false};          ///< print one JSON object
  int reps{200};             ///< timed repetitions per figure (medians)
  double loop_seconds{5.0};  ///< length of each device-loop run
};

/// `intentguide bench`: prints the figures (text or JSON); returns the exit code.
int runBench(const BenchOptions& options);

struct ExperimentOptions {
  std::string name, out, method{"auto"}, model, scene{"training"};
  std::uint64_t seed{1};
  int trials{20};
  double gain{1.0};
  std::string field{"potential"};
  bool force{false};
  bool progress{true};
  bool print{true};
  // completion-time, objects, moving: the intent methods' parameters (fusion's, fusion-lstm's)
  // and, completion-time, the shared control (guidance) as a session YAML states them (--config).
  runtime::IntentSettings intent{};
  std::optional<runtime::SharedControlConfig> control;
  // experiment windows only:
  std::vector<int> windows{20, 40, 60, 80, 100, 120};  ///< samples at 100 Hz
  int train_trials{32};                                ///< simulated training trials per scene and operator
  int epochs{12};                                      ///< maximum epochs per model
  bool reuse{false};                                   ///< reuse the models already in OUT
  // experiment generalization only:
  bool train_lstm{false};  ///< also train the LSTMs per fold on the training families (both objectives; `epochs`)
  /// The families held out, one fold each, in the harness's order (empty: every family). The
  /// others are still generated: each fold trains and selects on all but its held-out family.
  std::vector<std::string> hold_out;
  /// Leave out the shipped LSTM's rows (lstm, lstm+filter; their windowed inference is about
  /// three quarters of the run): for a quick comparison of the other methods.
  bool skip_shipped_lstm{false};
  /// guidance-families: trial files or directories to replay (one suite) instead of the families
  std::vector<std::string> recordings;
  double yield_s{0.3};  ///< guidance-families: s, how fast the yielding operator takes the force's deflection over
  int threads{0};       ///< generalization: threads scoring the trials (0: every hardware thread; results do not depend on it)
};

/// Completion time with and without guidance for expert and novice operators (thesis
/// Table 5.7): writes OUT/summary.json ({"completion_time_s": {"<operator>": {"guidance",
/// "no_guidance", "guidance_sd", "no_guidance_sd", "trials"}}}), summary.md and an SVG.
int runCompletionTime(const ExperimentOptions& options);

/// Prediction without guidance on held-out simulated suites, every method causal (thesis
/// §5.4): `objects` = 3, 4 (training) and 7 objects (thesis: 94.7 % with 7); `moving` = the
/// dynamic scene with moving objects and the operators' changes of mind (Fig. 5.3): TPR plus
/// how often and how fast the prediction follows a change of goal. Every model-free method,
/// the LSTM (method auto or lstm; `model` or the shipped one) and the Robot Trajectron-style
/// peer (method auto: the shipped model; method trajectron: `model` or the shipped one). Writes OUT/summary.json
/// ({"experiment", "suites": [{"scene", "operator", "trials", "results": [score_json.hpp's keys]}]}),
/// summary.md and SVG figures.
int runIntentSuites(const ExperimentOptions& options);

/// Thesis experiment 1 (Tables 5.2-5.5): prediction without guidance for window lengths
/// 20..120. Simulates training trials (training and random scenes, expert and novice, seeds from
/// seed + 1000) and held-out suites (the same scenes and operators, seeds from seed), then runs
/// the sweep (sweep.hpp) into OUT. Needs LibTorch.
int runWindowExperiment(const ExperimentOptions& options);

/// Leave-one-family-out over operator families (sim/families.hpp) and our UR5 simulator,
/// under randomised sensor conditions: per fold, fusion's parameters are selected on the other
/// families, then every method is scored on the held-out one (mixed and static 4-object
/// suites, `trials` each). Writes OUT/summary.json ({"folds": [{"held_out", "fusion_selected",
/// "suites": [{"suite", "trials", "results": [{"method", "tpr_pooled", "earliness_s",
/// "switches_per_trial", "switches_per_steady_trial", "goal_changes", "goal_changes_followed",
/// "follow_latency_median_s"}]}]}], "fusion_selected_on_all_families", ...}), summary.md and
/// generalization.svg.
int runGeneralization(const ExperimentOptions& options);

/// The hand's impedance on the handle, through which a guidance force deflects a planned
/// motion: m·ë + B·ė + K·e = F, B = 2ζ√(K·m) (sim/operator_model.hpp's arm).
struct ArmImpedance {
  double mass{1.0};           ///< kg, hand + handle
  double stiffness{350.0};    ///< N/m
  double damping_ratio{0.8};  ///< ζ
  double dt{0.001};           ///< s, the device period the force is stepped at
  /// s: the operator yields to the force, taking over the deflection at this rate (0: never)
  /// as if re-aiming the rest of the motion from where the hand was moved: what has been
  /// taken over fades in proportion to the distance left to the plan's last position.
  double yield_tau{0.0};
};

/// A trial replayed with guidance: its EE positions deflected by the force, and how much.
struct GuidedTrial {
  Trial trial;
  double mean_force_n{0.0};       ///< N, |F| averaged over the device periods
  double mean_deflection_m{0.0};  ///< m, the hand's distance from the plan averaged over the device periods
  double max_deflection_m{0.0};   ///< m, its largest
};

/// Replays `plan` (an operator's motion without guidance: any trial file) through `control`
/// at the device period: each sample's EE position becomes the plan's plus the deflection the
/// force has made so far (device frame = the trial's frame), and that is what the predictor
/// inside `control` reads. Orientation, objects, stamps and goals are the plan's. InputError
/// for a trial without samples or with more objects than the runtime holds;
/// std::invalid_argument for an arm without a positive mass, stiffness and period.
[[nodiscard]] GuidedTrial guideTrial(const Trial& plan, runtime::SharedControl& control, const ArmImpedance& arm = {});

/// Guidance on every operator family (static 4-object and mixed suites, `trials` each, the
/// harness's sensor conditions): each trial replayed with the shared control's force
/// (guideTrial), the predictor scored without and with it, for the shipped guidance and for
/// the estimator's goal pulled without the agreement gate, each with a stiff arm and with an
/// operator who yields (`yield_s`). Writes OUT/summary.json ({"suites": [{"suite", "trials",
/// "tpr_without", "steady_switches_without", "guided_stiff" | "guided_yielding" |
/// "goal_ungated_stiff" | "goal_ungated_yielding": {"tpr", "tpr_change": {"value", "ci95"},
/// "mean_force_n", "mean_deflection_m", "max_deflection_m", "steady_switches"}}],
/// "worst_tpr_change": {variant: value}}), summary.md and guidance_families.svg. With
/// `recordings`, one suite ("recordings") of those trial files instead of the families.
int runGuidedFamilies(const ExperimentOptions& options);

/// Simulates `trials` trials of `scene` with the `profile` operator from batch seed `seed`,
/// writes them into `dir` (refusing to replace trials there unless `force`) and returns them.
[[nodiscard]] std::vector<Trial> simulateSuite(const std::string& scene, const std::string& profile, int trials,
                                               std::uint64_t seed, const std::string& dir, bool force);

/// Every intent method: the LSTM first when `model` is given, fusion (the shipped method),
/// then bayes, javdani, hmm, closing, nearest, heading and angle, and the Robot Trajectron-style
/// baseline last when `trajectron` is given.
[[nodiscard]] std::vector<std::unique_ptr<intent::Predictor>> intentMethods(const intent::IntentModel* model, int max_objects,
                                                                            const intent::FusionConfig& fusion = {},
                                                                            const intent::TrajectronModel* trajectron = nullptr);

/// Probability of every object over time for one method, as the thesis's figures show it: the
/// trial resampled to 100 Hz as `how` says (evaluate's --resample), then replayed causally.
[[nodiscard]] report::Panel probabilityPanel(intent::Predictor& predictor, const Trial& trial, const std::string& title,
                                             Resample how = Resample::Linear);

}  // namespace intentguide::experiments
