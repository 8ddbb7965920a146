#include "intentguide/intent/network.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>

namespace intentguide::intent {

const char* toString(Activation a) noexcept {
  switch (a) {
    case Activation::Linear: return "linear";
    case Activation::Tanh: return "tanh";
    case Activation::Sigmoid: return "sigmoid";
    case Activation::HardSigmoid: return "hard_sigmoid";
    case Activation::Relu: return "relu";
    case Activation::Softmax: return "softmax";
  }
  return "?";
}

Activation activationFromString(const std::string& name) {
  for (Activation a : {Activation::Linear, Activation::Tanh, Activation::Sigmoid, Activation::HardSigmoid, Activation::Relu,
                       Activation::Softmax})
    if (name == toString(a)) return a;
  throw std::invalid_argument(
      fmt::format("unsupported activation '{}' (supported: linear, tanh, sigmoid, hard_sigmoid, relu, softmax)", name));
}

Network::Network(int input_size, std::vector<Layer> layers) : input_size_(input_size), layers_(std::move(layers)) {
  if (input_size <= 0) throw std::invalid_argument("network: input size must be positive");
  if (layers_.empty()) throw std::invalid_argument("network: no layers");
  int width = input_size;
  max_width_ = input_size;
  auto check = [](std::size_t got, std::size_t want, std::size_t i, const char* what) {
    if (got != want)
      throw std::invalid_argument(fmt::format("network: layer {} {} has {} values, expected {}", i, what, got, want));
  };
  for (std::size_t i = 0; i < layers_.size(); ++i) {
    if (auto* l = std::get_if<LstmLayer>(&layers_[i])) {
      if (l->input != width)
        throw std::invalid_argument(
            fmt::format("network: layer {} (LSTM) expects {} inputs, previous layer gives {}", i, l->input, width));
      if (l->units <= 0) throw std::invalid_argument(fmt::format("network: layer {} (LSTM) has no units", i));
      const auto g = 4 * static_cast<std::size_t>(l->units);
      check(l->kernel.size(), static_cast<std::size_t>(l->input) * g, i, "LSTM kernel");
      check(l->recurrent.size(), static_cast<std::size_t>(l->units) * g, i, "LSTM recurrent kernel");
      check(l->bias.size(), g, i, "LSTM bias");
      if (l->activation == Activation::Softmax || l->recurrent_activation == Activation::Softmax)
        throw std::invalid_argument(fmt::format("network: layer {} (LSTM) cannot use softmax inside the cell", i));
      width = l->units;
      max_width_ = std::max(max_width_, 4 * l->units);
    } else if (auto* d = std::get_if<DenseLayer>(&layers_[i])) {
      if (d->input != width)
        throw std::invalid_argument(
            fmt::format("network: layer {} (Dense) expects {} inputs, previous layer gives {}", i, d->input, width));
      if (d->units <= 0) throw std::invalid_argument(fmt::format("network: layer {} (Dense) has no units", i));
      check(d->kernel.size(), static_cast<std::size_t>(d->input) * static_cast<std::size_t>(d->units), i, "Dense kernel");
      check(d->bias.size(), static_cast<std::size_t>(d->units), i, "Dense bias");
      width = d->units;
      max_width_ = std::max(max_width_, width);
    }
  }
  output_size_ = width;
}

int Network::outputSteps(int window) const noexcept {
  int steps = window;
  for (const auto& l : layers_)
    if (const auto* lstm = std::get_if<LstmLayer>(&l); lstm && !lstm->return_sequences) steps = 1;
  return steps;
}

std::int64_t Network::multiplyAdds(int window, int batch) const noexcept {
  std::int64_t macs = 0;
  std::int64_t steps = window;
  for (const auto& l : layers_) {
    if (const auto* lstm = std::get_if<LstmLayer>(&l)) {
      macs += steps * 4LL * lstm->units * (lstm->input + lstm->units);
      if (!lstm->return_sequences) steps = 1;
    } else if (const auto* d = std::get_if<DenseLayer>(&l)) {
      macs += steps * static_cast<std::int64_t>(d->input) * d->units;
    }
  }
  return macs * batch;
}

namespace {
std::vector<float> randomWeights(Rng& rng, std::size_t n, double scale) {
  std::vector<float> w(n);
  for (auto& v : w) v = static_cast<float>(rng.uniform(-scale, scale));
  return w;
}
}  // namespace

Network randomThesisNetwork(Rng& rng, int features) {
  const auto f = static_cast<std::size_t>(features);
  LstmLayer a{features,
              100,
              randomWeights(rng, f * 400, 0.3),
              randomWeights(rng, 100 * 400, 0.1),
              randomWeights(rng, 400, 0.1),
              Activation::Tanh,
              Activation::Sigmoid,
              true};
  LstmLayer b{100,
              50,
              randomWeights(rng, 100 * 200, 0.1),
              randomWeights(rng, 50 * 200, 0.1),
              randomWeights(rng, 200, 0.1),
              Activation::Tanh,
              Activation::Sigmoid,
              false};
  DenseLayer c{50, 20, randomWeights(rng, 50 * 20, 0.3), randomWeights(rng, 20, 0.1), Activation::Tanh};
  DenseLayer d{20, 1, randomWeights(rng, 20, 0.5), randomWeights(rng, 1, 0.1), Activation::Sigmoid};
  return Network(features, {a, b, c, d});
}

}  // namespace intentguide::intent
