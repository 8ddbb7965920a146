#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "intentguide/core/error.hpp"
#include "intentguide/core/file_io.hpp"
#include "intentguide/runtime/config.hpp"

using namespace intentguide;
using namespace intentguide::runtime;
using ::testing::HasSubstr;

namespace {
std::string err(const std::string& yaml) {
  try {
    (void)parseRuntimeConfig(yaml, "cfg.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return {};
}
}  // namespace

TEST(RuntimeConfig, ShippedFileIsTheDefaultsAndRoundTrips) {
  const std::string shipped = readWholeFile(std::string(INTENTGUIDE_SOURCE_DIR) + "/config/intentguide.yaml");
  EXPECT_EQ(shipped, formatRuntimeConfig(RuntimeConfig{}))
      << "regenerate with: build/bin/intentguide config > config/intentguide.yaml";
  RuntimeConfig c;
  c.guidance_rate = 2000;
  c.control.potential.kind = guidance::PotentialKind::Gaussian;
  c.control.shaping.frame = guidance::ForceFrame::EeThenFixed;
  c.control.shaping.device_to_robot = Eigen::AngleAxisd(3.14159265358979, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.control.repulsion.enabled = true;
  c.control.field = Field::Harmonic;
  c.control.harmonic.resolution = 0.03;
  const RuntimeConfig back = parseRuntimeConfig(formatRuntimeConfig(c), "x.yaml");
  EXPECT_EQ(back.guidance_rate, 2000);
  EXPECT_EQ(back.control.potential.kind, guidance::PotentialKind::Gaussian);
  EXPECT_EQ(back.control.shaping.frame, guidance::ForceFrame::EeThenFixed);
  EXPECT_TRUE(back.control.shaping.device_to_robot.isApprox(c.control.shaping.device_to_robot, 1e-5));
  EXPECT_TRUE(back.control.repulsion.enabled);
  EXPECT_EQ(back.control.field, Field::Harmonic);
  EXPECT_DOUBLE_EQ(back.control.harmonic.resolution, 0.03);
  EXPECT_EQ(parseRuntimeConfig("", "empty.yaml").guidance_rate, 1000) << "empty file: defaults";
}

TEST(RuntimeConfig, ErrorsNameFileLineAndKey) {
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
  EXPECT_THROW((void)loadRuntimeConfig("/nonexistent/intentguide.yaml"), InputError);
  // Found by fuzz_config: a non-scalar key made yaml-cpp throw past the checks.
  EXPECT_THAT(err("[a, b]: 1\n"), HasSubstr("plain names"));
  EXPECT_THAT(err("shaping:\n  {x: 1}: 2\n"), AllOf(HasSubstr("'shaping'"), HasSubstr("plain names")));
}

TEST(RuntimeConfig, IntentSectionSelectsTheMethodAndFusionParameters) {
  const RuntimeConfig d = parseRuntimeConfig("", "empty.yaml");
  EXPECT_EQ(d.intent.method, IntentMethod::Fusion);  // the shipped default
  const RuntimeConfig c = parseRuntimeConfig(
      "intent:\n  method: lstm\n  fusion:\n    beta_per_m: 12.5\n    hazard_per_m: 0\n    w_axis: 0\n", "cfg.yaml");
  EXPECT_EQ(c.intent.method, IntentMethod::Lstm);
  EXPECT_DOUBLE_EQ(c.intent.fusion.beta, 12.5);
  EXPECT_DOUBLE_EQ(c.intent.fusion.hazard_per_m, 0.0);
  EXPECT_DOUBLE_EQ(c.intent.fusion.w_axis, 0.0);
  const RuntimeConfig back = parseRuntimeConfig(formatRuntimeConfig(c), "back.yaml");
  EXPECT_EQ(back.intent.method, IntentMethod::Lstm);
  EXPECT_DOUBLE_EQ(back.intent.fusion.beta, 12.5);
  EXPECT_THAT(err("intent:\n  method: oracle\n"),
              AllOf(HasSubstr("cfg.yaml:2"), HasSubstr("'intent.method'"), HasSubstr("fusion or lstm")));
  EXPECT_THAT(err("intent:\n  fusion:\n    beta: 3\n"), AllOf(HasSubstr("'intent.fusion.beta'"), HasSubstr("unknown key")));
  EXPECT_THAT(err("intent:\n  fusion:\n    axis_prior: 2\n"), HasSubstr("out of range"));
  // The factory: fusion needs nothing, lstm needs a model.
  EXPECT_EQ(makeIntentPredictor(d.intent, nullptr, 7)->name(), "fusion");
  EXPECT_THROW((void)makeIntentPredictor(c.intent, nullptr, 7), std::invalid_argument);
}
