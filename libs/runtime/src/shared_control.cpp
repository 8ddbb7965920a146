#include "intentguide/runtime/shared_control.hpp"

#include <cmath>
#include <stdexcept>

namespace intentguide::runtime {

const char* toString(Fault f) noexcept {
  switch (f) {
    case Fault::None: return "none";
    case Fault::StaleEe: return "stale EE pose";
    case Fault::StalePrediction: return "stale prediction";
    case Fault::InvalidInput: return "invalid input";
    case Fault::ClutchReleased: return "clutch released";
    case Fault::NoObjects: return "no objects";
  }
  return "?";
}

SharedControl::SharedControl(std::unique_ptr<intent::Predictor> predictor, const SharedControlConfig& config, int max_objects)
    : predictor_(std::move(predictor)),
      config_(config),
      max_objects_(max_objects),
      estimator_(config.estimate),
      shaper_(config.shaping),
      probs_(static_cast<std::size_t>(max_objects), 0.0),
      scratch_(static_cast<std::size_t>(max_objects), 0.0) {
  if (!predictor_) throw std::invalid_argument("SharedControl: no predictor");
  if (max_objects < 1) throw std::invalid_argument("SharedControl: max_objects must be >= 1");
}

void SharedControl::reset(int num_objects) {
  if (num_objects < 1 || num_objects > max_objects_) throw std::invalid_argument("SharedControl: object count outside [1, max_objects]");
  n_ = num_objects;
  predictor_->reset(num_objects);
  estimator_.reset();
  shaper_.reset();
  std::fill(probs_.begin(), probs_.end(), 1.0 / num_objects);
  ee_stamp_ = last_prediction_ = -1e9;
  next_prediction_ = 0.0;
  out_ = {};
}

void SharedControl::setEePose(double stamp, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) noexcept {
  ee_stamp_ = stamp;
  ee_p_ = p;
  ee_q_ = q;
}

const ControlOutput& SharedControl::step(double t, double dt, const Eigen::Vector3d* objects, int count, bool clutch) noexcept {
  Fault fault = Fault::None;
  bool valid = count == n_ && n_ > 0 && ee_p_.allFinite() && ee_q_.coeffs().allFinite();
  for (int k = 0; valid && k < count; ++k) valid = objects[k].allFinite();
  if (count < 1) fault = Fault::NoObjects;
  else if (!valid) fault = Fault::InvalidInput;
  else if (t - ee_stamp_ > config_.ee_timeout) fault = Fault::StaleEe;
  if (fault == Fault::None && t + 1e-12 >= next_prediction_) {
    next_prediction_ = t + config_.prediction_period;
    intent::Sample s{t, ee_p_, ee_q_, true, objects, count};
    if (predictor_->update(s, scratch_.data())) {
      for (int k = 0; k < n_; ++k) probs_[static_cast<std::size_t>(k)] = scratch_[static_cast<std::size_t>(k)];
      out_.goal = estimator_.update(probs_.data(), n_);
      last_prediction_ = t;
    }
  }
  if (fault == Fault::None && t - last_prediction_ > config_.prediction_timeout) fault = Fault::StalePrediction;
  if (fault == Fault::None && !clutch) fault = Fault::ClutchReleased;
  Eigen::Vector3d world = Eigen::Vector3d::Zero();
  if (fault == Fault::None && out_.goal >= 0) {
    world = guidance::attractiveForce(config_.potential, ee_p_, objects[out_.goal]);
    for (int k = 0; k < count; ++k)
      if (k != out_.goal) world += guidance::repulsiveForce(config_.repulsion, ee_p_, objects[k]);
    out_.confidence = probs_[static_cast<std::size_t>(out_.goal)];
  }
  shaper_.step(world, ee_q_, out_.confidence, n_, fault == Fault::None, dt);
  out_.force = shaper_.command();
  if (fault != out_.fault && fault != Fault::None) ++fault_counts_[static_cast<int>(fault)];  // counted once per onset
  out_.fault = fault;
  return out_;
}

}  // namespace intentguide::runtime
