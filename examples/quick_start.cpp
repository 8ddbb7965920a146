// Which object is the operator reaching for? The shipped intent method (fusion), fed a trial
// file sample by sample as a controller feeds it live. Build: see examples/CMakeLists.txt.
#include <intentguide/core/trial.hpp>
#include <intentguide/intent/predictor.hpp>

#include <cstdio>
#include <exception>
#include <vector>

int main(int argc, char** argv) try {
  namespace ig = intentguide;
  if (argc != 2) return std::fprintf(stderr, "usage: quick_start TRIAL.csv\n"), 2;
  const ig::Trial trial = ig::resampleTrial(ig::readTrialCsv(argv[1]), 100.0);  // 100 Hz samples
  const int n = trial.num_objects;
  const auto predictor = ig::intent::makeFusion();
  predictor->reset(n);
  ig::intent::GoalEstimator estimate(ig::intent::kRuntimeGoalEstimate);  // cap 0.99, hysteresis 0.1
  std::vector<double> p(static_cast<std::size_t>(n));
  std::vector<Eigen::Vector3d> objects(static_cast<std::size_t>(n));
  for (std::size_t row = 0; row < trial.rows(); ++row) {
    for (int k = 0; k < n; ++k) objects[static_cast<std::size_t>(k)] = trial.object(row, k);
    const Eigen::Quaterniond q = trial.has_orientation ? trial.ee_orientation[row] : Eigen::Quaterniond::Identity();
    const ig::intent::Sample s{trial.t[row], trial.ee_position[row], q, trial.has_orientation, objects.data(), n};
    predictor->update(s, p.data());  // real-time safe: no allocation, no exception
    const int goal = estimate.update(p.data(), n);
    if (row % 50 == 0 || row + 1 == trial.rows())
      std::printf("t %5.2f s  goal %d  p %.2f  (true %d)\n", s.t, goal, goal < 0 ? 0.0 : p[static_cast<std::size_t>(goal)],
                  trial.goal[row]);
  }
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "quick_start: %s\n", e.what());
  return 1;
}
