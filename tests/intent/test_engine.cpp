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

// Streaming: the Keras oracle again, one step at a time with the state carried in the engine.
TEST(EngineStreaming, StepByStepMatchesTheKerasOracleOverAll1000Steps) {
  const auto x = loadTxt("input.txt");
  const auto expected = loadTxt("output.txt");
  LstmLayer l{10,
              100,
              toFloat(loadTxt("lstm_weights.txt")),
              toFloat(loadTxt("lstm_recurrent.txt")),
              toFloat(loadTxt("lstm_bias.txt")),
              Activation::Tanh,
              Activation::HardSigmoid,
              true};
  InferenceEngine engine(std::make_shared<const Network>(10, std::vector<Layer>{l}), 1, 1);
  const std::vector<float> in = toFloat(x);
  std::vector<float> out(100);
  double worst = 0;
  for (int t = 0; t < 1000; ++t) {
    ASSERT_EQ(engine.step(in.data() + t * 10, 1, out.data()), EngineStatus::Ok);
    for (int j = 0; j < 100; ++j)
      worst = std::max(worst, std::abs(out[static_cast<std::size_t>(j)] - expected[static_cast<std::size_t>(t * 100 + j)]));
  }
  EXPECT_LT(worst, 1e-5) << "max |streamed engine - keras| over 1000 steps x 100 units";
}

// Each slot carries its own sequence: t steps equal one windowed forward over those t samples,
// and resetState restarts one slot without touching the others.
TEST(EngineStreaming, SlotsCarryTheirOwnStateAndResetRestartsOne) {
  Rng rng(31);
  const Network net = testing_support::thesisNetwork(rng, 2);
  auto windowed = std::make_shared<const Network>(net);
  std::vector<Layer> layers = net.layers();
  std::get<LstmLayer>(layers[1]).return_sequences = true;  // the streaming model's per-sample output
  InferenceEngine stream(std::make_shared<const Network>(2, layers), 5, 1);
  InferenceEngine window(windowed, 5, 60);
  const int batch = 5, T = 60;
  std::vector<float> seq(static_cast<std::size_t>(batch * T * 2));  // [n][t][2]
  for (auto& v : seq) v = static_cast<float>(rng.uniform(-1.5, 1.5));
  std::vector<float> frame(batch * 2), out(batch), ref(batch);
  for (int t = 0; t < T; ++t) {
    for (int n = 0; n < batch; ++n) std::copy_n(seq.data() + (n * T + t) * 2, 2, frame.data() + n * 2);
    ASSERT_EQ(stream.step(frame.data(), batch, out.data()), EngineStatus::Ok);
    if (t == 0 || t == 19 || t == T - 1) {
      // windowed forward over samples 0..t of every sequence
      std::vector<float> prefix(static_cast<std::size_t>(batch * (t + 1) * 2));
      for (int n = 0; n < batch; ++n) std::copy_n(seq.data() + n * T * 2, (t + 1) * 2, prefix.data() + n * (t + 1) * 2);
      ASSERT_EQ(window.forward(prefix.data(), batch, t + 1, ref.data()), EngineStatus::Ok);
      for (int n = 0; n < batch; ++n)
        EXPECT_NEAR(out[static_cast<std::size_t>(n)], ref[static_cast<std::size_t>(n)], 1e-5) << "t " << t << " slot " << n;
    }
  }
  // Restart slot 2 only and feed it sample 0 again: it gives step 0's output; slot 0 goes on.
  stream.resetState(2);
  for (int n = 0; n < batch; ++n) std::copy_n(seq.data() + (n * T) * 2, 2, frame.data() + n * 2);
  ASSERT_EQ(stream.step(frame.data(), batch, out.data()), EngineStatus::Ok);
  std::vector<float> first(2 * batch);
  for (int n = 0; n < batch; ++n) std::copy_n(seq.data() + n * T * 2, 2, first.data() + n * 2);
  ASSERT_EQ(window.forward(first.data(), batch, 1, ref.data()), EngineStatus::Ok);
  EXPECT_NEAR(out[2], ref[2], 1e-5);
  EXPECT_GT(std::abs(out[0] - ref[0]), 1e-4);  // slot 0 still carries 60 samples of history
  EXPECT_EQ(stream.step(frame.data(), 6, out.data()), EngineStatus::BadBatch);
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
