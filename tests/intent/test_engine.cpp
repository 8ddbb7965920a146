#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "intentguide/core/rng.hpp"
#include "intentguide/intent/engine.hpp"
#include "reference_lstm.hpp"

using namespace intentguide;
using namespace intentguide::intent;

namespace {

std::vector<double> loadTxt(const std::string& name) {
  std::ifstream in(std::string(INTENTGUIDE_SHARED_DATA) + "/keras/kohlsdorf_lstm_oracle/" + name);
  EXPECT_TRUE(in) << name;
  std::vector<double> v;
  double x;
  while (in >> x) v.push_back(x);
  return v;
}

std::vector<float> toFloat(const std::vector<double>& v) { return {v.begin(), v.end()}; }

}  // namespace

// Keras-computed outputs of an untrained LSTM(100, hard_sigmoid) over 1000 steps.
TEST(EngineGolden, MatchesTheKerasOracleOverAll1000Steps) {
  const auto x = loadTxt("input.txt");
  const auto kernel = loadTxt("lstm_weights.txt");
  const auto rec = loadTxt("lstm_recurrent.txt");
  const auto bias = loadTxt("lstm_bias.txt");
  const auto expected = loadTxt("output.txt");
  ASSERT_EQ(x.size(), 10000u);
  ASSERT_EQ(expected.size(), 100000u);
  LstmLayer l{10, 100, toFloat(kernel), toFloat(rec), toFloat(bias), Activation::Tanh, Activation::HardSigmoid, true};
  auto net = std::make_shared<const Network>(10, std::vector<Layer>{l});
  InferenceEngine engine(net, 1, 1000);
  std::vector<float> in = toFloat(x), out(100000);
  ASSERT_EQ(engine.forward(in.data(), 1, 1000, out.data()), EngineStatus::Ok);
  double worst = 0;
  for (std::size_t i = 0; i < out.size(); ++i) worst = std::max(worst, std::abs(out[i] - expected[i]));
  EXPECT_LT(worst, 1e-5) << "max |engine - keras| over 1000 steps x 100 units";
  // The recurrent activation matters: sigmoid misses the oracle by far more (data README: 0.05).
  l.recurrent_activation = Activation::Sigmoid;
  InferenceEngine wrong(std::make_shared<const Network>(10, std::vector<Layer>{l}), 1, 1000);
  wrong.forward(in.data(), 1, 1000, out.data());
  double miss = 0;
  for (std::size_t i = 0; i < out.size(); ++i) miss = std::max(miss, std::abs(out[i] - expected[i]));
  EXPECT_GT(miss, 0.01);
}

// The thesis network on random weights: batched engine vs an independent float64 loop.
TEST(EngineBatched, ThesisNetworkMatchesFloat64ReferenceForEveryBatchSize) {
  Rng rng(12);
  const Network net = testing_support::thesisNetwork(rng, 2);
  auto shared = std::make_shared<const Network>(net);
  InferenceEngine engine(shared, 9, 40);
  for (int batch : {1, 2, 3, 4, 5, 7, 9}) {
    std::vector<float> in(static_cast<std::size_t>(batch) * 40 * 2);
    for (auto& v : in) v = static_cast<float>(rng.uniform(-1.5, 1.5));
    std::vector<float> out(static_cast<std::size_t>(batch));
    ASSERT_EQ(engine.forward(in.data(), batch, 40, out.data()), EngineStatus::Ok);
    for (int n = 0; n < batch; ++n) {
      const std::vector<double> ref = testing_support::referenceForward(net, in.data() + n * 80, 40);
      ASSERT_EQ(ref.size(), 1u);
      EXPECT_NEAR(out[static_cast<std::size_t>(n)], ref[0], 2e-6) << "batch " << batch << " item " << n;
    }
  }
  std::vector<float> in(80), out(1);
  EXPECT_EQ(engine.forward(in.data(), 0, 40, out.data()), EngineStatus::BadBatch);
  EXPECT_EQ(engine.forward(in.data(), 10, 40, out.data()), EngineStatus::BadBatch);
  EXPECT_EQ(engine.forward(in.data(), 1, 41, out.data()), EngineStatus::BadWindow);
}

TEST(Network, RejectsMismatchedShapesWithTheLayerNamed) {
  LstmLayer l{3, 4, std::vector<float>(3 * 16), std::vector<float>(4 * 16), std::vector<float>(16)};
  DenseLayer d{5, 1, std::vector<float>(5), std::vector<float>(1)};
  try {
    Network n(3, {l, d});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("layer 1 (Dense) expects 5 inputs, previous layer gives 4"), std::string::npos)
        << e.what();
  }
  l.bias.resize(15);
  EXPECT_THROW(Network(3, {l}), std::invalid_argument);
  EXPECT_THROW((void)activationFromString("swish"), std::invalid_argument);
}

TEST(Network, CountsMultiplyAddsOfTheThesisNetwork) {
  Rng rng(1);
  const Network net = testing_support::thesisNetwork(rng, 2);
  // DESIGN.md: 7 objects x 40 samples = 19.83 M multiply-adds; one streaming step 71,820.
  EXPECT_EQ(net.multiplyAdds(40, 7), 7 * (40 * (4 * 100 * 102 + 4 * 50 * 150) + 50 * 20 + 20));
  EXPECT_EQ(net.multiplyAdds(1, 1), 71820);
}
