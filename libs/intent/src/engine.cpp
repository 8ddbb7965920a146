#include "intentguide/intent/engine.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace intentguide::intent {
namespace {

#if defined(__AVX512F__)
constexpr int kRowBlock = 64;
#elif defined(__AVX2__)
constexpr int kRowBlock = 32;
#else
constexpr int kRowBlock = 16;
#endif
constexpr int kColBlock = 4;

int padRows(int m) { return (m + kRowBlock - 1) / kRowBlock * kRowBlock; }

// Z[n][0:m_pad] += Σ_k X[n][k] · W[k][0:m_pad] for n < NB, one row block at a time, with the
// NB × kRowBlock accumulator tile kept in registers.
template <int NB>
inline void gemmTile(const float* __restrict w, int k, int m_pad, const float* __restrict x, int ldx, float* __restrict z,
                     int ldz) noexcept {
  for (int r0 = 0; r0 < m_pad; r0 += kRowBlock) {
    float acc[NB][kRowBlock];
    for (int n = 0; n < NB; ++n)
      for (int i = 0; i < kRowBlock; ++i) acc[n][i] = z[n * ldz + r0 + i];
    for (int kk = 0; kk < k; ++kk) {
      const float* __restrict row = w + static_cast<std::ptrdiff_t>(kk) * m_pad + r0;
      for (int n = 0; n < NB; ++n) {
        const float s = x[n * ldx + kk];
        for (int i = 0; i < kRowBlock; ++i) acc[n][i] += s * row[i];
      }
    }
    for (int n = 0; n < NB; ++n)
      for (int i = 0; i < kRowBlock; ++i) z[n * ldz + r0 + i] = acc[n][i];
  }
}

void gemm(const float* w, int k, int m_pad, const float* x, int ldx, int cols, float* z, int ldz) noexcept {
  int n = 0;
  for (; n + kColBlock <= cols; n += kColBlock) gemmTile<kColBlock>(w, k, m_pad, x + n * ldx, ldx, z + n * ldz, ldz);
  for (; n + 2 <= cols; n += 2) gemmTile<2>(w, k, m_pad, x + n * ldx, ldx, z + n * ldz, ldz);
  for (; n < cols; ++n) gemmTile<1>(w, k, m_pad, x + n * ldx, ldx, z + n * ldz, ldz);
}

inline float sigmoid(float v) noexcept { return 1.0f / (1.0f + std::exp(-v)); }
inline float hardSigmoid(float v) noexcept { return std::clamp(0.2f * v + 0.5f, 0.0f, 1.0f); }

inline float activate(Activation a, float v) noexcept {
  switch (a) {
    case Activation::Linear: return v;
    case Activation::Tanh: return std::tanh(v);
    case Activation::Sigmoid: return sigmoid(v);
    case Activation::HardSigmoid: return hardSigmoid(v);
    case Activation::Relu: return v > 0.0f ? v : 0.0f;
    case Activation::Softmax: return v;  // handled per vector
  }
  return v;
}

void activateVector(Activation a, float* v, int n) noexcept {
  if (a == Activation::Linear) return;
  if (a == Activation::Softmax) {
    float mx = v[0];
    for (int i = 1; i < n; ++i) mx = std::max(mx, v[i]);
    float sum = 0.0f;
    for (int i = 0; i < n; ++i) sum += (v[i] = std::exp(v[i] - mx));
    for (int i = 0; i < n; ++i) v[i] /= sum;
    return;
  }
  for (int i = 0; i < n; ++i) v[i] = activate(a, v[i]);
}

}  // namespace

void enableFlushToZero() noexcept {
#if defined(__SSE__)
  _mm_setcsr(_mm_getcsr() | 0x8040);  // FTZ | DAZ
#endif
}

