#pragma once
// An independent float64 reference for tests: a plain, unbatched, unoptimised forward.
#include <cmath>
#include <vector>

#include "intentguide/core/rng.hpp"
#include "intentguide/intent/network.hpp"

namespace intentguide::intent::testing_support {

inline double act(Activation a, double v) {
  switch (a) {
    case Activation::Linear: return v;
    case Activation::Tanh: return std::tanh(v);
    case Activation::Sigmoid: return 1.0 / (1.0 + std::exp(-v));
    case Activation::HardSigmoid: return std::min(1.0, std::max(0.0, 0.2 * v + 0.5));
    case Activation::Relu: return v > 0 ? v : 0;
    case Activation::Softmax: return v;
  }
  return v;
}

inline void actVec(Activation a, std::vector<double>& v) {
  if (a == Activation::Softmax) {
    double mx = v[0], s = 0;
    for (double x : v) mx = std::max(mx, x);
    for (double& x : v) s += (x = std::exp(x - mx));
    for (double& x : v) x /= s;
    return;
  }
  for (double& x : v) x = act(a, x);
}

/// x: [window][input]; returns the flattened [steps][output].
inline std::vector<double> referenceForward(const Network& net, const float* x, int window) {
  std::vector<std::vector<double>> seq(static_cast<std::size_t>(window));
  for (int t = 0; t < window; ++t)
    seq[static_cast<std::size_t>(t)].assign(x + t * net.inputSize(), x + (t + 1) * net.inputSize());
  for (const auto& layer : net.layers()) {
    std::vector<std::vector<double>> out;
    if (const auto* l = std::get_if<LstmLayer>(&layer)) {
      const int u = l->units;
      std::vector<double> h(static_cast<std::size_t>(u), 0.0), c(static_cast<std::size_t>(u), 0.0);
      for (const auto& xt : seq) {
        std::vector<double> z(l->bias.begin(), l->bias.end());
        for (int j = 0; j < 4 * u; ++j) {
          for (int k = 0; k < l->input; ++k)
            z[static_cast<std::size_t>(j)] +=
                xt[static_cast<std::size_t>(k)] * l->kernel[static_cast<std::size_t>(k * 4 * u + j)];
          for (int k = 0; k < u; ++k)
            z[static_cast<std::size_t>(j)] +=
                h[static_cast<std::size_t>(k)] * l->recurrent[static_cast<std::size_t>(k * 4 * u + j)];
        }
        for (int j = 0; j < u; ++j) {
          const auto J = static_cast<std::size_t>(j), U = static_cast<std::size_t>(u);
          const double i = act(l->recurrent_activation, z[J]), f = act(l->recurrent_activation, z[U + J]);
          const double g = act(l->activation, z[2 * U + J]), o = act(l->recurrent_activation, z[3 * U + J]);
          c[J] = f * c[J] + i * g;
          h[J] = o * act(l->activation, c[J]);
        }
        if (l->return_sequences) out.push_back(h);
      }
      if (!l->return_sequences) out.push_back(h);
    } else if (const auto* d = std::get_if<DenseLayer>(&layer)) {
      for (const auto& xt : seq) {
        std::vector<double> y(d->bias.begin(), d->bias.end());
        for (int j = 0; j < d->units; ++j)
          for (int k = 0; k < d->input; ++k)
            y[static_cast<std::size_t>(j)] +=
                xt[static_cast<std::size_t>(k)] * d->kernel[static_cast<std::size_t>(k * d->units + j)];
        actVec(d->activation, y);
        out.push_back(y);
      }
    } else {
      out = seq;
      for (auto& v : out) actVec(std::get<ActivationLayer>(layer).activation, v);
    }
    seq = std::move(out);
  }
  std::vector<double> flat;
  for (const auto& v : seq) flat.insert(flat.end(), v.begin(), v.end());
  return flat;
}

/// The thesis architecture with random weights (see intent::randomThesisNetwork).
inline Network thesisNetwork(Rng& rng, int features) { return randomThesisNetwork(rng, features); }

}  // namespace intentguide::intent::testing_support
