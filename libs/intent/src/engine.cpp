#include "intentguide/intent/engine.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace intentguide::intent {
namespace {

#if defined(__AVX512F__)
constexpr int kRowBlock = 16;  // padding granularity; tiles cover up to 64 rows
#elif defined(__AVX2__)
constexpr int kRowBlock = 32;
#else
constexpr int kRowBlock = 16;
#endif
[[maybe_unused]] constexpr int kColBlock = 4;

int padRows(int m) { return (m + kRowBlock - 1) / kRowBlock * kRowBlock; }

#if !defined(__AVX512F__)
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
#endif

#if defined(__AVX512F__)
// AVX-512 tile: NB columns × 16·V rows accumulated in NB·V zmm registers; each weight row
// segment is loaded once for all NB columns.
template <int NB, int V>
inline void tile512(const float* __restrict w, int k, int m_pad, int r0, const float* __restrict x, int ldx, float* __restrict z,
                    int ldz) noexcept {
  __m512 acc[NB][V];
  for (int n = 0; n < NB; ++n)
    for (int v = 0; v < V; ++v) acc[n][v] = _mm512_loadu_ps(z + n * ldz + r0 + 16 * v);
  for (int kk = 0; kk < k; ++kk) {
    const float* row = w + static_cast<std::ptrdiff_t>(kk) * m_pad + r0;
    __m512 wv[V];
    for (int v = 0; v < V; ++v) wv[v] = _mm512_loadu_ps(row + 16 * v);
    for (int n = 0; n < NB; ++n) {
      const __m512 s = _mm512_set1_ps(x[n * ldx + kk]);
      for (int v = 0; v < V; ++v) acc[n][v] = _mm512_fmadd_ps(s, wv[v], acc[n][v]);
    }
  }
  for (int n = 0; n < NB; ++n)
    for (int v = 0; v < V; ++v) _mm512_storeu_ps(z + n * ldz + r0 + 16 * v, acc[n][v]);
}

// Row blocks of 4 zmm for up to 6 columns, 3 zmm for 7-8 columns (registers: NB·V + V + 1 <= 32).
template <int NB>
inline void columns512(const float* w, int k, int m_pad, const float* x, int ldx, float* z, int ldz) noexcept {
  constexpr int kV = NB <= 6 ? 4 : 3;
  int r0 = 0;
  for (; r0 + 16 * kV <= m_pad; r0 += 16 * kV) tile512<NB, kV>(w, k, m_pad, r0, x, ldx, z, ldz);
  switch ((m_pad - r0) / 16) {
    case 3: tile512<NB, 3>(w, k, m_pad, r0, x, ldx, z, ldz); break;
    case 2: tile512<NB, 2>(w, k, m_pad, r0, x, ldx, z, ldz); break;
    case 1: tile512<NB, 1>(w, k, m_pad, r0, x, ldx, z, ldz); break;
    default: break;
  }
}
#endif

void gemm(const float* w, int k, int m_pad, const float* x, int ldx, int cols, float* z, int ldz) noexcept {
  int n = 0;
#if defined(__AVX512F__)
  // Balanced column chunks of at most 8 (9 = 5 + 4, not 8 + 1).
  while (n < cols) {
    const int left = cols - n;
    const int chunks = (left + 7) / 8;
    const int nb = (left + chunks - 1) / chunks;
    const float* xs = x + n * ldx;
    float* zs = z + n * ldz;
    switch (nb) {
      case 8: columns512<8>(w, k, m_pad, xs, ldx, zs, ldz); break;
      case 7: columns512<7>(w, k, m_pad, xs, ldx, zs, ldz); break;
      case 6: columns512<6>(w, k, m_pad, xs, ldx, zs, ldz); break;
      case 5: columns512<5>(w, k, m_pad, xs, ldx, zs, ldz); break;
      case 4: columns512<4>(w, k, m_pad, xs, ldx, zs, ldz); break;
      case 3: columns512<3>(w, k, m_pad, xs, ldx, zs, ldz); break;
      case 2: columns512<2>(w, k, m_pad, xs, ldx, zs, ldz); break;
      default: columns512<1>(w, k, m_pad, xs, ldx, zs, ldz); break;
    }
    n += nb;
  }
#else
  for (; n + kColBlock <= cols; n += kColBlock) gemmTile<kColBlock>(w, k, m_pad, x + n * ldx, ldx, z + n * ldz, ldz);
  for (; n + 2 <= cols; n += 2) gemmTile<2>(w, k, m_pad, x + n * ldx, ldx, z + n * ldz, ldz);
  for (; n < cols; ++n) gemmTile<1>(w, k, m_pad, x + n * ldx, ldx, z + n * ldz, ldz);
#endif
}

// exp(x) for float32 in a form the compiler vectorises: 2^n · p(f) with x·log2(e) = n + f,
// |f| <= 0.5, p a degree-6 polynomial (relative error ~2e-7 on [-87, 88]).
inline float fastExp(float x) noexcept {
  x = std::clamp(x, -87.0f, 88.0f);
  const float y = x * 1.44269504088896341f;
  const float n = std::nearbyint(y);
  const float f = (y - n) * 0.693147180559945309f;  // ln 2 · fraction: exp(f) on |f| <= 0.347
  float p = 1.0f / 720.0f;
  p = p * f + 1.0f / 120.0f;
  p = p * f + 1.0f / 24.0f;
  p = p * f + 1.0f / 6.0f;
  p = p * f + 0.5f;
  p = p * f + 1.0f;
  p = p * f + 1.0f;
  const std::int32_t bits = (static_cast<std::int32_t>(n) + 127) << 23;
  return p * std::bit_cast<float>(bits);
}
inline float sigmoid(float v) noexcept { return 1.0f / (1.0f + fastExp(-v)); }
inline float fastTanh(float v) noexcept { return 1.0f - 2.0f / (fastExp(2.0f * v) + 1.0f); }
inline float hardSigmoid(float v) noexcept { return std::clamp(0.2f * v + 0.5f, 0.0f, 1.0f); }

[[maybe_unused]] inline float activate(Activation a, float v) noexcept {
  switch (a) {
    case Activation::Linear: return v;
    case Activation::Tanh: return fastTanh(v);
    case Activation::Sigmoid: return sigmoid(v);
    case Activation::HardSigmoid: return hardSigmoid(v);
    case Activation::Relu: return v > 0.0f ? v : 0.0f;
    case Activation::Softmax: return v;  // handled per vector
  }
  return v;
}

// One activation over a contiguous block, each case a loop the compiler vectorises.
void activateBlock(Activation a, float* __restrict v, int n) noexcept {
  switch (a) {
    case Activation::Linear: return;
    case Activation::Tanh:
      for (int i = 0; i < n; ++i) v[i] = fastTanh(v[i]);
      return;
    case Activation::Sigmoid:
      for (int i = 0; i < n; ++i) v[i] = sigmoid(v[i]);
      return;
    case Activation::HardSigmoid:
      for (int i = 0; i < n; ++i) v[i] = hardSigmoid(v[i]);
      return;
    case Activation::Relu:
      for (int i = 0; i < n; ++i) v[i] = v[i] > 0.0f ? v[i] : 0.0f;
      return;
    case Activation::Softmax: return;
  }
}

void activateVector(Activation a, float* v, int n) noexcept {
  if (a == Activation::Linear) return;
  if (a == Activation::Softmax) {
    float mx = v[0];
    for (int i = 1; i < n; ++i) mx = std::max(mx, v[i]);
    float sum = 0.0f;
    for (int i = 0; i < n; ++i) sum += (v[i] = fastExp(v[i] - mx));
    for (int i = 0; i < n; ++i) v[i] /= sum;
    return;
  }
  activateBlock(a, v, n);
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
        std::copy_n(l->kernel.data() + static_cast<std::ptrdiff_t>(r) * m, m,
                    p.w.data() + static_cast<std::ptrdiff_t>(r) * p.m_pad);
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
  for (const auto& p : lstm_) {
    state_h_.emplace_back(static_cast<std::size_t>(max_batch) * static_cast<std::size_t>(p.units), 0.0f);
    state_c_.emplace_back(static_cast<std::size_t>(max_batch) * static_cast<std::size_t>(p.units), 0.0f);
  }
}

EngineStatus InferenceEngine::forward(const float* input, int batch, int window, float* output) noexcept {
  if (batch < 1 || batch > max_batch_) return EngineStatus::BadBatch;
  if (window < 1 || window > max_window_) return EngineStatus::BadWindow;
  run(input, batch, window, output, false);
  return EngineStatus::Ok;
}

EngineStatus InferenceEngine::step(const float* input, int batch, float* output) noexcept {
  if (batch < 1 || batch > max_batch_) return EngineStatus::BadBatch;
  run(input, batch, 1, output, true);
  return EngineStatus::Ok;
}

void InferenceEngine::resetState(int slot) noexcept {
  for (std::size_t li = 0; li < lstm_.size(); ++li) {
    const auto u = static_cast<std::size_t>(lstm_[li].units);
    if (slot < 0) {
      std::fill(state_h_[li].begin(), state_h_[li].end(), 0.0f);
      std::fill(state_c_[li].begin(), state_c_[li].end(), 0.0f);
    } else if (slot < max_batch_) {
      std::fill_n(state_h_[li].begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(slot) * u), u, 0.0f);
      std::fill_n(state_c_[li].begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(slot) * u), u, 0.0f);
    }
  }
}