InferenceEngine::InferenceEngine(std::shared_ptr<const Network> network, int max_batch, int max_window)
    : net_(std::move(network)), max_batch_(max_batch), max_window_(max_window) {
  if (!net_) throw std::invalid_argument("InferenceEngine: no network");
  if (max_batch < 1 || max_window < 1) throw std::invalid_argument("InferenceEngine: max batch and window must be >= 1");
  std::size_t max_k = 1, max_m = 1, max_u = 1;
  for (const auto& layer : net_->layers()) {
    if (const auto* l = std::get_if<LstmLayer>(&layer)) {
      LstmPlan p{l->input, l->units, l->input + l->units, padRows(4 * l->units), {}, {}};
      p.w.assign(static_cast<std::size_t>(p.k) * p.m_pad, 0.0f);
      p.bias.assign(static_cast<std::size_t>(p.m_pad), 0.0f);
      const int m = 4 * l->units;
      for (int r = 0; r < l->input; ++r)
        std::copy_n(l->kernel.data() + static_cast<std::ptrdiff_t>(r) * m, m, p.w.data() + static_cast<std::ptrdiff_t>(r) * p.m_pad);
      for (int r = 0; r < l->units; ++r)
        std::copy_n(l->recurrent.data() + static_cast<std::ptrdiff_t>(r) * m, m,
                    p.w.data() + static_cast<std::ptrdiff_t>(l->input + r) * p.m_pad);
      std::copy(l->bias.begin(), l->bias.end(), p.bias.begin());
      max_k = std::max(max_k, static_cast<std::size_t>(p.k));
      max_m = std::max(max_m, static_cast<std::size_t>(p.m_pad));
      max_u = std::max(max_u, static_cast<std::size_t>(l->units));
      lstm_.push_back(std::move(p));
    } else if (const auto* d = std::get_if<DenseLayer>(&layer)) {
      DensePlan p{d->input, d->units, padRows(d->units), {}, {}};
      p.w.assign(static_cast<std::size_t>(p.input) * p.m_pad, 0.0f);
      p.bias.assign(static_cast<std::size_t>(p.m_pad), 0.0f);
      for (int r = 0; r < d->input; ++r)
        std::copy_n(d->kernel.data() + static_cast<std::ptrdiff_t>(r) * d->units, d->units,
                    p.w.data() + static_cast<std::ptrdiff_t>(r) * p.m_pad);
      std::copy(d->bias.begin(), d->bias.end(), p.bias.begin());
      max_m = std::max(max_m, static_cast<std::size_t>(p.m_pad));
      dense_.push_back(std::move(p));
    }
  }
  const std::size_t width = std::max<std::size_t>(static_cast<std::size_t>(net_->maxWidth()), max_m);
  const std::size_t seq = static_cast<std::size_t>(max_window) * static_cast<std::size_t>(max_batch) * width;
  seq_a_.assign(seq, 0.0f);
  seq_b_.assign(seq, 0.0f);
  xh_.assign(static_cast<std::size_t>(max_batch) * max_k, 0.0f);
  z_.assign(static_cast<std::size_t>(max_window) * static_cast<std::size_t>(max_batch) * max_m, 0.0f);
  c_.assign(static_cast<std::size_t>(max_batch) * max_u, 0.0f);
}

