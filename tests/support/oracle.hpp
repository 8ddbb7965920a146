#pragma once
// A predictor always certain of one object: isolates what is tested (the field, the closed
// loop) from the prediction.
#include <string>

#include "intentguide/intent/predictor.hpp"

namespace intentguide::testing_support {

class Oracle final : public intent::Predictor {
 public:
  explicit Oracle(int goal) : goal_(goal) {}
  [[nodiscard]] std::string name() const override { return "oracle"; }
  void reset(int n) override { n_ = n; }
  bool update(const intent::Sample&, double* probs) noexcept override {
    for (int k = 0; k < n_; ++k) probs[k] = k == goal_ ? 1.0 : 0.0;
    return true;
  }

 private:
  int goal_, n_{1};
};

}  // namespace intentguide::testing_support
