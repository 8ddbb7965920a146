#pragma once
// A trajectron-shaped network whose head ignores its input: LSTM(9 → 4) with small fixed
// weights, then Dense(4 → components·7) with a zero kernel, so the endpoint mixture is the
// head's bias: component 0 (logit 0) at `mean` (endpoint_scale units), σ e^`log_sigma`; the
// others at logit −20. For tests of the predictor around the network.
#include <Eigen/Core>
#include <memory>

#include "intentguide/intent/trajectron.hpp"

namespace intentguide::intent::testing_support {

inline TrajectronModel constantTrajectron(const Eigen::Vector3d& mean, float log_sigma = -1.0f, TrajectronConfig config = {}) {
  constexpr int kUnits = 4;
  LstmLayer l;
  l.input = kTrajectronStateFeatures;
  l.units = kUnits;
  l.kernel.assign(static_cast<std::size_t>(l.input * 4 * kUnits), 0.01f);
  l.recurrent.assign(static_cast<std::size_t>(kUnits * 4 * kUnits), 0.01f);
  l.bias.assign(static_cast<std::size_t>(4 * kUnits), 0.0f);
  DenseLayer d;
  d.input = kUnits;
  d.units = config.components * kTrajectronComponentOutputs;
  d.kernel.assign(static_cast<std::size_t>(d.input * d.units), 0.0f);
  d.bias.assign(static_cast<std::size_t>(d.units), 0.0f);
  for (int k = 0; k < config.components; ++k) {
    float* b = d.bias.data() + static_cast<std::ptrdiff_t>(k) * kTrajectronComponentOutputs;
    b[0] = k == 0 ? 0.0f : -20.0f;
    for (int j = 0; j < 3; ++j) {
      b[1 + j] = static_cast<float>(mean[j]);
      b[4 + j] = log_sigma;
    }
  }
  return {std::make_shared<const Network>(kTrajectronStateFeatures, std::vector<Layer>{l, d}), config, {}};
}

}  // namespace intentguide::intent::testing_support