EngineStatus InferenceEngine::forward(const float* input, int batch, int window, float* output) noexcept {
  if (batch < 1 || batch > max_batch_) return EngineStatus::BadBatch;
  if (window < 1 || window > max_window_) return EngineStatus::BadWindow;
  // Current sequence: `steps` × batch vectors of `width` floats, time-major.
  const float* cur = nullptr;
  int width = net_->inputSize();
  int steps = window;
  bool from_input = true;  // the input is batch-major [n][t][f]
  float* bufs[2] = {seq_a_.data(), seq_b_.data()};
  int which = 0;
  std::size_t li = 0, di = 0;
  auto at = [&](int t, int n) -> const float* {
    return from_input ? input + (static_cast<std::ptrdiff_t>(n) * window + t) * width
                      : cur + (static_cast<std::ptrdiff_t>(t) * batch + n) * width;
  };
  for (const auto& layer : net_->layers()) {
    float* out = bufs[which];
    if (const auto* l = std::get_if<LstmLayer>(&layer)) {
      const LstmPlan& p = lstm_[li++];
      const int u = p.units;
      std::fill_n(c_.data(), static_cast<std::size_t>(batch) * u, 0.0f);
      for (int n = 0; n < batch; ++n) std::fill_n(xh_.data() + static_cast<std::ptrdiff_t>(n) * p.k + p.input, u, 0.0f);
      for (int t = 0; t < steps; ++t) {
        for (int n = 0; n < batch; ++n) {
          std::memcpy(xh_.data() + static_cast<std::ptrdiff_t>(n) * p.k, at(t, n), sizeof(float) * static_cast<std::size_t>(p.input));
          std::memcpy(z_.data() + static_cast<std::ptrdiff_t>(n) * p.m_pad, p.bias.data(), sizeof(float) * static_cast<std::size_t>(p.m_pad));
        }
        gemm(p.w.data(), p.k, p.m_pad, xh_.data(), p.k, batch, z_.data(), p.m_pad);
        const bool keep = l->return_sequences || t == steps - 1;
        for (int n = 0; n < batch; ++n) {
          float* z = z_.data() + static_cast<std::ptrdiff_t>(n) * p.m_pad;
          float* c = c_.data() + static_cast<std::ptrdiff_t>(n) * u;
          float* h = xh_.data() + static_cast<std::ptrdiff_t>(n) * p.k + p.input;
          const Activation ra = l->recurrent_activation;
          const Activation ca = l->activation;
          for (int j = 0; j < u; ++j) {
            const float ig = activate(ra, z[j]);
            const float fg = activate(ra, z[u + j]);
            const float gg = activate(ca, z[2 * u + j]);
            const float og = activate(ra, z[3 * u + j]);
            c[j] = fg * c[j] + ig * gg;
            h[j] = og * activate(ca, c[j]);
          }
          if (keep) {
            const int ot = l->return_sequences ? t : 0;
            std::memcpy(out + (static_cast<std::ptrdiff_t>(ot) * batch + n) * u, h, sizeof(float) * static_cast<std::size_t>(u));
          }
        }
      }
      if (!l->return_sequences) steps = 1;
      width = u;
    } else if (const auto* d = std::get_if<DenseLayer>(&layer)) {
      const DensePlan& p = dense_[di++];
      const int cols = steps * batch;
      // Gather inputs time-major into `out` first when they come from the caller.
      const float* x = cur;
      if (from_input) {
        for (int t = 0; t < steps; ++t)
          for (int n = 0; n < batch; ++n)
            std::memcpy(out + (static_cast<std::ptrdiff_t>(t) * batch + n) * width, at(t, n), sizeof(float) * static_cast<std::size_t>(width));
        x = out;
      }
      for (int c = 0; c < cols; ++c) std::memcpy(z_.data() + static_cast<std::ptrdiff_t>(c) * p.m_pad, p.bias.data(), sizeof(float) * static_cast<std::size_t>(p.m_pad));
      gemm(p.w.data(), p.input, p.m_pad, x, width, cols, z_.data(), p.m_pad);
      for (int c = 0; c < cols; ++c) {
        float* z = z_.data() + static_cast<std::ptrdiff_t>(c) * p.m_pad;
        activateVector(d->activation, z, p.units);
        std::memcpy(out + static_cast<std::ptrdiff_t>(c) * p.units, z, sizeof(float) * static_cast<std::size_t>(p.units));
      }
      width = p.units;
    } else {
      const auto& a = std::get<ActivationLayer>(layer);
      const int cols = steps * batch;
      for (int t = 0; t < steps; ++t)
        for (int n = 0; n < batch; ++n)
          std::memcpy(out + (static_cast<std::ptrdiff_t>(t) * batch + n) * width, at(t, n), sizeof(float) * static_cast<std::size_t>(width));
      for (int c = 0; c < cols; ++c) activateVector(a.activation, out + static_cast<std::ptrdiff_t>(c) * width, width);
    }
    cur = out;
    from_input = false;
    which ^= 1;
  }
  // Output batch-major.
  for (int n = 0; n < batch; ++n)
    for (int t = 0; t < steps; ++t)
      std::memcpy(output + (static_cast<std::ptrdiff_t>(n) * steps + t) * width, cur + (static_cast<std::ptrdiff_t>(t) * batch + n) * width,
                  sizeof(float) * static_cast<std::size_t>(width));
  return EngineStatus::Ok;
}

}  // namespace intentguide::intent