void InferenceEngine::run(const float* input, int batch, int window, float* output, bool carry) noexcept {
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
      const std::size_t layer_index = li++;
      const LstmPlan& p = lstm_[layer_index];
      const int u = p.units;
      if (carry) {
        std::copy_n(state_c_[layer_index].data(), static_cast<std::size_t>(batch) * u, c_.data());
        for (int n = 0; n < batch; ++n)
          std::copy_n(state_h_[layer_index].data() + static_cast<std::ptrdiff_t>(n) * u, u,
                      xh_.data() + static_cast<std::ptrdiff_t>(n) * p.k + p.input);
      } else {
        std::fill_n(c_.data(), static_cast<std::size_t>(batch) * u, 0.0f);
        for (int n = 0; n < batch; ++n) std::fill_n(xh_.data() + static_cast<std::ptrdiff_t>(n) * p.k + p.input, u, 0.0f);
      }
      for (int t = 0; t < steps; ++t) {
        for (int n = 0; n < batch; ++n) {
          std::memcpy(xh_.data() + static_cast<std::ptrdiff_t>(n) * p.k, at(t, n),
                      sizeof(float) * static_cast<std::size_t>(p.input));
          std::memcpy(z_.data() + static_cast<std::ptrdiff_t>(n) * p.m_pad, p.bias.data(),
                      sizeof(float) * static_cast<std::size_t>(p.m_pad));
        }
        gemm(p.w.data(), p.k, p.m_pad, xh_.data(), p.k, batch, z_.data(), p.m_pad);
        const bool keep = l->return_sequences || t == steps - 1;
        for (int n = 0; n < batch; ++n) {
          float* z = z_.data() + static_cast<std::ptrdiff_t>(n) * p.m_pad;
          float* c = c_.data() + static_cast<std::ptrdiff_t>(n) * u;
          float* h = xh_.data() + static_cast<std::ptrdiff_t>(n) * p.k + p.input;
          activateBlock(l->recurrent_activation, z, 2 * u);      // i, f
          activateBlock(l->activation, z + 2 * u, u);            // c candidate
          activateBlock(l->recurrent_activation, z + 3 * u, u);  // o
          for (int j = 0; j < u; ++j) c[j] = z[u + j] * c[j] + z[j] * z[2 * u + j];
          for (int j = 0; j < u; ++j) h[j] = c[j];
          activateBlock(l->activation, h, u);
          for (int j = 0; j < u; ++j) h[j] *= z[3 * u + j];
          if (keep) {
            const int ot = l->return_sequences ? t : 0;
            std::memcpy(out + (static_cast<std::ptrdiff_t>(ot) * batch + n) * u, h, sizeof(float) * static_cast<std::size_t>(u));
          }
        }
      }
      if (carry) {
        std::copy_n(c_.data(), static_cast<std::size_t>(batch) * u, state_c_[layer_index].data());
        for (int n = 0; n < batch; ++n)
          std::copy_n(xh_.data() + static_cast<std::ptrdiff_t>(n) * p.k + p.input, u,
                      state_h_[layer_index].data() + static_cast<std::ptrdiff_t>(n) * u);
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
            std::memcpy(out + (static_cast<std::ptrdiff_t>(t) * batch + n) * width, at(t, n),
                        sizeof(float) * static_cast<std::size_t>(width));
        x = out;
      }
      for (int c = 0; c < cols; ++c)
        std::memcpy(z_.data() + static_cast<std::ptrdiff_t>(c) * p.m_pad, p.bias.data(),
                    sizeof(float) * static_cast<std::size_t>(p.m_pad));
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
          std::memcpy(out + (static_cast<std::ptrdiff_t>(t) * batch + n) * width, at(t, n),
                      sizeof(float) * static_cast<std::size_t>(width));
      for (int c = 0; c < cols; ++c) activateVector(a.activation, out + static_cast<std::ptrdiff_t>(c) * width, width);
    }
    cur = out;
    from_input = false;
    which ^= 1;
  }
  // Output batch-major.
  for (int n = 0; n < batch; ++n)
    for (int t = 0; t < steps; ++t)
      std::memcpy(output + (static_cast<std::ptrdiff_t>(n) * steps + t) * width,
                  cur + (static_cast<std::ptrdiff_t>(t) * batch + n) * width, sizeof(float) * static_cast<std::size_t>(width));
}

}  // namespace intentguide::intent
