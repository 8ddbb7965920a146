// The models in models/ are what users get: they must load, be intent models of the
// documented feature mode (or the Robot Trajectron-style baseline's), and beat the
// nearest-object baseline on held-out trials.
#include <gtest/gtest.h>

#include <filesystem>

#include "../support/sim_trials.hpp"
#include "intentguide/intent/evaluation.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/intent/model_file.hpp"

using namespace intentguide;
using namespace intentguide::intent;

namespace {
void checkModel(const char* file, features::FeatureMode mode) {
  const std::string path = std::string(INTENTGUIDE_MODEL_DIR) + "/" + file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path << " (bash scripts/train_default_models.sh)";
  const IntentModel m = loadModel(path);
  EXPECT_EQ(m.feature_mode, mode);
  EXPECT_EQ(m.window, 40);
  EXPECT_EQ(m.network->multiplyAdds(40, 7), 19831140) << "the thesis architecture";
  // Held-out: seeds 9000+ are never used for training data (scripts/train_default_models.sh).
  std::vector<Trial> trials = intentguide::testing_support::simulatedTrials("training", "expert", 8, 9000);
  if (mode == features::FeatureMode::Heading)
    for (auto& t : trials) {
      t.has_orientation = false;
      t.ee_orientation.clear();
    }
  LstmPredictor lstm(m, 8);
  auto nearest = makeNearest();
  const double a = evaluateMethod(lstm, trials).tpr_pooled;
  const double b = evaluateMethod(*nearest, trials).tpr_pooled;
  EXPECT_GT(a, b + 0.1) << file << ": lstm " << a << " vs nearest " << b;
  EXPECT_GT(a, 0.75) << file;
}
}  // namespace

TEST(ShippedModels, EeAxisModelLoadsAndBeatsNearestOnHeldOutTrials) {
  checkModel("intent_ee_axis.igm", features::FeatureMode::EeAxis);
}
TEST(ShippedModels, HeadingModelLoadsAndBeatsNearestOnHeldOutTrials) {
  checkModel("intent_heading.igm", features::FeatureMode::Heading);
}

// The baseline `trajectron` runs this file by default (evaluate, plot, intent.method): found as
// the LSTMs are, with the architecture of intent/trajectron.hpp, and it reads where held-out
// reaches end, with orientation or without (it reads positions only).
TEST(ShippedModels, TrajectronModelIsFoundAndBeatsNearestOnHeldOutTrials) {
  const std::string path = shippedTrajectronModel();
  EXPECT_EQ(std::filesystem::path(path), std::filesystem::path(INTENTGUIDE_MODEL_DIR) / "trajectron.igm");
  const TrajectronModel m = loadTrajectron(path);
  EXPECT_EQ(m.config.history, 8);
  EXPECT_EQ(m.config.components, 5);
  EXPECT_DOUBLE_EQ(m.config.dt, 0.1);
  MethodOptions mo;
  mo.trajectron = &m;
  mo.max_objects = 8;
  auto trajectron = makeMethod("trajectron", mo);
  auto nearest = makeNearest();
  const std::vector<Trial> trials = intentguide::testing_support::simulatedTrials("training", "expert", 8, 9000);
  const double a = evaluateMethod(*trajectron, trials).tpr_pooled;
  const double b = evaluateMethod(*nearest, trials).tpr_pooled;
  EXPECT_GT(a, b + 0.1) << "trajectron " << a << " vs nearest " << b;
  EXPECT_GT(a, 0.75);
}
