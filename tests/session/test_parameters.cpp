#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "intentguide/session/parameters.hpp"

using namespace intentguide;
using namespace intentguide::runtime;
using namespace intentguide::session;
using ::testing::HasSubstr;

namespace {
std::string err(const std::string& yaml) {
  try {
    (void)parseSessionConfig(yaml, "cfg.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return {};
}
}  // namespace

TEST(SessionConfigFile, ShippedFileIsTheDefaultsAndRoundTrips) {
  const std::string shipped = readWholeFile(std::string(INTENTGUIDE_SOURCE_DIR) + "/config/intentguide.yaml");
  EXPECT_EQ(shipped, formatSessionConfig(SessionConfig{}))
      << "regenerate with: build/bin/intentguide config > config/intentguide.yaml";
  SessionConfig sc;
  RuntimeConfig& c = sc.runtime;
  c.guidance_rate = 2000;
  c.control.potential.kind = guidance::PotentialKind::Gaussian;
  c.control.shaping.frame = guidance::ForceFrame::EeThenFixed;
  c.control.shaping.device_to_robot = Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.control.repulsion.enabled = true;
  c.control.field = Field::Harmonic;
  c.control.harmonic.resolution = 0.03;
  const RuntimeConfig back = parseSessionConfig(formatSessionConfig(sc), "x.yaml").runtime;
  EXPECT_EQ(back.guidance_rate, 2000);
  EXPECT_EQ(back.control.potential.kind, guidance::PotentialKind::Gaussian);
  EXPECT_EQ(back.control.shaping.frame, guidance::ForceFrame::EeThenFixed);
  EXPECT_TRUE(back.control.shaping.device_to_robot.isApprox(c.control.shaping.device_to_robot, 1e-5));
  EXPECT_TRUE(back.control.repulsion.enabled);
  EXPECT_EQ(back.control.field, Field::Harmonic);
  EXPECT_DOUBLE_EQ(back.control.harmonic.resolution, 0.03);
  EXPECT_EQ(parseSessionConfig("", "empty.yaml").runtime.guidance_rate, 1000) << "empty file: defaults";
}

TEST(SessionConfigFile, ErrorsNameFileLineAndKey) {
  EXPECT_THAT(err("guidance_rate_hz: 1000\nshaping:\n  gian: 2\n"),
              AllOf(HasSubstr("cfg.yaml:3"), HasSubstr("'shaping.gian'"), HasSubstr("unknown key")));
  EXPECT_THAT(err("guidance_rate_hz: fast\n"),
              AllOf(HasSubstr("cfg.yaml:1"), HasSubstr("'guidance_rate_hz'"), HasSubstr("expected a number")));
  EXPECT_THAT(err("shaping:\n  max_force_n: -1\n"), AllOf(HasSubstr("'shaping.max_force_n'"), HasSubstr("out of range")));
  EXPECT_THAT(err("shaping:\n  device_to_robot: [1, 0, 0, 0, 1, 0, 0, 0, 0.5]\n"), HasSubstr("not a rotation"));
  EXPECT_THAT(err("shaping:\n  device_to_robot: [1, 0, 0]\n"), HasSubstr("9 numbers"));
  EXPECT_THAT(err("potential:\n  kind: harmonic9\n"), AllOf(HasSubstr("'potential.kind'"), HasSubstr("dual_phase")));
  EXPECT_THAT(err("repulsion:\n  enabled: perhaps\n"), HasSubstr("true or false"));
  EXPECT_THAT(err("field: laplace\n"), AllOf(HasSubstr("'field'"), HasSubstr("potential or harmonic")));
  EXPECT_THAT(err("harmonic:\n  workspace_min_m: [1, 0, 0]\n  workspace_max_m: [0.5, 1, 1]\n"), HasSubstr("must exceed"));
  EXPECT_THAT(err("estimate: [1, 2]\n"), HasSubstr("expected a mapping"));
  EXPECT_THAT(err("a: [\n"), HasSubstr("YAML syntax"));
  EXPECT_THAT(err("shaping:\n  gain: 5\n"), HasSubstr("max_gain"));
  EXPECT_THAT(err("shaping:\n  slew_rate_n_per_s: 100\n"), HasSubstr("fault ramp"));
  EXPECT_THROW((void)loadSessionConfig("/nonexistent/intentguide.yaml"), InputError);
  // Found by fuzz_config: a non-scalar key made yaml-cpp throw past the checks.
  EXPECT_THAT(err("[a, b]: 1\n"), HasSubstr("plain names"));
  EXPECT_THAT(err("shaping:\n  {x: 1}: 2\n"), AllOf(HasSubstr("'shaping'"), HasSubstr("plain names")));
}

TEST(SessionConfigFile, IntentSectionSelectsTheMethodAndFusionParameters) {
  const RuntimeConfig d = parseSessionConfig("", "empty.yaml").runtime;
  EXPECT_EQ(d.intent.method, IntentMethod::Fusion);  // the shipped default
  const RuntimeConfig c =
      parseSessionConfig("intent:\n  method: lstm\n  fusion:\n    beta_per_m: 12.5\n    hazard_per_m: 0\n    w_axis: 2.5\n",
                         "cfg.yaml")
          .runtime;
  EXPECT_EQ(c.intent.method, IntentMethod::Lstm);
  EXPECT_DOUBLE_EQ(c.intent.fusion.beta, 12.5);
  EXPECT_DOUBLE_EQ(c.intent.fusion.hazard_per_m, 0.0);
  EXPECT_DOUBLE_EQ(c.intent.fusion.w_axis, 2.5);
  SessionConfig with_c;
  with_c.runtime = c;
  const RuntimeConfig back = parseSessionConfig(formatSessionConfig(with_c), "back.yaml").runtime;
  EXPECT_EQ(back.intent.method, IntentMethod::Lstm);
  EXPECT_DOUBLE_EQ(back.intent.fusion.beta, 12.5);
  EXPECT_THAT(err("intent:\n  method: oracle\n"),
              AllOf(HasSubstr("cfg.yaml:2"), HasSubstr("'intent.method'"), HasSubstr("fusion | lstm | lstm+filter | fusion-lstm"),
                    HasSubstr("hmm"), HasSubstr("angle")));
  EXPECT_THAT(err("intent:\n  fusion:\n    beta: 3\n"), AllOf(HasSubstr("'intent.fusion.beta'"), HasSubstr("unknown key")));
  EXPECT_THAT(err("intent:\n  fusion:\n    axis_prior: 2\n"), HasSubstr("out of range"));
  // The factory: fusion needs nothing, lstm and fusion-lstm need a model.
  EXPECT_EQ(makeIntentPredictor(d.intent, nullptr, 7)->name(), "fusion");
  EXPECT_THROW((void)makeIntentPredictor(c.intent, nullptr, 7), std::invalid_argument);
  EXPECT_EQ(loadIntentModel(d.intent, "", "--model"), nullptr) << "fusion loads no model";
  const RuntimeConfig fl =
      parseSessionConfig("intent:\n  method: fusion-lstm\n  fusion_lstm:\n    weight: 0.75\n    tau_s: 0.5\n", "cfg.yaml")
          .runtime;
  EXPECT_EQ(fl.intent.method, IntentMethod::FusionLstm);
  EXPECT_DOUBLE_EQ(fl.intent.fusion_lstm.weight, 0.75);
  EXPECT_DOUBLE_EQ(fl.intent.fusion_lstm.tau, 0.5);
  EXPECT_THROW((void)makeIntentPredictor(fl.intent, nullptr, 7), std::invalid_argument);
  EXPECT_THAT(err("intent:\n  fusion_lstm:\n    tau_s: -1\n"),
              AllOf(HasSubstr("'intent.fusion_lstm.tau_s'"), HasSubstr("out of range")));
  EXPECT_THROW((void)loadIntentModel(fl.intent, "/nonexistent/model.igm", "--model"), InputError);
}

// Every method of the registry can drive the runtime, by the registry's own name: a study's
// baseline (MaxEnt, the HMM, Javdani's inference, the rules) runs the guidance and the nodes as
// fusion does, and the model-free ones load no model.
TEST(SessionConfigFile, EveryRegisteredMethodCanDriveTheRuntime) {
  std::set<std::string> runtime_names;
  for (IntentMethod m : intentMethods()) {
    const std::string name = toString(m);
    runtime_names.insert(name);
    EXPECT_EQ(intentMethodFromString(name), m);
    const RuntimeConfig c = parseSessionConfig("intent:\n  method: " + name + "\n", "cfg.yaml").runtime;
    EXPECT_EQ(c.intent.method, m) << name;
    SessionConfig with_c;
    with_c.runtime = c;
    EXPECT_EQ(parseSessionConfig(formatSessionConfig(with_c), "back.yaml").runtime.intent.method, m) << name;
    EXPECT_EQ(needsModel(m), intent::methodNeedsModel(name)) << name;
    EXPECT_EQ(needsTrajectronModel(m), intent::methodNeedsTrajectron(name)) << name;
    EXPECT_EQ(needsTrajectronModel(m), name == "trajectron") << name;
    if (needsTrajectronModel(m)) {  // its own model file: the shipped one by default
      EXPECT_EQ(loadIntentModel(c.intent, "", "--model"), nullptr) << name;
      EXPECT_THROW((void)makeIntentPredictor(c.intent, nullptr, 7), std::invalid_argument) << name;
      std::string loaded;
      const auto trajectron = loadTrajectronModel(c.intent, "", "--model", &loaded);
      ASSERT_NE(trajectron, nullptr);
      EXPECT_EQ(std::filesystem::path(loaded).filename(), "trajectron.igm");
      EXPECT_EQ(makeIntentPredictor(c.intent, nullptr, 7, trajectron.get())->name(), name);
      EXPECT_THROW((void)loadTrajectronModel(c.intent, "/nonexistent/tj.igm", "--model"), InputError);
    } else if (!needsModel(m)) {
      EXPECT_EQ(loadIntentModel(c.intent, "", "--model"), nullptr) << name;
      EXPECT_EQ(loadTrajectronModel(c.intent, "", "--model"), nullptr) << name;
      EXPECT_EQ(makeIntentPredictor(c.intent, nullptr, 7)->name(), name);
    } else {
      EXPECT_EQ(loadTrajectronModel(c.intent, "", "--model"), nullptr) << name;
      EXPECT_THROW((void)makeIntentPredictor(c.intent, nullptr, 7), std::invalid_argument) << name;
    }
  }
  const auto& registry = intent::methodNames();
  EXPECT_EQ(runtime_names, std::set<std::string>(registry.begin(), registry.end()));
  EXPECT_THROW((void)intentMethodFromString("oracle"), std::invalid_argument);
  SessionConfig c;
  setParameter(c, "intent.method", "hmm", "ROS parameter ~intent/method");
  EXPECT_EQ(c.runtime.intent.method, IntentMethod::Hmm);
}

// Each parameter is declared once: every one of them is in the printout, round-trips through
// the file, and is settable by key with its range checked (the ROS nodes set them this way).
TEST(SessionConfigFile, EveryParameterIsReachableFromTheFileAndByKey) {
  const auto& table = sessionParameters();
  ASSERT_GT(table.size(), 60u);
  const std::string printed = formatSessionConfig(SessionConfig{});
  std::set<std::string> keys;
  for (const auto& p : table) {
    EXPECT_TRUE(keys.insert(p.key).second) << "declared twice: " << p.key;
    const std::string leaf = p.key.substr(p.key.rfind('.') + 1);
    EXPECT_THAT(printed, HasSubstr(leaf + ": ")) << p.key;
    EXPECT_FALSE(p.doc.empty() && p.type != ParamType::Vector3) << p.key << " has no doc";
  }
  SessionConfig c;
  setParameter(c, "robot.twist_gain_per_s", "2.5", "test");
  setParameter(c, "robot.max_twist_speed_m_per_s", "0.1", "test");
  setParameter(c, "mapping.position_scale", "3", "test");
  setParameter(c, "robot.rate_hz", "500", "test");
  setParameter(c, "intent.method", "\"lstm\"", "test");
  EXPECT_DOUBLE_EQ(c.twist_gain, 2.5);
  EXPECT_DOUBLE_EQ(c.max_twist_speed, 0.1);
  EXPECT_DOUBLE_EQ(c.mapping.position_scale, 3.0);
  EXPECT_DOUBLE_EQ(c.robot_rate, 500.0);
  EXPECT_EQ(c.runtime.intent.method, IntentMethod::Lstm);
  const SessionConfig back = parseSessionConfig(formatSessionConfig(c), "back.yaml");
  EXPECT_EQ(formatSessionConfig(back), formatSessionConfig(c)) << "every key round-trips";
  try {
    setParameter(c, "robot.rate_hz", "-5", "ROS parameter ~robot/rate_hz");
    ADD_FAILURE() << "negative rate accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("ROS parameter ~robot/rate_hz"), HasSubstr("out of range")));
  }
  EXPECT_THROW(setParameter(c, "robot.rate", "5", "test"), InputError);
  // Cross-checks between parameters: a robot faster than the device loop is refused, by name.
  EXPECT_THAT(err("robot:\n  rate_hz: 2000\n"), HasSubstr("robot_rate"));
  EXPECT_THAT(err("mapping:\n  min_reach_m: 0.9\n"), HasSubstr("mapping.max_reach_m"));
}
