#include "intentguide/features/features.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "intentguide/core/geometry.hpp"

namespace intentguide::features {

const char* toString(FeatureMode m) noexcept { return m == FeatureMode::EeAxis ? "ee_axis" : "heading"; }

FeatureMode featureModeFromString(const std::string& s) {
  if (s == "ee_axis") return FeatureMode::EeAxis;
  if (s == "heading") return FeatureMode::Heading;
  throw std::invalid_argument("unknown feature mode '" + s + "' (valid: ee_axis, heading)");
}

FeatureExtractor::FeatureExtractor(const FeatureConfig& config, int max_objects) : config_(config), max_objects_(max_objects) {
  if (max_objects < 1) throw std::invalid_argument("FeatureExtractor: max_objects must be >= 1");
  if (!(config.rate > 0.0) || !(config.heading_tau >= 0.0))
    throw std::invalid_argument("FeatureExtractor: rate > 0 and heading_tau >= 0 required");
}

void FeatureExtractor::reset() noexcept {
  has_last_ = false;
  velocity_.setZero();
  axis_.setZero();
}

bool FeatureExtractor::update(const Eigen::Vector3d& p, const Eigen::Quaterniond& q, const Eigen::Vector3d* objects, int count,
                              float* out) noexcept {
  if (count < 0 || count > max_objects_ || !p.allFinite()) return false;
  for (int k = 0; k < count; ++k)
    if (!objects[k].allFinite()) return false;
  if (config_.mode == FeatureMode::EeAxis) {
    if (!q.coeffs().allFinite() || q.norm() < 1e-9) return false;
    axis_ = q.normalized() * Eigen::Vector3d::UnitZ();
  } else {
    const double dt = 1.0 / config_.rate;
    if (has_last_) {
      const Eigen::Vector3d v = (p - last_position_) / dt;
      const double alpha = config_.heading_tau > 0.0 ? dt / (config_.heading_tau + dt) : 1.0;
      velocity_ += alpha * (v - velocity_);
      if (velocity_.norm() >= config_.still_speed) axis_ = velocity_.normalized();
    }
    last_position_ = p;
    has_last_ = true;
  }
  for (int k = 0; k < count; ++k) {
    const Eigen::Vector3d rel = objects[k] - p;
    out[2 * k] = static_cast<float>(rel.norm());
    out[2 * k + 1] = static_cast<float>(angleBetween(axis_, rel));
  }
  return true;
}

WindowBuffer::WindowBuffer(int window, int max_objects)
    : window_(window),
      max_objects_(max_objects),
      ring_(static_cast<std::size_t>(window) * max_objects * kFeaturesPerObject, 0.0f) {
  if (window < 1 || max_objects < 1) throw std::invalid_argument("WindowBuffer: window and max_objects must be >= 1");
}

void WindowBuffer::clear() noexcept {
  head_ = 0;
  size_ = 0;
}

void WindowBuffer::push(const float* frame, int count) noexcept {
  if (count < 1 || count > max_objects_) return;
  if (count != count_) {
    clear();
    count_ = count;
  }
  float* slot = ring_.data() + static_cast<std::ptrdiff_t>(head_) * max_objects_ * kFeaturesPerObject;
  for (int i = 0; i < count * kFeaturesPerObject; ++i) slot[i] = frame[i];
  head_ = (head_ + 1) % window_;
  if (size_ < window_) ++size_;
}

void WindowBuffer::read(float* out, const float* mean, const float* stddev) const noexcept {
  const int oldest = (head_ - size_ + window_) % window_;
  for (int k = 0; k < count_; ++k)
    for (int t = 0; t < size_; ++t) {
      const float* f =
          ring_.data() + (static_cast<std::ptrdiff_t>((oldest + t) % window_) * max_objects_ + k) * kFeaturesPerObject;
      float* o = out + (static_cast<std::ptrdiff_t>(k) * window_ + t) * kFeaturesPerObject;
      for (int j = 0; j < kFeaturesPerObject; ++j) o[j] = mean && stddev ? (f[j] - mean[j]) / stddev[j] : f[j];
    }
}

}  // namespace intentguide::features
