// Proves the hot paths allocate nothing: a counting global operator new.
#include <gtest/gtest.h>

#include "../support/counting_allocator.hpp"
#include "intentguide/features/features.hpp"
#include "intentguide/intent/engine.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/predictor.hpp"
#include "reference_lstm.hpp"
#include "trajectron_network.hpp"

using namespace intentguide;
using namespace intentguide::intent;

// A thousand windowed forwards (7 objects, window 40): each is the whole steady-state path.
TEST(Allocation, AThousandPredictionsAllocateNothing) {
  Rng rng(3);
  auto net = std::make_shared<const Network>(intent::testing_support::thesisNetwork(rng, 2));
  InferenceEngine engine(net, 7, 40);
  features::FeatureExtractor fx({}, 7);
  features::WindowBuffer window(40, 7);
  std::vector<Eigen::Vector3d> objects(7, Eigen::Vector3d(0.5, 0.1, 0.05));
  std::vector<float> frame(14), in(7 * 40 * 2), out(7);
  const float mean[2] = {0.4f, 1.0f}, sd[2] = {0.2f, 0.5f};
  const long before = intentguide::testing_support::allocations();
  for (int i = 0; i < 1000; ++i) {
    Eigen::Vector3d ee(0.3 + 1e-4 * i, 0.1, 0.3);
    fx.update(ee, Eigen::Quaterniond::Identity(), objects.data(), 7, frame.data());
    window.push(frame.data(), 7);
    if (!window.full()) continue;
    window.read(in.data(), mean, sd);
    ASSERT_EQ(engine.forward(in.data(), 7, 40, out.data()), EngineStatus::Ok);
  }
  EXPECT_EQ(intentguide::testing_support::allocations() - before, 0);
  EXPECT_GT(out[0], 0.0f);
}

// The streaming model through the predictor: one engine step per sample, state carried per object.
TEST(Allocation, TenThousandStreamingPredictionsAllocateNothing) {
  Rng rng(4);
  std::vector<Layer> layers = intent::testing_support::thesisNetwork(rng, 2).layers();
  std::get<LstmLayer>(layers[1]).return_sequences = true;
  IntentModel model;
  model.network = std::make_shared<const Network>(2, layers);
  model.streaming = true;
  LstmPredictor p(model, 7);
  EXPECT_EQ(p.name(), "lstm-stream");
  p.reset(7);
  std::vector<Eigen::Vector3d> objects(7);
  for (int k = 0; k < 7; ++k) objects[static_cast<std::size_t>(k)] = Eigen::Vector3d(0.5, -0.3 + 0.1 * k, 0.05);
  double probs[7];
  int predicted = 0;
  const long before = intentguide::testing_support::allocations();
  for (int i = 0; i < 10000; ++i) {
    Sample s;
    s.ee = Eigen::Vector3d(0.3 + 1e-5 * i, 0.1, 0.3);
    s.objects = objects.data();
    s.count = 7;
    predicted += p.update(s, probs);
  }
  EXPECT_EQ(intentguide::testing_support::allocations() - before, 0);
  EXPECT_EQ(predicted, 10000 - 39);  // from the warm-up (window 40) on
  double sum = 0;
  for (double v : probs) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-9);
  EXPECT_NE(probs[0], probs[6]);  // the objects differ, so do their scores
}

TEST(Allocation, BaselineUpdatesAllocateNothingAfterReset) {
  std::vector<Eigen::Vector3d> objects(7, Eigen::Vector3d(0.5, 0.1, 0.05));
  for (auto make : {+[] { return makeBayes(); }, +[] { return makeJavdani(); }, +[] { return makeHmm(); },
                    +[] { return makeClosing(); }, +[] { return makeNearest(); }}) {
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

// The shipped method, the goal filter and the low-passed product of experts (fusion-lstm's
// combiner), 7 objects, position only then with orientation: nothing allocated after reset.
TEST(Allocation, FusionGoalFilterAndProductAllocateNothing) {
  auto fusion = makeFusion();
  auto filtered = makeGoalFilter(makeHeading(), {}, 7);
  auto product = makeProduct(makeFusion(), makeHeading(), 0.5, 7, 0.3);
  fusion->reset(7);
  filtered->reset(7);
  product->reset(7);
  std::vector<Eigen::Vector3d> objects(7);
  for (int k = 0; k < 7; ++k) objects[static_cast<std::size_t>(k)] = Eigen::Vector3d(0.5, -0.3 + 0.1 * k, 0.05);
  double probs[7];
  const long before = intentguide::testing_support::allocations();
  for (int i = 0; i < 10000; ++i) {
    Sample s;
    s.t = 0.01 * i;
    s.ee = Eigen::Vector3d(0.2 + 3e-5 * i, 0.1 * std::sin(1e-3 * i), 0.3);
    s.has_rotation = i >= 100;  // position only first: fusion's tool-point hypotheses split at the first orientation
    s.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(1e-4 * i, Eigen::Vector3d::UnitY()));
    s.objects = objects.data();
    s.count = 7;
    ASSERT_TRUE(fusion->update(s, probs));
    (void)filtered->update(s, probs);
    ASSERT_TRUE(product->update(s, probs));
  }
  EXPECT_EQ(intentguide::testing_support::allocations() - before, 0);
}

// The Robot Trajectron-style baseline: history ring, network forward and goal densities, 7
// objects at 100 Hz, ready from 0.3 s on: nothing allocated after reset.
TEST(Allocation, TrajectronUpdatesAllocateNothingAfterReset) {
  auto p = makeTrajectron(intentguide::intent::testing_support::constantTrajectron(Eigen::Vector3d(0.3, 0.1, 0.0)), 7);
  p->reset(7);
  std::vector<Eigen::Vector3d> objects(7);
  for (int k = 0; k < 7; ++k) objects[static_cast<std::size_t>(k)] = Eigen::Vector3d(0.5, -0.3 + 0.1 * k, 0.05);
  double probs[7];
  int ready = 0;
  const long before = intentguide::testing_support::allocations();
  for (int i = 0; i < 3000; ++i) {
    Sample s;
    s.t = 0.01 * i;
    s.ee = Eigen::Vector3d(0.3 + 1e-4 * i, 0.1, 0.3);
    s.objects = objects.data();
    s.count = 7;
    ready += p->update(s, probs) ? 1 : 0;
  }
  EXPECT_EQ(intentguide::testing_support::allocations() - before, 0);
  EXPECT_EQ(ready, 3000 - 30);
}
