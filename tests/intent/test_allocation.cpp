// Proves the hot paths allocate nothing: a counting global operator new.
#include <gtest/gtest.h>

#include "../support/counting_allocator.hpp"
#include "intentguide/features/features.hpp"
#include "intentguide/intent/engine.hpp"
#include "intentguide/intent/predictor.hpp"
#include "reference_lstm.hpp"

using namespace intentguide;
using namespace intentguide::intent;

TEST(Allocation, TenThousandPredictionsAllocateNothing) {
  Rng rng(3);
  auto net = std::make_shared<const Network>(intent::testing_support::thesisNetwork(rng, 2));
  InferenceEngine engine(net, 7, 40);
  features::FeatureExtractor fx({}, 7);
  features::WindowBuffer window(40, 7);
  std::vector<Eigen::Vector3d> objects(7, Eigen::Vector3d(0.5, 0.1, 0.05));
  std::vector<float> frame(14), in(7 * 40 * 2), out(7);
  const float mean[2] = {0.4f, 1.0f}, sd[2] = {0.2f, 0.5f};
  const long before = intentguide::testing_support::allocations();
  for (int i = 0; i < 10000; ++i) {
    Eigen::Vector3d ee(0.3 + 1e-5 * i, 0.1, 0.3);
    fx.update(ee, Eigen::Quaterniond::Identity(), objects.data(), 7, frame.data());
    window.push(frame.data(), 7);
    if (!window.full()) continue;
    window.read(in.data(), mean, sd);
    ASSERT_EQ(engine.forward(in.data(), 7, 40, out.data()), EngineStatus::Ok);
  }
  EXPECT_EQ(intentguide::testing_support::allocations() - before, 0);
  EXPECT_GT(out[0], 0.0f);
}

TEST(Allocation, BaselineUpdatesAllocateNothingAfterReset) {
  std::vector<Eigen::Vector3d> objects(7, Eigen::Vector3d(0.5, 0.1, 0.05));
  for (auto make :
       {+[] { return makeBayes(); }, +[] { return makeHmm(); }, +[] { return makeClosing(); }, +[] { return makeNearest(); }}) {
    auto p = make();
    p->reset(7);
    double probs[7];
    const long before = intentguide::testing_support::allocations();
    for (int i = 0; i < 10000; ++i) {
      Sample s;
      s.ee = Eigen::Vector3d(0.3 + 1e-5 * i, 0.1, 0.3);
      s.objects = objects.data();
      s.count = 7;
      p->update(s, probs);
    }
    EXPECT_EQ(intentguide::testing_support::allocations() - before, 0) << p->name();
  }
}
