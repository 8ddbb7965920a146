// End-to-end tests of the command line: exit codes, messages, files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <vector>

#include "intentguide/core/trial.hpp"

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

namespace {

struct CliRun {
  int code;
  std::string output;  // stdout + stderr
};

// `env`: VAR=value assignments put before the command.
CliRun run(const std::string& args, const std::string& env = "") {
  const std::string cmd = (env.empty() ? "" : env + " ") + std::string(INTENTGUIDE_CLI) + " " + args + " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (pipe && fgets(buf.data(), buf.size(), pipe)) out += buf.data();
  const int status = pipe ? pclose(pipe) : -1;
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The model file keeps the validation loss to 6 decimals.
[[maybe_unused]] std::string fmt_val(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("intentguide_cli_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

}  // namespace

TEST_F(Cli, UnknownOptionAndUnknownSceneFail) {
  const CliRun a = run("simulate --scene training --out " + (dir_ / "x").string() + " --bogus 3");
  EXPECT_NE(a.code, 0);
  EXPECT_THAT(a.output, HasSubstr("--bogus"));
  const CliRun b = run("simulate --scene kitchen --out " + (dir_ / "x").string());
  EXPECT_NE(b.code, 0);
  EXPECT_THAT(b.output, HasSubstr("kitchen"));
  EXPECT_FALSE(fs::exists(dir_ / "x")) << "nothing written on a bad command line";
  EXPECT_NE(run("frobnicate").code, 0);
}

TEST_F(Cli, SimulateIsByteIdenticalForTheSameSeedAndRefusesToOverwrite) {
  const std::string a = (dir_ / "a").string();
  const std::string b = (dir_ / "b").string();
  const CliRun r1 = run("simulate --scene random --objects 5 --operator novice --trials 3 --seed 42 --out " + a);
  ASSERT_EQ(r1.code, 0) << r1.output;
  ASSERT_EQ(run("simulate --scene random --objects 5 --operator novice --trials 3 --seed 42 --threads 2 --out " + b).code, 0);
  for (const char* f : {"trial_000.csv", "trial_001.csv", "trial_002.csv", "manifest.jsonl"}) {
    ASSERT_TRUE(fs::exists(fs::path(a) / f)) << f;
    EXPECT_EQ(slurp(fs::path(a) / f), slurp(fs::path(b) / f)) << f;
  }
  const std::string before = slurp(fs::path(a) / "trial_000.csv");
  const CliRun again = run("simulate --trials 2 --seed 7 --out " + a);
  EXPECT_NE(again.code, 0);
  EXPECT_THAT(again.output, AllOf(HasSubstr(a), HasSubstr("--force")));
  EXPECT_EQ(slurp(fs::path(a) / "trial_000.csv"), before) << "user's files untouched";
  ASSERT_EQ(run("simulate --trials 2 --seed 7 --force --out " + a).code, 0);
  EXPECT_NE(slurp(fs::path(a) / "trial_000.csv"), before);
  EXPECT_FALSE(fs::exists(fs::path(a) / "trial_002.csv")) << "--force replaces the batch as a whole";
}

TEST_F(Cli, EverySceneAndOperatorSimulates) {
  for (const char* scene : {"training", "random", "objects3", "objects7", "dynamic"})
    for (const char* op : {"expert", "novice"}) {
      const std::string out = (dir_ / (std::string(scene) + "_" + op)).string();
      const CliRun r = run(std::string("simulate --scene ") + scene + " --operator " + op + " --trials 2 --seed 5 --out " + out);
      ASSERT_EQ(r.code, 0) << r.output;
      const CliRun c = run("check " + out + "/trial_000.csv " + out + "/trial_001.csv");
      EXPECT_EQ(c.code, 0) << c.output;
      EXPECT_THAT(c.output, HasSubstr("with orientation"));
    }
}

TEST_F(Cli, CheckReportsFileLineAndColumnOfABadRow) {
  const fs::path f = dir_ / "bad.csv";
  std::ofstream(f) << "# scene: x\nt,ee_x,ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z\n0,0,0,0,0,1,1,0\n0.1,0,NaN,0,0,1,1,0\n";
  const CliRun r = run("check " + f.string());
  EXPECT_NE(r.code, 0);
  EXPECT_THAT(r.output, HasSubstr(f.string() + ":4: column 'ee_y'"));
  const CliRun missing = run("check " + (dir_ / "none.csv").string());
  EXPECT_NE(missing.code, 0);
  EXPECT_THAT(missing.output, HasSubstr("cannot open"));
}

#ifdef INTENTGUIDE_HAVE_PCL
TEST_F(Cli, PerceiveJsonFollowsTheContract) {
  const std::string mug = std::string(INTENTGUIDE_SHARED_DATA) + "/pcd/table_scene_mug_stereo_textured.pcd";
  const CliRun r = run("perceive " + mug + " --json");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_THAT(r.output, HasSubstr("\"plane\": ["));
  EXPECT_THAT(r.output, HasSubstr("\"plane_inliers\": "));
  EXPECT_THAT(r.output, HasSubstr("\"objects\": ["));
  EXPECT_THAT(r.output, HasSubstr("\"center\": ["));
  EXPECT_THAT(r.output, HasSubstr("\"size\": ["));
  EXPECT_THAT(r.output, HasSubstr("\"points\": "));
  EXPECT_THAT(r.output, HasSubstr("\"id\": 0"));
  EXPECT_THAT(r.output, Not(HasSubstr("\"id\": 1")));  // one object: the mug

  const CliRun text = run("perceive " + mug + " --times");
  ASSERT_EQ(text.code, 0) << text.output;
  EXPECT_THAT(text.output, HasSubstr("table plane: "));
  EXPECT_THAT(text.output, HasSubstr("times (ms): pass-through"));

  std::ofstream(dir_ / "bad.yaml") << "plane:\n  threshold: 0.01\n";
  const CliRun bad = run("perceive " + mug + " --config " + (dir_ / "bad.yaml").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_THAT(bad.output, HasSubstr("bad.yaml:2: key 'plane.threshold': unknown key"));

  std::ofstream(dir_ / "notpcd.pcd") << "hello\n";
  const CliRun foreign = run("perceive " + (dir_ / "notpcd.pcd").string());
  EXPECT_NE(foreign.code, 0);
  EXPECT_THAT(foreign.output, HasSubstr("notpcd.pcd:1: field 'hello': not a PCD header keyword"));
}
#endif

TEST_F(Cli, ShippedPerceptionConfigIsTheDefault) {
  const CliRun r = run("config --perception");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(r.output, slurp(fs::path(INTENTGUIDE_SOURCE_DIR) / "config/perception.yaml"))
      << "regenerate with: build/bin/intentguide config --perception > config/perception.yaml";
  const CliRun check = run("config --perception " + (fs::path(INTENTGUIDE_SOURCE_DIR) / "config/perception.yaml").string());
  EXPECT_EQ(check.output, r.output);
}

TEST_F(Cli, IntentExperimentsWriteTheirSummaries) {
  const CliRun objects = run("experiment objects --trials 2 --seed 9300 --out " + (dir_ / "objects").string());
  ASSERT_EQ(objects.code, 0) << objects.output;
  const std::string js = slurp(dir_ / "objects" / "summary.json");
  for (const char* key : {"\"experiment\": \"objects\"", "\"scene\": \"objects3\"", "\"scene\": \"objects7\"", "\"tpr_pooled\"",
                          "\"method\": \"lstm\"", "\"method\": \"nearest\"", "\"method\": \"trajectron\""})
    EXPECT_THAT(js, HasSubstr(key));
  EXPECT_TRUE(fs::exists(dir_ / "objects" / "tpr.svg"));
  EXPECT_TRUE(fs::exists(dir_ / "objects" / "objects7_novice.svg"));
  const CliRun again = run("experiment objects --trials 2 --seed 9300 --out " + (dir_ / "objects").string());
  EXPECT_NE(again.code, 0);
  EXPECT_THAT(again.output, HasSubstr("refusing to overwrite"));

  const CliRun moving = run("experiment moving --trials 2 --seed 9301 --out " + (dir_ / "moving").string());
  ASSERT_EQ(moving.code, 0) << moving.output;
  const std::string mj = slurp(dir_ / "moving" / "summary.json");
  EXPECT_THAT(mj, HasSubstr("\"scene\": \"dynamic\""));
  EXPECT_THAT(mj, HasSubstr("\"follow_latency_median_s\""));
  EXPECT_THAT(mj, HasSubstr("\"goal_changes_followed\""));
}

// A first look on a partial install: the demo goes on without the shipped models and its
// report says which methods did not run and why (the folder searched, the variable to set).
TEST_F(Cli, DemoWithoutTheShippedModelsSaysWhatDidNotRun) {
  fs::create_directories(dir_ / "no_models");
  const CliRun demo = run("demo --trials 1 --out " + (dir_ / "demo").string() + " --seed 9000");
  ASSERT_EQ(demo.code, 0) << demo.output;
  EXPECT_THAT(demo.output, Not(HasSubstr("not run")));
  const CliRun bare = run("demo --trials 1 --out " + (dir_ / "bare").string() + " --seed 9000",
                          "INTENTGUIDE_MODELS=" + (dir_ / "no_models").string());
  ASSERT_EQ(bare.code, 0) << bare.output;
  EXPECT_THAT(bare.output, HasSubstr("not run: lstm"));
  EXPECT_THAT(bare.output, HasSubstr("not run: trajectron"));
  const auto full = nlohmann::json::parse(slurp(dir_ / "demo" / "summary.json"));
  const auto part = nlohmann::json::parse(slurp(dir_ / "bare" / "summary.json"));
  EXPECT_TRUE(full.at("not_run").empty());
  ASSERT_EQ(part.at("not_run").size(), 2U);
  std::set<std::string> skipped;
  for (const auto& n : part.at("not_run")) {
    skipped.insert(n.at("method").get<std::string>());
    const std::string why = n.at("reason").get<std::string>();
    EXPECT_THAT(why, HasSubstr((dir_ / "no_models").string()));
    EXPECT_THAT(why, HasSubstr("set INTENTGUIDE_MODELS"));
    EXPECT_THAT(why, Not(HasSubstr("pass --")));  // the demo has no model option to name
  }
  EXPECT_EQ(skipped, (std::set<std::string>{"lstm", "trajectron"}));
  // The methods that need no model score the same trials alike; the two that need one are absent.
  const auto methods = [](const nlohmann::json& j) {
    std::map<std::string, double> m;
    for (const auto& r : j.at("suites").at(0).at("results"))
      m[r.at("method").get<std::string>()] = r.at("tpr_pooled").get<double>();
    return m;
  };
  auto a = methods(full), b = methods(part);
  EXPECT_EQ(a.count("lstm"), 1U);
  EXPECT_EQ(a.count("trajectron"), 1U);
  EXPECT_EQ(b.count("lstm"), 0U);
  EXPECT_EQ(b.count("trajectron"), 0U);
  a.erase("lstm");
  a.erase("trajectron");
  EXPECT_EQ(a, b);
  EXPECT_GE(b.size(), 8U);
  EXPECT_THAT(slurp(dir_ / "bare" / "summary.md"), HasSubstr("Not run (a shipped model could not be loaded)"));
  EXPECT_THAT(slurp(dir_ / "demo" / "summary.md"), Not(HasSubstr("Not run")));
}

TEST_F(Cli, WindowSweepTrainsOneModelPerWindowAndScoresEveryMethod) {
  const std::string out = (dir_ / "windows").string();
  const CliRun bad = run("sweep --window 10,40 --data x --test y --out " + out);
  EXPECT_NE(bad.code, 0);
  EXPECT_THAT(bad.output, HasSubstr("--window"));
  const CliRun r = run("experiment windows --windows 20,40 --train-trials 4 --trials 2 --epochs 2 --seed 5 --out " + out);
#ifndef INTENTGUIDE_HAVE_TORCH
  EXPECT_NE(r.code, 0);
  EXPECT_THAT(r.output, HasSubstr("no LibTorch"));
#else
  ASSERT_EQ(r.code, 0) << r.output;
  const auto js = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  EXPECT_EQ(js["training_trials"], 16);
  ASSERT_EQ(js["windows"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& w = js["windows"][i];
    EXPECT_EQ(w["window"], i == 0 ? 20 : 40);
    EXPECT_GT(w["val_loss"].get<double>(), 0.0);
    EXPECT_LT(w["val_loss"].get<double>(), 1.0);
    ASSERT_EQ(w["suites"].size(), 4u);  // training and random scenes, expert and novice
    for (const auto& s : w["suites"]) {
      ASSERT_EQ(s["results"].size(), 9u);  // lstm, fusion and the seven baselines
      for (const auto& m : s["results"]) {
        EXPECT_GE(m["tpr_pooled"].get<double>(), 0.0);
        EXPECT_LE(m["tpr_pooled"].get<double>(), 1.0);
      }
    }
    EXPECT_TRUE(fs::exists(fs::path(out) / (i == 0 ? "model_w20.igm" : "model_w40.igm")));
  }
  EXPECT_TRUE(fs::exists(fs::path(out) / "tpr_vs_window.svg"));
  EXPECT_THAT(slurp(fs::path(out) / "summary.md"), HasSubstr("| 40 | 0.40 |"));
  // The sweep's LSTM score is what `evaluate` gives for the saved model on the same suite.
  const CliRun ev =
      run("evaluate --json --method lstm --model " + out + "/model_w20.igm --trials " + out + "/trials/random_novice");
  ASSERT_EQ(ev.code, 0) << ev.output;
  const auto evj = nlohmann::json::parse(ev.output);
  const auto& suite = js["windows"][0]["suites"][3];
  EXPECT_EQ(suite["suite"], "random novice");
  EXPECT_DOUBLE_EQ(evj["results"][0]["tpr_pooled"].get<double>(), suite["results"][0]["tpr_pooled"].get<double>());
  const CliRun again = run("experiment windows --windows 20 --train-trials 4 --trials 2 --epochs 1 --out " + out);
  EXPECT_NE(again.code, 0);
  EXPECT_THAT(again.output, HasSubstr("refusing to overwrite"));
  // Re-scoring the saved models gives the same figures without training.
  const CliRun reuse =
      run("experiment windows --windows 20,40 --train-trials 4 --trials 2 --epochs 2 --seed 5 --force --reuse --out " + out);
  ASSERT_EQ(reuse.code, 0) << reuse.output;
  EXPECT_THAT(reuse.output, HasSubstr("window 20: reusing"));
  const auto js2 = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  EXPECT_EQ(js2["windows"][1]["suites"][0]["results"][0]["tpr_pooled"],
            js["windows"][1]["suites"][0]["results"][0]["tpr_pooled"]);
  EXPECT_EQ(js2["windows"][1]["val_loss"].get<double>(), std::stod(fmt_val(js["windows"][1]["val_loss"].get<double>())));
  // Scored from the longest window's start, window 40's own figure and the common one agree.
  EXPECT_EQ(js2["windows"][1]["suites"][2]["results"][1]["tpr_pooled_common_start"],
            js2["windows"][1]["suites"][2]["results"][1]["tpr_pooled"]);
#endif
}

// The Robot Trajectron-style baseline is trained in each fold where LibTorch is built in.
#ifdef INTENTGUIDE_HAVE_TORCH
constexpr std::size_t kTrajectronRows = 1;
#else
constexpr std::size_t kTrajectronRows = 0;
#endif

TEST_F(Cli, GeneralizationHoldsOutEveryFamilyAndScoresEveryMethod) {
  const std::string out = (dir_ / "gen").string();
  const CliRun r = run("experiment generalization --trials 2 --seed 3 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto js = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  ASSERT_EQ(js["folds"].size(), 7u);  // six generated families and our UR5 simulator
  std::set<std::string> held;
  for (const auto& fold : js["folds"]) {
    held.insert(fold["held_out"].get<std::string>());
    ASSERT_EQ(fold["suites"].size(), 2u);  // mixed and static4
    for (const auto& suite : fold["suites"]) {
      const auto& res = suite["results"];
      // fusion, lstm, lstm+filter, seven baselines (and trajectron), fusion on the oriented trials
      ASSERT_EQ(res.size(), 11u + kTrajectronRows);
      EXPECT_EQ(std::count_if(res.begin(), res.end(), [](const auto& m) { return m["method"] == "trajectron"; }),
                static_cast<long>(kTrajectronRows));
      EXPECT_EQ(res[0]["method"], "fusion");
      std::map<std::string, double> tpr;
      std::map<std::string, int> trials;
      for (const auto& m : res) {
        EXPECT_GE(m["tpr_pooled"].get<double>(), 0.0);
        EXPECT_LE(m["tpr_pooled"].get<double>(), 1.0);
        EXPECT_GE(m["switches_per_trial"].get<double>(), 0.0);
        tpr[m["method"].get<std::string>()] = m["tpr_pooled"].get<double>();
        trials[m["method"].get<std::string>()] = m["trials"].get<int>();
      }
      // `angle` needs orientation: it meets fusion on the same trials; the shipped LSTMs have
      // seen every family but joystick, so they count against fusion there only.
      EXPECT_EQ(trials["fusion/oriented"], trials["angle"]);
      const bool seen = fold["held_out"] != "joystick";
      bool first = true;
      for (const auto& [m, v] : tpr) {
        if (m == "fusion" || m == "fusion/oriented" || (seen && (m == "lstm" || m == "lstm+filter"))) continue;
        const double f = tpr[m == "angle" ? "fusion/oriented" : "fusion"];
        first = first && f >= v;
        EXPECT_EQ(suite["beaten_by"].contains(m), v > f) << m;
      }
      EXPECT_EQ(suite["fusion_first"].get<bool>(), first);
      if (seen) {
        EXPECT_FALSE(suite["beaten_by"].contains("lstm"));
      }
    }
  }
  EXPECT_EQ(held, (std::set<std::string>{"minjerk", "ofc", "viapoint", "hesitant", "teleop", "ur5sim", "joystick"}));
  EXPECT_TRUE(fs::exists(fs::path(out) / "generalization.svg"));
  EXPECT_THAT(slurp(fs::path(out) / "summary.md"), HasSubstr("## Overview: pooled TPR"));
  const CliRun again = run("experiment generalization --trials 2 --seed 3 --out " + out);
  EXPECT_NE(again.code, 0);
  EXPECT_THAT(again.output, HasSubstr("refusing to overwrite"));
  const CliRun unknown = run("experiment generalization --trials 2 --hold-out minjerk,kinect --out " + out + "2");
  EXPECT_NE(unknown.code, 0);
  EXPECT_THAT(unknown.output,
              HasSubstr("unknown family 'kinect' (families: minjerk, ofc, viapoint, hesitant, teleop, joystick, ur5sim)"));
  EXPECT_FALSE(fs::exists(out + "2"));
  // --no-shipped-lstm, one fold: the same trials and figures as that fold above, without the LSTM's rows.
  const CliRun quick =
      run("experiment generalization --trials 2 --seed 3 --hold-out minjerk --no-shipped-lstm --out " + out + "3");
  ASSERT_EQ(quick.code, 0) << quick.output;
  const auto js3 = nlohmann::json::parse(slurp(fs::path(out + "3") / "summary.json"));
  ASSERT_EQ(js3["folds"].size(), 1u);
  ASSERT_EQ(js["folds"][0]["held_out"], "minjerk");
  for (std::size_t s = 0; s < 2; ++s) {
    const auto& res = js3["folds"][0]["suites"][s]["results"];
    ASSERT_EQ(res.size(), 9u + kTrajectronRows);  // fusion, seven baselines (and trajectron), fusion on the oriented trials
    for (const auto& m : res) EXPECT_EQ(m["method"].get<std::string>().rfind("lstm", 0), std::string::npos) << m["method"];
    EXPECT_EQ(res[0]["method"], "fusion");
    EXPECT_EQ(res[0]["tpr_pooled"], js["folds"][0]["suites"][s]["results"][0]["tpr_pooled"]);
  }
}

#ifdef INTENTGUIDE_HAVE_TORCH
// --train-lstm: per fold, LSTMs trained on the other families only, both objectives, scored too.
TEST_F(Cli, GeneralizationTrainsTheLstmsPerFoldOnTheOtherFamilies) {
  const std::string out = (dir_ / "gen_lstm").string();
  // One fold of the six (our simulator held out; the models train on the five generated families).
  const CliRun r =
      run("experiment generalization --trials 2 --train-trials 4 --epochs 1 --seed 3 --train-lstm "
          "--hold-out ur5sim --out " +
          out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto js = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  EXPECT_EQ(js["lstm_training"]["trials_per_family"], 4);
  ASSERT_EQ(js["folds"].size(), 1u);
  EXPECT_EQ(js["folds"][0]["held_out"], "ur5sim");
  for (const auto& fold : js["folds"])
    for (const auto& suite : fold["suites"]) {
      std::set<std::string> methods;
      for (const auto& m : suite["results"]) methods.insert(m["method"].get<std::string>());
      EXPECT_EQ(suite["results"].size(), 16u + kTrajectronRows);
      EXPECT_TRUE(methods.count("lstm-dr") && methods.count("lstm-softmax") && methods.count("lstm-softmax+filter") &&
                  methods.count("fusion×lstm-softmax") && methods.count("fusion×lstm-softmax-lp"));
    }
  EXPECT_THAT(slurp(fs::path(out) / "summary.md"), HasSubstr("trained in each fold on the other families only"));
}
#endif

// Fixed sensor conditions for a family (a slow, noisy, position-only tracker): the trial files
// carry that rate and noise, no orientation, and --position-noise alone is refused.
TEST_F(Cli, SimulateFixesTheSensorConditionsOfAFamilyWhenAsked) {
  const std::string trials = (dir_ / "slow").string();
  const CliRun sim = run(
      "simulate --family teleop --trials 2 --seed 3 --sensor-rate 9.4 --position-noise 0.003 --position-only --out " + trials);
  ASSERT_EQ(sim.code, 0) << sim.output;
  const std::string text = slurp(fs::path(trials) / "trial_001.csv");
  EXPECT_THAT(text, HasSubstr("sensor: rate 9.4 Hz, jitter 0.00, drop 0.000, noise 3.0 mm"));
  EXPECT_THAT(text, HasSubstr("\nt,ee_x,ee_y,ee_z,goal,"));  // no orientation columns
  std::istringstream lines(text);
  std::vector<double> t;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] != '#' && line[0] != 't') t.push_back(std::stod(line));
  ASSERT_GT(t.size(), 20u);
  for (std::size_t r = 1; r < t.size(); ++r) ASSERT_NEAR(t[r] - t[r - 1], 1.0 / 9.4, 1e-5) << r;
  EXPECT_NE(run("simulate --family teleop --trials 1 --position-noise 0.003 --out " + trials + "2").code, 0);
}

// --method takes several methods, space- or comma-separated as plot's does: exactly those are
// scored, each as it scores alone; a name that is no method is refused.
TEST_F(Cli, EvaluateScoresTheMethodsItIsGiven) {
  const std::string trials = (dir_ / "fam").string();
  ASSERT_EQ(run("simulate --family minjerk --trials 3 --seed 5 --out " + trials).code, 0);
  const auto methods = [&](const std::string& args) {
    const CliRun r = run("evaluate --json " + args + " --trials " + trials);
    EXPECT_EQ(r.code, 0) << r.output;
    std::vector<std::pair<std::string, double>> m;
    const auto j = nlohmann::json::parse(r.output);
    for (const auto& res : j["results"]) m.emplace_back(res["method"].get<std::string>(), res["tpr_pooled"].get<double>());
    return m;
  };
  const auto spaced = methods("--method fusion hmm"), commas = methods("--method hmm,fusion");
  ASSERT_EQ(spaced.size(), 2u);
  EXPECT_EQ(spaced, commas);  // the report's order, whatever the option's
  EXPECT_EQ(spaced[0].first, "fusion");
  EXPECT_EQ(spaced[1].first, "hmm");
  const auto alone = methods("--method hmm");
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_DOUBLE_EQ(alone[0].second, spaced[1].second);
  const CliRun bad = run("evaluate --method fusion,oracle --trials " + trials);
  EXPECT_NE(bad.code, 0);
  EXPECT_THAT(bad.output, HasSubstr("oracle"));
}

#ifdef INTENTGUIDE_HAVE_TORCH
// The Robot Trajectron-style baseline end to end: train --trajectron writes its model file,
// evaluate scores it beside the methods asked for, plot draws it; neither reader takes the
// other kind of model, and too little data is refused naming --data.
TEST_F(Cli, TrainTrajectronThenEvaluateAndPlotIt) {
  const std::string train = (dir_ / "train").string(), test = (dir_ / "test").string(), model = (dir_ / "tj.igm").string();
  ASSERT_EQ(run("simulate --family minjerk --trials 12 --seed 5 --out " + train).code, 0);
  ASSERT_EQ(run("simulate --family minjerk --trials 3 --seed 6 --out " + test).code, 0);
  const CliRun t = run("train --trajectron --epochs 15 --data " + train + " --out " + model);
  ASSERT_EQ(t.code, 0) << t.output;
  EXPECT_THAT(t.output, HasSubstr("validation NLL"));
  EXPECT_THAT(slurp(model), AllOf(HasSubstr("\"kind\":\"trajectron\""), HasSubstr("\"data\":\"" + train)));
  const CliRun again = run("train --trajectron --epochs 15 --data " + train + " --out " + model);
  EXPECT_NE(again.code, 0);
  EXPECT_THAT(again.output, HasSubstr("refusing to overwrite"));
  const CliRun e = run("evaluate --json --method fusion --trajectron-model " + model + " --trials " + test);
  ASSERT_EQ(e.code, 0) << e.output;
  const auto j = nlohmann::json::parse(e.output);
  ASSERT_EQ(j["results"].size(), 2u);
  EXPECT_EQ(j["results"][0]["method"], "fusion");
  EXPECT_EQ(j["results"][1]["method"], "trajectron");
  EXPECT_EQ(j["results"][1]["trials"], 3);
  EXPECT_GT(j["results"][1]["tpr_pooled"].get<double>(), 0.0);
  const CliRun as_lstm = run("evaluate --method lstm --model " + model + " --trials " + test);
  EXPECT_NE(as_lstm.code, 0);
  EXPECT_THAT(as_lstm.output, AllOf(HasSubstr("Robot Trajectron"), HasSubstr("--trajectron-model")));
  const CliRun lstm_as = run("evaluate --method fusion --trajectron-model " + std::string(INTENTGUIDE_SOURCE_DIR) +
                             "/models/intent_heading.igm --trials " + test);
  EXPECT_NE(lstm_as.code, 0);
  EXPECT_THAT(lstm_as.output, HasSubstr("train --trajectron"));
  const std::string svg = (dir_ / "p.svg").string();
  const CliRun p = run("plot " + test + "/trial_000.csv --method fusion --trajectron-model " + model + " --out " + svg);
  ASSERT_EQ(p.code, 0) << p.output;
  EXPECT_THAT(slurp(svg), HasSubstr("p(object) over time: trajectron"));
  const std::string one = (dir_ / "one").string();
  ASSERT_EQ(run("simulate --family minjerk --trials 1 --seed 7 --out " + one).code, 0);
  const CliRun few = run("train --trajectron --data " + one + " --out " + (dir_ / "few.igm").string());
  EXPECT_NE(few.code, 0);
  EXPECT_THAT(few.output, AllOf(HasSubstr("--data"), HasSubstr("too few")));
}
#endif

// --resample hold scores a slow tracker's file as the runtime reads it (the last pose each
// period); linear, the default, reads up to a row ahead. On files already on the 100 Hz grid
// the two are the same scores; a mode that is neither is refused. plot draws either.
TEST_F(Cli, EvaluateAndPlotResampleSlowFilesCausallyWithHold) {
  const std::string slow = (dir_ / "slow").string(), grid = (dir_ / "grid").string();
  ASSERT_EQ(run("simulate --family joystick --trials 2 --seed 8 --sensor-rate 9.4 --position-noise 0.003 --position-only "
                "--out " +
                slow)
                .code,
            0);
  ASSERT_EQ(run("simulate --family minjerk --trials 2 --seed 8 --sensor-rate 100 --out " + grid).code, 0);
  const auto scores = [&](const std::string& args) {
    const CliRun r = run("evaluate --json --method fusion,nearest " + args);
    EXPECT_EQ(r.code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    std::vector<double> v;
    for (const auto& res : j["results"]) v.push_back(res["tpr_pooled"].get<double>());
    v.push_back(j["resample"] == "hold" ? 1.0 : 0.0);
    return v;
  };
  const auto slow_linear = scores("--trials " + slow), slow_hold = scores("--resample hold --trials " + slow);
  ASSERT_EQ(slow_linear.size(), 3u);
  ASSERT_EQ(slow_hold.size(), 3u);
  EXPECT_EQ(slow_linear[2], 0.0);
  EXPECT_EQ(slow_hold[2], 1.0);
  EXPECT_NE(slow_linear[0], slow_hold[0]);  // 9.4 Hz: each grid point between rows differs
  EXPECT_NE(slow_linear[1], slow_hold[1]);
  const auto grid_linear = scores("--trials " + grid), grid_hold = scores("--resample hold --trials " + grid);
  EXPECT_EQ(grid_linear[0], grid_hold[0]);
  EXPECT_EQ(grid_linear[1], grid_hold[1]);
  const CliRun bad = run("evaluate --resample cubic --trials " + slow);
  EXPECT_NE(bad.code, 0);
  EXPECT_THAT(bad.output, HasSubstr("--resample: cubic not in {linear,hold}"));
  const std::string linear_svg = (dir_ / "linear.svg").string(), hold_svg = (dir_ / "hold.svg").string();
  ASSERT_EQ(run("plot " + slow + "/trial_000.csv --method nearest --out " + linear_svg).code, 0);
  ASSERT_EQ(run("plot " + slow + "/trial_000.csv --method nearest --resample hold --out " + hold_svg).code, 0);
  EXPECT_NE(slurp(linear_svg), slurp(hold_svg));
  EXPECT_NE(run("plot " + slow + "/trial_000.csv --resample cubic --force --out " + hold_svg).code, 0);
}

// --per-trial: one row per method and trial, whose means are the pooled report's; an existing
// file is kept unless --force.
TEST_F(Cli, EvaluatePerTrialRowsAddUpToTheReport) {
  const std::string trials = (dir_ / "fam").string(), csv = (dir_ / "per_trial.csv").string();
  ASSERT_EQ(run("simulate --family minjerk --trials 4 --seed 5 --out " + trials).code, 0);
  const CliRun r = run("evaluate --json --method fusion --per-trial " + csv + " --trials " + trials);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output)["results"][0];
  std::istringstream lines(slurp(csv));
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line, "method,trial,scored_rows,tpr,earliness_s,settled,switches,goal_changes,changes_followed,duration_s");
  int rows = 0, switches = 0, scored = 0;
  double tpr_sum = 0, correct = 0;
  for (; std::getline(lines, line); ++rows) {
    std::vector<std::string> f;
    std::istringstream fields(line);
    for (std::string v; std::getline(fields, v, ',');) f.push_back(v);
    ASSERT_EQ(f.size(), 10u) << line;
    EXPECT_EQ(f[0], "fusion");
    EXPECT_THAT(f[1], HasSubstr("trial_00"));
    const double tpr = std::stod(f[3]);
    tpr_sum += tpr;
    scored += std::stoi(f[2]);
    correct += tpr * std::stoi(f[2]);
    switches += std::stoi(f[6]);
  }
  ASSERT_EQ(rows, 4);
  EXPECT_NEAR(tpr_sum / rows, j["tpr_mean"].get<double>(), 1e-5);
  EXPECT_NEAR(correct / scored, j["tpr_pooled"].get<double>(), 1e-5);
  EXPECT_NEAR(switches / 4.0, j["switches_per_trial"].get<double>(), 1e-12);
  std::ofstream(csv) << "mine\n";
  const CliRun kept = run("evaluate --method fusion --per-trial " + csv + " --trials " + trials);
  EXPECT_NE(kept.code, 0);
  EXPECT_THAT(kept.output, HasSubstr("per_trial.csv: option '--per-trial': exists; pass --force"));
  EXPECT_EQ(slurp(csv), "mine\n");
  const CliRun forced = run("evaluate --method nearest --force --per-trial " + csv + " --trials " + trials);
  ASSERT_EQ(forced.code, 0) << forced.output;
  EXPECT_THAT(slurp(csv), HasSubstr("\nnearest,"));
}

TEST_F(Cli, AFileInMillimetresIsWarnedOfAndScoresAsInMetresWithAPositionScale) {
  // The same trials written in millimetres (a motion-capture export): evaluate, plot and check
  // say so; --position-scale 0.001 scores them as the metre files.
  const std::string metres = (dir_ / "m").string(), mm = (dir_ / "mm").string();
  const CliRun sim = run("simulate --family minjerk --trials 3 --seed 4 --out " + metres);
  ASSERT_EQ(sim.code, 0) << sim.output;
  fs::create_directories(mm);
  for (const auto& e : fs::directory_iterator(metres)) {
    intentguide::Trial t = intentguide::readTrialCsv(e.path().string());
    intentguide::scalePositions(t, 1000.0, "test");
    intentguide::writeTrialCsv((fs::path(mm) / e.path().filename()).string(), t);
  }
  const auto tpr = [&](const std::string& args, std::string* output = nullptr) {
    const CliRun r =
        run("evaluate --method fusion,bayes,hmm --per-trial " + (dir_ / "pt.csv").string() + " --force --trials " + args);
    EXPECT_EQ(r.code, 0) << r.output;
    if (output) *output = r.output;
    return slurp(dir_ / "pt.csv");
  };
  std::string said;
  const std::string want = tpr(metres, &said), raw = tpr(mm, &said);
  EXPECT_THAT(said,
              AllOf(HasSubstr("warning: 3 of 3 trial files"), HasSubstr("millimetres"), HasSubstr("--position-scale 0.001")));
  const std::string scaled = tpr(mm + " --position-scale 0.001", &said);
  EXPECT_THAT(said, Not(HasSubstr("warning")));
  const auto strip = [](std::string csv) {  // the per-trial rows without their file column
    std::string out;
    std::istringstream in(csv);
    for (std::string line; std::getline(in, line);) {
      const std::size_t a = line.find(','), b = line.find(',', a + 1);
      out += line.substr(0, a) + line.substr(b) + "\n";
    }
    return out;
  };
  EXPECT_EQ(strip(scaled), strip(want));
  EXPECT_NE(strip(raw), strip(want)) << "millimetres read as metres score differently";
  const std::string one = fs::directory_iterator(mm)->path().string();
  const CliRun checked = run("check " + one);
  EXPECT_EQ(checked.code, 0);
  EXPECT_THAT(checked.output, AllOf(HasSubstr(": ok"), HasSubstr("warning: "), HasSubstr("millimetres")));
  const CliRun plotted = run("plot " + one + " --method fusion --position-scale 0.001 --out " + (dir_ / "mm.svg").string());
  EXPECT_EQ(plotted.code, 0) << plotted.output;
  EXPECT_THAT(plotted.output, Not(HasSubstr("warning")));
  EXPECT_NE(run("evaluate --method fusion --position-scale 0 --trials " + mm).code, 0);
}

TEST_F(Cli, EvaluateWithATcpOffsetScoresAFlangeRecordingAsTheFingertipsOne) {
  // The same trials recorded 0.2 m back along the tool axis (a flange, not the fingertips):
  // --tcp-offset 0.2 scores them as the originals, to the files' precision; without it they
  // score differently, and a position-only trial is refused by name.
  const std::string trials = (dir_ / "tips").string();
  const CliRun sim = run("simulate --family hesitant --trials 3 --seed 8 --out " + trials);
  ASSERT_EQ(sim.code, 0) << sim.output;
  fs::create_directories(dir_ / "flange");
  for (const char* f : {"trial_000.csv", "trial_001.csv", "trial_002.csv"}) {
    intentguide::Trial t = intentguide::readTrialCsv((fs::path(trials) / f).string());
    if (!t.has_orientation) continue;
    intentguide::offsetAlongToolAxis(t, -0.2, "test");
    intentguide::writeTrialCsv((dir_ / "flange" / f).string(), t);
  }
  ASSERT_FALSE(fs::is_empty(dir_ / "flange"));
  const auto tpr = [&](const std::string& args) {
    const CliRun r = run("evaluate --json --method all --trials " + args);
    EXPECT_EQ(r.code, 0) << r.output;
    const auto j = nlohmann::json::parse(r.output);
    std::map<std::string, double> out;
    for (const auto& m : j["results"]) out[m["method"].get<std::string>()] = m["tpr_pooled"].get<double>();
    return out;
  };
  std::string tips;
  for (const auto& e : fs::directory_iterator(dir_ / "flange")) tips += " " + (fs::path(trials) / e.path().filename()).string();
  const auto want = tpr(tips.substr(1));
  const auto got = tpr((dir_ / "flange").string() + " --tcp-offset 0.2");
  const auto raw = tpr((dir_ / "flange").string());
  for (const char* m : {"fusion", "hmm", "bayes", "closing", "angle", "trajectron"}) {  // trajectron: the shipped model
    EXPECT_NEAR(got.at(m), want.at(m), 0.005) << m;
  }
  EXPECT_GT(std::abs(raw.at("fusion") - want.at("fusion")) + std::abs(raw.at("bayes") - want.at("bayes")), 0.01);
  // The session config's tool point, as the runtime reads it, does the same; with both, refused.
  const std::string cfg = (dir_ / "tcp.yaml").string();
  std::ofstream(cfg) << "tcp_m: [0, 0, 0.2]\n";
  const auto from_config = tpr((dir_ / "flange").string() + " --config " + cfg);
  for (const char* m : {"fusion", "hmm", "bayes"}) EXPECT_NEAR(from_config.at(m), want.at(m), 0.005) << m;
  const CliRun twice =
      run("evaluate --method fusion --tcp-offset 0.2 --config " + cfg + " --trials " + (dir_ / "flange").string());
  EXPECT_NE(twice.code, 0);
  EXPECT_THAT(twice.output, HasSubstr("tcp.yaml"));
  EXPECT_THAT(twice.output, HasSubstr("tcp_m"));
  // plot reads the same tool point: with --config's tcp_m the figure is --tcp-offset's, byte for byte.
  const std::string one = fs::directory_iterator(dir_ / "flange")->path().string();  // one oriented trial
  {
    const std::string a = (dir_ / "a.svg").string(), b = (dir_ / "b.svg").string();
    ASSERT_EQ(run("plot " + one + " --method fusion --tcp-offset 0.2 --out " + a).code, 0);
    ASSERT_EQ(run("plot " + one + " --method fusion --config " + cfg + " --out " + b).code, 0);
    const auto read = [](const std::string& f) {
      return std::string(std::istreambuf_iterator<char>(std::ifstream(f).rdbuf()), {});
    };
    EXPECT_EQ(read(a), read(b));
    ASSERT_EQ(run("plot " + one + " --method fusion --out " + (dir_ / "c.svg").string()).code, 0);
    EXPECT_NE(read(a), read((dir_ / "c.svg").string())) << "the offset changes the figure";
  }
  const std::string po = (dir_ / "po.csv").string();
  std::ofstream(po) << "t,ee_x,ee_y,ee_z,goal,obj0_x,obj0_y,obj0_z,obj1_x,obj1_y,obj1_z\n"
                       "0,0,0,0.3,0,0.5,0,0,0.5,0.3,0\n0.01,0.01,0,0.3,0,0.5,0,0,0.5,0.3,0\n";
  const CliRun refused = run("evaluate --method fusion --tcp-offset 0.1 --trials " + po);
  EXPECT_NE(refused.code, 0);
  EXPECT_THAT(refused.output, HasSubstr("po.csv"));
  EXPECT_THAT(refused.output, HasSubstr("--tcp-offset"));
}

TEST_F(Cli, EvaluateScoresFusionFirstWithTheRuntimeEstimatorAndReadsAByteOrderMark) {
  const std::string trials = (dir_ / "fam").string();
  const CliRun sim = run("simulate --family ofc --trials 3 --seed 4 --out " + trials);
  ASSERT_EQ(sim.code, 0) << sim.output;
  // A spreadsheet export of one trial: the same bytes behind a UTF-8 byte-order mark.
  const std::string original = slurp(fs::path(trials) / "trial_000.csv");
  fs::create_directories(dir_ / "bom");
  std::ofstream(dir_ / "bom" / "trial_000.csv", std::ios::binary) << "\xEF\xBB\xBF" << original;
  const CliRun bom = run("evaluate --json --method fusion --trials " + (dir_ / "bom").string());
  ASSERT_EQ(bom.code, 0) << bom.output;
  const CliRun plain = run("evaluate --json --method fusion --trials " + (fs::path(trials) / "trial_000.csv").string());
  ASSERT_EQ(plain.code, 0) << plain.output;
  EXPECT_EQ(nlohmann::json::parse(bom.output), nlohmann::json::parse(plain.output));

  const CliRun all = run("evaluate --trials " + trials);
  ASSERT_EQ(all.code, 0) << all.output;
  EXPECT_THAT(all.output, HasSubstr("hysteresis 0.1"));
  const CliRun js = run("evaluate --json --trials " + trials);
  const auto j = nlohmann::json::parse(js.output);
  EXPECT_EQ(j["results"][0]["method"], "fusion");
  std::set<std::string> methods;
  for (const auto& m : j["results"]) methods.insert(m["method"].get<std::string>());
  for (const char* m :
       {"lstm", "lstm+filter", "fusion-lstm", "bayes", "javdani", "hmm", "closing", "nearest", "heading", "angle"})
    EXPECT_TRUE(methods.count(m)) << m;
  EXPECT_TRUE(j["results"][0].contains("switches_per_steady_trial"));
  EXPECT_TRUE(j["results"][0].contains("follow_latency_median_s"));
  // TPR over normalised time: ten shares per method, in the text as a second table; on reaches
  // fusion is right more often in the last tenth, near the goal, than in the first.
  for (const auto& m : j["results"]) {
    ASSERT_EQ(m["tpr_by_tenth_of_time"].size(), 10u) << m["method"];
    for (const double v : m["tpr_by_tenth_of_time"]) {
      EXPECT_GE(v, 0.0) << m["method"];
      EXPECT_LE(v, 1.0) << m["method"];
    }
  }
  const auto& fusion_tenths = j["results"][0]["tpr_by_tenth_of_time"];
  EXPECT_GT(fusion_tenths[9].get<double>(), fusion_tenths[0].get<double>() + 0.2) << fusion_tenths.dump();
  EXPECT_THAT(all.output, HasSubstr("TPR [%] by tenth of each trial's time"));
  // Fusion against each other method on the same trials: the difference of the pooled TPRs
  // above, inside its paired-bootstrap interval; none with fusion alone.
  ASSERT_TRUE(j.contains("fusion_minus")) << js.output;
  const double fusion_tpr = j["results"][0]["tpr_pooled"].get<double>();
  for (const auto& m : j["results"]) {
    const std::string name = m["method"].get<std::string>();
    if (name == "fusion") continue;
    ASSERT_TRUE(j["fusion_minus"].contains(name)) << name;
    const auto& d = j["fusion_minus"][name];
    EXPECT_NEAR(d["diff"].get<double>(), fusion_tpr - m["tpr_pooled"].get<double>(), 1e-12) << name;
    EXPECT_LE(d["ci95"][0].get<double>(), d["diff"].get<double>()) << name;
    EXPECT_GE(d["ci95"][1].get<double>(), d["diff"].get<double>()) << name;
  }
  EXPECT_EQ(j["fusion_minus"].size(), j["results"].size() - 1);
  EXPECT_THAT(all.output, HasSubstr("fusion − method, pooled TPR [points], 95 % interval"));
  EXPECT_FALSE(nlohmann::json::parse(plain.output).contains("fusion_minus"));

  // A folder with and without orientation: each trial is scored with the shipped model for its
  // input (the per-trial switches of the mix are those of the two halves scored apart).
  fs::create_directories(dir_ / "oriented");
  fs::create_directories(dir_ / "position_only");
  fs::create_directories(dir_ / "mix");
  const CliRun fam = run("simulate --family ofc --trials 10 --seed 12 --out " + (dir_ / "mixsrc").string());
  ASSERT_EQ(fam.code, 0) << fam.output;
  int n_oriented = 0, n_position = 0;
  for (const auto& e : fs::directory_iterator(dir_ / "mixsrc")) {
    if (e.path().extension() != ".csv") continue;
    const bool position_only = slurp(e.path()).find("position only true") != std::string::npos;
    ++(position_only ? n_position : n_oriented);
    fs::copy_file(e.path(), dir_ / (position_only ? "position_only" : "oriented") / e.path().filename());
    fs::copy_file(e.path(), dir_ / "mix" / e.path().filename());
  }
  ASSERT_GT(n_oriented, 0);
  ASSERT_GT(n_position, 0);
  const auto lstm = [&](const std::string& folder) {
    const CliRun r = run("evaluate --json --method lstm --trials " + (dir_ / folder).string());
    EXPECT_EQ(r.code, 0) << r.output;
    return nlohmann::json::parse(r.output)["results"][0];
  };
  const auto a = lstm("oriented"), b = lstm("position_only"), c = lstm("mix");
  EXPECT_EQ(c["trials"], n_oriented + n_position);
  EXPECT_NEAR(c["switches_per_trial"].get<double>(),
              (a["switches_per_trial"].get<double>() * n_oriented + b["switches_per_trial"].get<double>() * n_position) /
                  (n_oriented + n_position),
              1e-9);
  EXPECT_GE(c["tpr_pooled"].get<double>(), std::min(a["tpr_pooled"].get<double>(), b["tpr_pooled"].get<double>()));
  EXPECT_LE(c["tpr_pooled"].get<double>(), std::max(a["tpr_pooled"].get<double>(), b["tpr_pooled"].get<double>()));

  // --config: fusion and the estimator as a session file sets them. The shipped file scores as
  // the defaults; a file that changes fusion's parameters changes the score; a typo is refused.
  const std::string shipped = (fs::path(INTENTGUIDE_SOURCE_DIR) / "config/intentguide.yaml").string();
  const CliRun same = run("evaluate --json --method fusion --config " + shipped + " --trials " + trials);
  ASSERT_EQ(same.code, 0) << same.output;
  const CliRun defaults = run("evaluate --json --method fusion --trials " + trials);
  EXPECT_EQ(nlohmann::json::parse(same.output), nlohmann::json::parse(defaults.output));
  std::ofstream(dir_ / "tuned.yaml")
      << "intent:\n  fusion:\n    beta_per_m: 10\n    hazard_per_m: 20\nestimate:\n  hysteresis: 0\n";
  const CliRun tuned = run("evaluate --json --method fusion --config " + (dir_ / "tuned.yaml").string() + " --trials " + trials);
  ASSERT_EQ(tuned.code, 0) << tuned.output;
  const auto tuned_score = nlohmann::json::parse(tuned.output)["results"][0];
  const auto default_score = nlohmann::json::parse(defaults.output)["results"][0];
  EXPECT_NE(tuned_score["tpr_pooled"], default_score["tpr_pooled"]) << tuned_score << " vs " << default_score;
  std::ofstream(dir_ / "typo.yaml") << "intent:\n  fusion:\n    beta: 10\n";
  const CliRun typo = run("evaluate --method fusion --config " + (dir_ / "typo.yaml").string() + " --trials " + trials);
  EXPECT_NE(typo.code, 0);
  EXPECT_THAT(typo.output, HasSubstr("typo.yaml:3"));
}

TEST_F(Cli, PlotDrawsProbabilitiesOfTheChosenMethods) {
  const std::string trials = (dir_ / "fam").string();
  ASSERT_EQ(run("simulate --family minjerk --trials 1 --seed 2 --out " + trials).code, 0);
  const std::string svg = (dir_ / "p.svg").string();
  const CliRun r = run("plot " + trials + "/trial_000.csv --method fusion,bayes --out " + svg);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::string text = slurp(svg);
  EXPECT_THAT(text, HasSubstr("p(object) over time: fusion"));
  EXPECT_THAT(text, HasSubstr("p(object) over time: bayes"));
  EXPECT_THAT(text, ::testing::Not(HasSubstr("p(object) over time: hmm")));
  const CliRun bad = run("plot " + trials + "/trial_000.csv --method oracle --out " + svg + " --force");
  EXPECT_NE(bad.code, 0);
  // --config: fusion as a session file sets it (the panel changes), a typo is refused.
  std::ofstream(dir_ / "flat.yaml") << "intent:\n  fusion:\n    beta_per_m: 0\n    w_near: 0\n    w_heading: 0\n";
  const std::string flat = (dir_ / "flat.svg").string();
  ASSERT_EQ(
      run("plot " + trials + "/trial_000.csv --method fusion,bayes --out " + flat + " --config " + (dir_ / "flat.yaml").string())
          .code,
      0);
  EXPECT_NE(slurp(flat), text);
  std::ofstream(dir_ / "typo.yaml") << "intent:\n  fusion:\n    beta: 10\n";
  const CliRun typo = run("plot " + trials + "/trial_000.csv --method fusion --force --out " + flat + " --config " +
                          (dir_ / "typo.yaml").string());
  EXPECT_NE(typo.code, 0);
  EXPECT_THAT(typo.output, HasSubstr("typo.yaml:3"));
}

// experiment guidance-families: on every operator family, the shipped guidance does not cost
// the predictor a point of TPR, neither with a stiff arm nor with an operator who yields to the
// force, while pulling the estimator's goal without the agreement gate does on the slow
// families (teleop, joystick: 10.9 points summed over their four suites here). With the gate
// open while the hand stands (agreement.speed_m_per_s 0.02, shipped before) the yielding
// operator's teleop/static4 lost 2.2 points here.
TEST_F(Cli, GuidanceFamiliesGuidanceDoesNotFoolThePredictor) {
  const std::string out = (dir_ / "gf").string();
  const CliRun r = run("experiment guidance-families --seed 1 --trials 12 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto js = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  ASSERT_EQ(js["suites"].size(), 12U);
  double slow_shipped = 0, slow_ungated = 0;
  for (const auto& suite : js["suites"]) {
    const std::string name = suite["suite"].get<std::string>();
    SCOPED_TRACE(name);
    EXPECT_GT(suite["tpr_without"].get<double>(), 0.6);
    for (const char* v : {"guided_stiff", "guided_yielding"})
      EXPECT_GE(suite[v]["tpr_change"]["value"].get<double>(), -0.01) << v;
    EXPECT_GT(suite["guided_yielding"]["mean_deflection_m"].get<double>(), 0.001);
    if (name.starts_with("teleop") || name.starts_with("joystick")) {
      slow_shipped += suite["guided_yielding"]["tpr_change"]["value"].get<double>();
      slow_ungated += suite["goal_ungated_yielding"]["tpr_change"]["value"].get<double>();
    }
  }
  EXPECT_LT(slow_ungated, slow_shipped - 0.04);
  EXPECT_THAT(slurp(fs::path(out) / "summary.md"), HasSubstr("| teleop/static4 |"));
  EXPECT_NE(run("experiment guidance-families --seed 1 --trials 2 --out " + out).code, 0) << "refuses to overwrite";

  // --recordings: your trial files, one suite; without the force they score as `evaluate` does.
  const std::string rec = (dir_ / "rec").string(), mine = (dir_ / "gf-rec").string();
  ASSERT_EQ(run("simulate --family teleop --trials 4 --seed 5 --out " + rec).code, 0);
  const CliRun rr = run("experiment guidance-families --recordings " + rec + " --out " + mine);
  ASSERT_EQ(rr.code, 0) << rr.output;
  const auto rj = nlohmann::json::parse(slurp(fs::path(mine) / "summary.json"));
  ASSERT_EQ(rj["suites"].size(), 1U);
  EXPECT_EQ(rj["suites"][0]["suite"], "recordings");
  EXPECT_EQ(rj["suites"][0]["trials"], 4);
  EXPECT_GT(rj["suites"][0]["guided_yielding"]["mean_deflection_m"].get<double>(), 0.001);
  const CliRun ev = run("evaluate --trials " + rec + " --method fusion --json");
  ASSERT_EQ(ev.code, 0) << ev.output;
  const auto ej = nlohmann::json::parse(ev.output.substr(ev.output.find('{')));
  EXPECT_DOUBLE_EQ(rj["suites"][0]["tpr_without"].get<double>(), ej["results"][0]["tpr_pooled"].get<double>());
  std::ofstream(dir_ / "bad.csv") << "t,ee_x\n1,2\n";
  const CliRun bad =
      run("experiment guidance-families --recordings " + (dir_ / "bad.csv").string() + " --out " + (dir_ / "gf-bad").string());
  EXPECT_NE(bad.code, 0);
  EXPECT_THAT(bad.output, HasSubstr("bad.csv:1"));
  EXPECT_FALSE(fs::exists(dir_ / "gf-bad")) << "nothing written for a file it cannot read";
  // A recording in millimetres is refused: the replay's arm acts in metres.
  intentguide::Trial mm = intentguide::readTrialCsv(fs::directory_iterator(rec)->path().string());
  intentguide::scalePositions(mm, 1000.0, "test");
  intentguide::writeTrialCsv((dir_ / "mm.csv").string(), mm);
  const CliRun in_mm =
      run("experiment guidance-families --recordings " + (dir_ / "mm.csv").string() + " --out " + (dir_ / "gf-mm").string());
  EXPECT_NE(in_mm.code, 0);
  EXPECT_THAT(in_mm.output, AllOf(HasSubstr("mm.csv"), HasSubstr("millimetres"), HasSubstr("--recordings")));
  EXPECT_FALSE(fs::exists(dir_ / "gf-mm"));
}

// Guidance must not fool the predictor: with the same seeded operators, the time the runtime
// spends on a wrong goal is no longer with the force than without (within 0.1 s per trial),
// the TPR at equal progress not lower (within 0.5 points), and the guided reach is faster. 120
// trials per operator: at 40 the novice's wrong-goal time alone moved by ±0.05 s with a
// change of the predictor that moved its mean over six such seeds by 0.04 (+0.094 s without
// the held stopping point, +0.151 with it; at 120: +0.050 / +0.070). The TPR change at the
// shipped agreement gate (41°) is −0.05 / +0.24 points here; with the gate at 60° it was
// −0.35 / −0.64, and −0.40 / −0.67 over 18 seeds.
TEST_F(Cli, CompletionTimeGuidanceDoesNotAddTimeOnAWrongGoal) {
  const std::string out = (dir_ / "ct").string();
  const CliRun r = run("experiment completion-time --seed 3 --trials 120 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto js = nlohmann::json::parse(slurp(fs::path(out) / "summary.json"));
  for (const char* op : {"expert", "novice"}) {
    SCOPED_TRACE(op);
    const auto& wrong = js["wrong_goal_s_per_trial"][op];
    EXPECT_GT(wrong["no_guidance"].get<double>(), 0.0);
    EXPECT_LE(wrong["guidance"].get<double>(), wrong["no_guidance"].get<double>() + 0.1);
    const auto& tpr = js["tpr"][op];
    EXPECT_GE(tpr["guidance_online_progress"].get<double>(), tpr["no_guidance_online_progress"].get<double>() - 0.005);
    EXPECT_LT(js["completion_time_s"][op]["guidance"].get<double>(), js["completion_time_s"][op]["no_guidance"].get<double>());
  }
  EXPECT_THAT(slurp(fs::path(out) / "summary.md"), HasSubstr("time on a wrong goal"));

  // --config: the methods and the shared control as a session file sets them; with the
  // guidance's agreement gate shut (min_cos 0.99: no pull unless the hand heads straight at the
  // goal) the guided reach is no faster than at the shipped settings.
  std::ofstream(dir_ / "gate.yaml") << "agreement:\n  min_cos: 0.99\n";
  const std::string gated = (dir_ / "ct-gated").string();
  ASSERT_EQ(
      run("experiment completion-time --seed 3 --trials 6 --out " + gated + " --config " + (dir_ / "gate.yaml").string()).code,
      0);
  const CliRun shipped = run("experiment completion-time --seed 3 --trials 6 --out " + (dir_ / "ct-6").string());
  ASSERT_EQ(shipped.code, 0);
  const auto g = nlohmann::json::parse(slurp(fs::path(gated) / "summary.json"));
  const auto d = nlohmann::json::parse(slurp(dir_ / "ct-6" / "summary.json"));
  EXPECT_GT(g["completion_time_s"]["novice"]["guidance"].get<double>(),
            d["completion_time_s"]["novice"]["guidance"].get<double>());
  std::ofstream(dir_ / "typo.yaml") << "agreement:\n  min_cosine: 1\n";
  const CliRun typo =
      run("experiment completion-time --seed 3 --trials 2 --force --out " + gated + " --config " + (dir_ / "typo.yaml").string());
  EXPECT_NE(typo.code, 0);
  EXPECT_THAT(typo.output, HasSubstr("typo.yaml:2"));
}

// config/peers_improved_apf.yaml with `--method javdani`: the open peers' assistance (a unit
// pull toward every goal weighted by Javdani's inference, no gate, no confidence scale). It
// shortens the reach too, but its force fools its predictor (seed 3 × 6: −31 / −22 points of TPR
// at equal progress, −9 / −13 over eighteen seeds × 40), where the shipped pipeline's does not.
TEST_F(Cli, PeersAssistanceFoolsItsPredictorWhereTheShippedGuidanceDoesNot) {
  const std::string peers = (fs::path(INTENTGUIDE_SOURCE_DIR) / "config/peers_improved_apf.yaml").string();
  ASSERT_EQ(run("config " + peers).code, 0);
  const std::string theirs = (dir_ / "ct-peers").string(), ours = (dir_ / "ct-ours").string();
  const CliRun p = run("experiment completion-time --seed 3 --trials 6 --method javdani --config " + peers + " --out " + theirs);
  ASSERT_EQ(p.code, 0) << p.output;
  ASSERT_EQ(run("experiment completion-time --seed 3 --trials 6 --out " + ours).code, 0);
  const auto a = nlohmann::json::parse(slurp(fs::path(theirs) / "summary.json"));
  const auto b = nlohmann::json::parse(slurp(fs::path(ours) / "summary.json"));
  EXPECT_EQ(a["method"], "javdani");
  for (const char* op : {"expert", "novice"}) {
    SCOPED_TRACE(op);
    EXPECT_LT(a["paired_intervals"][op]["online_progress_tpr_change"]["value"].get<double>(), -0.05);
    EXPECT_GE(b["paired_intervals"][op]["online_progress_tpr_change"]["value"].get<double>(), -0.01);
    EXPECT_LT(a["paired_intervals"][op]["time_change"]["value"].get<double>(), 0.0);
    EXPECT_LT(b["paired_intervals"][op]["time_change"]["value"].get<double>(), 0.0);
  }
}
