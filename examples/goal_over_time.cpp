// Runs the shipped LSTM model and the shipped fusion filter on a trial file and prints the
// predicted goal over time, as a user would in their own program.
//
//   goal_over_time TRIAL.csv [MODEL.igm]
//
// Without MODEL the shipped model for the trial's input is used (EE-axis model when the
// trial has orientation columns, heading model otherwise; see intent::shippedModel).
#include <intentguide/core/trial.hpp>
#include <intentguide/intent/lstm_predictor.hpp>
#include <intentguide/intent/methods.hpp>
#include <intentguide/intent/model_file.hpp>
#include <intentguide/intent/predictor.hpp>
#include <intentguide/version.hpp>

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

namespace ig = intentguide;

int main(int argc, char** argv) {
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: %s TRIAL.csv [MODEL.igm]\n", argv[0]);
    return 2;
  }
  try {
    const ig::Trial recorded = ig::readTrialCsv(argv[1]);
    const std::string model_path = argc == 3 ? argv[2] : ig::intent::shippedModel(recorded.has_orientation);
    ig::intent::IntentModel model = ig::intent::loadModel(model_path);
    // Predictors are fed one sample at a time at the model's rate (100 Hz), causally.
    const ig::Trial trial = ig::resampleTrial(recorded, model.rate);

    ig::intent::LstmPredictor lstm(std::move(model));
    const auto fusion = ig::intent::makeFusion();
    const int n = trial.num_objects;
    lstm.reset(n);
    fusion->reset(n);
    ig::intent::GoalEstimator lstm_goal(ig::intent::kRuntimeGoalEstimate), fusion_goal(ig::intent::kRuntimeGoalEstimate);
    std::vector<double> p_lstm(static_cast<std::size_t>(n)), p_fusion(static_cast<std::size_t>(n));
    std::vector<Eigen::Vector3d> objects(static_cast<std::size_t>(n));

    std::printf("intentguide %s, %s: %d objects, %zu samples at %.0f Hz, model %s\n", INTENTGUIDE_VERSION_STRING, argv[1], n,
                trial.rows(), lstm.model().rate, model_path.c_str());
    std::printf("%8s %6s %12s %14s\n", "t [s]", "true", "lstm (p)", "fusion (p)");
    for (std::size_t row = 0; row < trial.rows(); ++row) {
      for (int k = 0; k < n; ++k) objects[static_cast<std::size_t>(k)] = trial.object(row, k);
      ig::intent::Sample s;
      s.t = trial.t[row];
      s.ee = trial.ee_position[row];
      s.has_rotation = trial.has_orientation;
      if (trial.has_orientation) s.rotation = trial.ee_orientation[row];
      s.objects = objects.data();
      s.count = n;
      const bool lstm_ready = lstm.update(s, p_lstm.data());
      fusion->update(s, p_fusion.data());
      const int gl = lstm_ready ? lstm_goal.update(p_lstm.data(), n) : -1;
      const int gf = fusion_goal.update(p_fusion.data(), n);
      if (row % 25 == 0 || row + 1 == trial.rows()) {  // every 0.25 s at 100 Hz
        const auto p = [](const std::vector<double>& v, int g) { return g >= 0 ? v[static_cast<std::size_t>(g)] : 0.0; };
        std::printf("%8.2f %6d %6d (%.2f) %8d (%.2f)\n", s.t, trial.goal[row], gl, p(p_lstm, gl), gf, p(p_fusion, gf));
      }
    }
    std::printf("goal switches: lstm %d, fusion %d\n", lstm_goal.switches(), fusion_goal.switches());
    if (trial.rows() > 0)
      std::printf("final goal: true %d, lstm %d, fusion %d\n", trial.goal.back(), lstm_goal.goal(), fusion_goal.goal());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "goal_over_time: %s\n", e.what());
    return 1;
  }
  return 0;
}
