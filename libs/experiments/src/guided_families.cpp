// experiment guidance-families: whether guidance fools the predictor on the operator families
// (sim/families.hpp), not only on our UR5 simulator's operators (completion-time).
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "intentguide/core/error.hpp"
#include "intentguide/core/parallel.hpp"
#include "intentguide/core/progress.hpp"
#include "intentguide/core/statistics.hpp"
#include "intentguide/experiments/experiments.hpp"
#include "intentguide/experiments/score_json.hpp"
#include "intentguide/experiments/trial_inputs.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/report/svg_plot.hpp"
#include "intentguide/runtime/shared_control.hpp"
#include "intentguide/sim/families.hpp"
#include "intentguide/sim/operator_model.hpp"

namespace intentguide::experiments {
namespace fs = std::filesystem;

GuidedTrial guideTrial(const Trial& plan, runtime::SharedControl& control, const ArmImpedance& arm) {
  if (plan.t.empty() || plan.num_objects < 1 || plan.num_objects > runtime::kMaxObjects)
    throw InputError(plan.source, 0, "objects",
                     fmt::format("guided replay needs 1 to {} objects and a sample", runtime::kMaxObjects), "trial");
  if (!(arm.mass > 0.0 && arm.stiffness > 0.0 && arm.dt > 0.0 && arm.damping_ratio >= 0.0 && arm.yield_tau >= 0.0))
    throw std::invalid_argument("guideTrial: the arm needs a positive mass, stiffness and period");
  GuidedTrial out{plan, 0.0, 0.0, 0.0};
  const int n = plan.num_objects;
  control.reset(n);
  std::array<Eigen::Vector3d, runtime::kMaxObjects> objects{};
  Eigen::Vector3d e = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero(), q = Eigen::Vector3d::Zero();
  const Eigen::Vector3d end = plan.ee_position.back();
  double remaining = -1.0;
  const double damping = 2.0 * arm.damping_ratio * std::sqrt(arm.stiffness * arm.mass);
  const double t0 = plan.t.front(), t1 = plan.t.back();
  std::size_t row = 0;
  double force_sum = 0.0, deflection_sum = 0.0;
  long ticks = 0;
  for (long i = 0;; ++i) {
    const double t = t0 + static_cast<double>(i) * arm.dt;
    if (t > t1 + 1e-9) break;
    for (; row < plan.t.size() && plan.t[row] <= t + 1e-12; ++row) {
      // The part of the deflection the operator has taken over fades as the plan nears its end.
      const double d = (end - plan.ee_position[row]).norm();
      if (remaining > 0.0) q *= std::min(1.0, d / remaining);
      remaining = std::max(d, 1e-6);
      out.trial.ee_position[row] = plan.ee_position[row] + q + e;
      control.setEePose(plan.t[row], out.trial.ee_position[row],
                        plan.has_orientation ? plan.ee_orientation[row] : Eigen::Quaterniond::Identity());
      for (int k = 0; k < n; ++k) objects[static_cast<std::size_t>(k)] = plan.object(row, k);
    }
    const Eigen::Vector3d force = control.step(t, arm.dt, objects.data(), n, true).force;
    v += arm.dt * (force - damping * v - arm.stiffness * e) / arm.mass;  // semi-implicit Euler
    e += arm.dt * v;
    if (arm.yield_tau > 0.0) {  // the operator takes over where the force moved the hand
      const Eigen::Vector3d taken = e * (arm.dt / arm.yield_tau);
      q += taken;
      e -= taken;
    }
    force_sum += force.norm();
    deflection_sum += (q + e).norm();
    out.max_deflection_m = std::max(out.max_deflection_m, (q + e).norm());
    ++ticks;
  }
  out.mean_force_n = force_sum / static_cast<double>(std::max(1L, ticks));
  out.mean_deflection_m = deflection_sum / static_cast<double>(std::max(1L, ticks));
  return out;
}

namespace {

struct Variant {
  std::string name, label;
  bool gated;     ///< the agreement gate and the blend over goals as configured; false: the estimator's goal, ungated
  bool yielding;  ///< the operator takes the deflection over (ArmImpedance::yield_tau)
};

}  // namespace

int runGuidedFamilies(const ExperimentOptions& o) {
  const fs::path out(o.out);
  if (fs::exists(out / "summary.json") && !o.force)
    throw InputError(o.out, 0, "--out", "already holds an experiment summary; refusing to overwrite (use --force)", "option");
  const std::string method = o.method == "auto" ? "fusion" : o.method;
  if (intent::methodNeedsModel(method) || intent::methodNeedsTrajectron(method))
    throw InputError("", 0, "--method", fmt::format("'{}' needs a model; guidance-families runs the model-free methods", method),
                     "option");
  // Your recordings (one suite), read before anything is written; else every family's two suites.
  const std::vector<Trial> recordings =
      o.recordings.empty() ? std::vector<Trial>{} : loadTrialInputs(o.recordings, "--recordings");
  for (const auto& t : recordings)  // the replay's force and impedance act in metres
    if (const double d = medianNearestObjectDistance(t); d > kMaxPlausibleReach)
      throw InputError(t.source, 0, "--recordings",
                       fmt::format("the EE is a median {:.4g} from its nearest object: positions in millimetres or "
                                   "centimetres? The replay's arm acts in metres; convert the file first",
                                   d),
                       "option");
  fs::create_directories(out);
  const int threads = o.threads > 0 ? o.threads : hardwareThreads();
  intent::MethodOptions mo;
  mo.max_objects = runtime::kMaxObjects;
  mo.fusion = o.intent.fusion;
  mo.fusion_lstm = o.intent.fusion_lstm;
  runtime::SharedControlConfig base = o.control ? *o.control : runtime::SharedControlConfig{};
  base.shaping.device_to_robot = Eigen::Matrix3d::Identity();  // the handle moves in the trial's frame
  base.shaping.gain = o.gain;
  base.tcp = Eigen::Vector3d::Zero();  // the families record the point the hand aims
  const sim::OperatorProfile profile = sim::operatorProfile("expert");
  ArmImpedance arm;
  arm.mass = profile.arm_mass;
  arm.stiffness = profile.arm_stiffness;
  arm.damping_ratio = profile.arm_damping_ratio;
  const std::vector<Variant> variants{{"guided_stiff", "shipped, stiff", true, false},
                                      {"guided_yielding", "shipped, yielding", true, true},
                                      {"goal_ungated_stiff", "ungated, stiff", false, false},
                                      {"goal_ungated_yielding", "ungated, yielding", false, true}};

  nlohmann::ordered_json summary{
      {"experiment", "guidance-families"},
      {"trials_from", o.recordings.empty() ? nlohmann::ordered_json("families") : nlohmann::ordered_json(o.recordings)},
      {"seed", o.seed},
      {"trials_per_suite", o.trials},
      {"method", method},
      {"gain", o.gain},
      {"arm",
       {{"mass_kg", arm.mass},
        {"stiffness_n_per_m", arm.stiffness},
        {"damping_ratio", arm.damping_ratio},
        {"yield_s", o.yield_s}}},
      {"suites", nlohmann::ordered_json::array()}};
  std::string md = fmt::format(
      "# Guidance on the operator families\n\n{}, `{}` predicting and driving the guidance (gain {:g}). Each {} is the "
      "operator's plan, replayed "
      "through the shared control at 1 kHz: the force deflects the hand through the arm's impedance (m·ë + B·ė + K·e = F, m "
      "{:g} kg, K {:g} N/m, ζ {:g}: our UR5 simulator's expert), and the deflected poses are what the predictor reads, online "
      "and in the score. *Stiff arm*: the operator holds the plan (the deflection springs back once the force stops). "
      "*Yielding*: the operator takes the deflection over with a time constant of {:g} s, as if re-aiming the rest of the "
      "motion from where the force moved the hand (what is taken over fades with the distance left to the plan's end), so a "
      "force toward a wrong guess moves the hand toward it and the predictor reads that as evidence. *shipped*: the "
      "configured guidance (blend over goals, agreement gate); *ungated*: the estimator's goal pulled alone, no "
      "agreement gate (`blend_goals: false`, `agreement.gating: false`). Pooled TPR [%] from the first full window, scored "
      "offline with the runtime's goal estimator on the same trials without and with the force; in brackets with − without "
      "[points] and its 95 % interval from a paired bootstrap over the trials (2000 draws).\n\n"
      "| suite | without |",
      o.recordings.empty() ? fmt::format("Seed {}, {} trials per suite", o.seed, o.trials)
                           : fmt::format("{} recorded trials ({})", recordings.size(), fmt::join(o.recordings, ", ")),
      method, o.gain,
      o.recordings.empty() ? "generated trial (the leave-one-family-out harness's sensor conditions)" : "recorded trial",
      arm.mass, arm.stiffness, arm.damping_ratio, o.yield_s);
  for (const auto& v : variants) md += fmt::format(" {} |", v.label);
  md +=
      " mean force [N], shipped | deflection mean / max [mm], shipped, yielding | steady switches, without / shipped "
      "yielding |\n|---|---|";
  for (std::size_t v = 0; v < variants.size(); ++v) md += "---|";
  md += "---|---|---|\n";

  ProgressBar bar("guidance-families", o.recordings.empty() ? sim::allFamilies().size() * 2 : 1, "suites", o.progress);
  report::Panel panel(
      o.recordings.empty() ? fmt::format("TPR with − without guidance (seed {}, {} trials per suite)", o.seed, o.trials)
                           : fmt::format("TPR with − without guidance ({} recorded trials)", recordings.size()),
      o.recordings.empty() ? "suite (static4, mixed per family)" : "suite", "pooled TPR change [points], 95 % interval");
  std::vector<double> worst(variants.size(), 1e9);
  std::vector<std::string> labels;
  double lowest = 0.0, highest = 0.0;  // points, the intervals' range (the figure's limits)
  int index = 0;
  std::uint64_t seed = o.seed * 7919 + 3;
  const auto runSuite = [&](const std::string& suite, const std::vector<Trial>& trials) {
    const auto n = trials.size();
    // Per trial, [0]: without guidance, [1 + v]: variant v.
    std::vector<std::vector<intent::TrialScore>> scores(variants.size() + 1, std::vector<intent::TrialScore>(n));
    std::vector<std::vector<GuidedTrial>> guided(variants.size(), std::vector<GuidedTrial>(n));
    parallelFor(static_cast<int>(n), threads, [&](int i) {
      const auto k = static_cast<std::size_t>(i);
      auto scorer = intent::makeMethod(method, mo);
      const auto record = [&](std::vector<intent::TrialScore>& into, const Trial& t) {
        into[k] = intent::evaluateTrial(*scorer, resampleTrial(t, 100.0));
      };
      record(scores[0], trials[k]);
      for (std::size_t v = 0; v < variants.size(); ++v) {
        runtime::SharedControlConfig c = base;
        if (!variants[v].gated) {
          c.agreement_gating = false;
          c.blend_goals = false;
        }
        // A tracker slower than the runtime's timeout would fault the force between samples.
        const double period =
            (trials[k].t.back() - trials[k].t.front()) / static_cast<double>(std::max<std::size_t>(1, trials[k].t.size() - 1));
        c.ee_timeout = std::max(c.ee_timeout, 3.0 * period);
        ArmImpedance a = arm;
        a.yield_tau = variants[v].yielding ? o.yield_s : 0.0;
        runtime::SharedControl control(intent::makeMethod(method, mo), c, runtime::kMaxObjects);
        GuidedTrial g = guideTrial(trials[k], control, a);
        record(scores[1 + v], g.trial);
        g.trial = Trial{};  // only its force and deflection figures are kept
        guided[v][k] = std::move(g);
      }
    });
    const intent::MethodScore none = intent::poolScores(method, scores[0]);
    nlohmann::ordered_json js{
        {"suite", suite}, {"trials", n}, {"tpr_without", none.tpr_pooled}, {"steady_switches_without", steadySwitches(none)}};
    md += fmt::format("| {} | {:.1f} |", suite, 100 * js["tpr_without"].get<double>());
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const intent::MethodScore g = intent::poolScores(method, scores[1 + v]);
      const Interval d = intent::pairedBootstrap(g, none, 2000, o.seed);
      double force = 0, deflection = 0, max_deflection = 0;
      for (const auto& t : guided[v]) {
        force += t.mean_force_n / static_cast<double>(n);
        deflection += t.mean_deflection_m / static_cast<double>(n);
        max_deflection = std::max(max_deflection, t.max_deflection_m);
      }
      js[variants[v].name] = {{"tpr", g.tpr_pooled},
                              {"tpr_change", {{"value", d.value}, {"ci95", {d.lo, d.hi}}}},
                              {"mean_force_n", force},
                              {"mean_deflection_m", deflection},
                              {"max_deflection_m", max_deflection},
                              {"steady_switches", steadySwitches(g)}};
      md += fmt::format(" {:.1f} ({:+.1f} [{:+.1f}, {:+.1f}]) |", 100 * js[variants[v].name]["tpr"].get<double>(), 100 * d.value,
                        100 * d.lo, 100 * d.hi);
      worst[v] = std::min(worst[v], d.value);
      lowest = std::min(lowest, 100 * d.lo);
      highest = std::max(highest, 100 * d.hi);
      const double x = index + (static_cast<double>(v) - 1.5) * 0.2;
      panel.rect(x - 0.08, std::min(0.0, 100 * d.value), x + 0.08, std::max(0.0, 100 * d.value),
                 report::paletteColor(static_cast<int>(v)), index == 0 ? variants[v].label : std::string());
      report::Series ci;
      ci.x = {x, x};
      ci.y = {100 * d.lo, 100 * d.hi};
      ci.color = "#333333";
      ci.width = 1.0;
      panel.add(std::move(ci));
    }
    const auto& shipped = js[variants[1].name];
    md += fmt::format(" {:.2f} | {:.1f} / {:.1f} | {:.2f} / {:.2f} |\n", shipped["mean_force_n"].get<double>(),
                      1e3 * shipped["mean_deflection_m"].get<double>(), 1e3 * shipped["max_deflection_m"].get<double>(),
                      js["steady_switches_without"].get<double>(), shipped["steady_switches"].get<double>());
    labels.push_back(suite);
    summary["suites"].push_back(std::move(js));
    ++index;
    bar.tick();
  };
  if (!o.recordings.empty()) {
    runSuite("recordings", recordings);
  } else {
    for (const sim::Family family : sim::allFamilies())
      for (const bool static4 : {true, false}) {
        sim::FamilyTrialOptions fo;
        fo.family = family;
        if (static4) {
          fo.min_objects = fo.max_objects = 4;
          fo.change_of_mind_probability = 0.0;
          fo.moving_probability = 0.0;
        }
        runSuite(fmt::format("{}/{}", sim::toString(family), static4 ? "static4" : "mixed"),
                 sim::generateFamilySuite(fo, o.trials, seed++));
      }
  }
  bar.finish();
  md += "\nWorst change over the suites [points]:";
  for (std::size_t v = 0; v < variants.size(); ++v) {
    summary["worst_tpr_change"][variants[v].name] = worst[v];
    md += fmt::format(" {} {:+.1f}{}", variants[v].label, 100 * worst[v], v + 1 < variants.size() ? ";" : ".");
  }
  md +=
      " Each suite's trials are the same in every column; only the force differs.\n\n![TPR change per "
      "suite](guidance_families.svg)\n";
  // Suite names along the bottom, room above the bars for the legend.
  const double y0 = lowest - 0.15 * (highest - lowest + 1.0), y1 = highest + 0.35 * (highest - lowest + 1.0);
  for (std::size_t i = 0; i < labels.size(); ++i)
    panel.text(static_cast<double>(i) - 0.45, y0 + 0.04 * (y1 - y0) * (i % 2 == 0 ? 1.0 : 2.2), labels[i]);
  panel.setLimits(-0.6, static_cast<double>(labels.size()) - 0.4, y0, y1);
  report::Figure fig(1, 1300, 460);
  fig.add(std::move(panel));
  fig.save((out / "guidance_families.svg").string());
  std::ofstream(out / "summary.json") << summary.dump(2) << "\n";
  std::ofstream(out / "summary.md") << md;
  if (o.print) fmt::print("{}", md);
  return 0;
}

}  // namespace intentguide::experiments
