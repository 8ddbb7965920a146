#include "intentguide/session/session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "intentguide/intent/engine.hpp"

namespace intentguide::session {
namespace {

using Clock = std::chrono::steady_clock;

double microsSince(Clock::time_point a) { return std::chrono::duration<double, std::micro>(Clock::now() - a).count(); }

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(fmt::format("session config: {}: {}", field, why));
}

SessionConfig derived(const SessionConfig& c) {
  checkSessionConfig(c);
  SessionConfig out = c;
  out.mapping.device_to_robot = c.runtime.control.shaping.device_to_robot;  // the frame, stated once
  return out;
}

}  // namespace

void checkSessionConfig(const SessionConfig& c) {
  const double device = c.runtime.guidance_rate;
  const auto& rc = c.runtime.control;
  require(std::isfinite(device) && device >= 10.0 && device <= 20000.0, "guidance_rate",
          fmt::format("{} Hz outside [10, 20000]", device));
  require(std::isfinite(c.robot_rate) && c.robot_rate > 0.0 && c.robot_rate <= device, "robot_rate",
          fmt::format("{} Hz must be in (0, guidance_rate = {} Hz]", c.robot_rate, device));
  require(rc.prediction_period >= 1.0 / device - 1e-12, "prediction_period",
          fmt::format("{} s is shorter than the device period {} s", rc.prediction_period, 1.0 / device));
  require(rc.prediction_timeout > rc.prediction_period, "prediction_timeout",
          fmt::format("{} s must exceed the prediction period {} s, or every prediction is stale", rc.prediction_timeout,
                      rc.prediction_period));
  require(rc.ee_timeout >= 1.0 / c.robot_rate, "ee_timeout",
          fmt::format("{} s is shorter than the robot period {} s the EE pose arrives at", rc.ee_timeout, 1.0 / c.robot_rate));
  require(c.objects_timeout > 0.0, "objects_timeout", "must be positive");
  require(c.joints_timeout >= 1.0 / c.robot_rate, "joints_timeout",
          fmt::format("{} s is shorter than the robot period {} s", c.joints_timeout, 1.0 / c.robot_rate));
  require(c.twist_gain > 0.0 && c.max_twist_speed > 0.0, "twist_gain / max_twist_speed", "must be positive");
  require(c.mapping.position_scale > 0.0, "position_scale", "must be positive");
  const Eigen::Matrix3d& r = rc.shaping.device_to_robot;
  require((r * r.transpose() - Eigen::Matrix3d::Identity()).norm() < 1e-6 && r.determinant() > 0.0, "device_to_robot",
          "is not a rotation");
}

std::string checkPredictionRate(double model_rate_hz, double input_rate_hz, double prediction_period_s) {
  if (model_rate_hz <= 0.0) return {};
  const double fed = 1.0 / prediction_period_s;
  if (std::abs(fed - model_rate_hz) > 0.01 * model_rate_hz)
    throw std::invalid_argument(fmt::format(
        "the model was trained at {:g} Hz but the session predicts every {:g} s ({:g} Hz): set prediction_period to {:g} s",
        model_rate_hz, prediction_period_s, fed, 1.0 / model_rate_hz));
  if (input_rate_hz > 0.0 && input_rate_hz < 0.95 * model_rate_hz)
    throw std::invalid_argument(fmt::format(
        "the model was trained at {:g} Hz but its input arrives at {:g} Hz: it would see each pose {:.1f} times; resample the "
        "input (intentguide evaluate resamples trial files) or use a model trained at the input's rate",
        model_rate_hz, input_rate_hz, model_rate_hz / input_rate_hz));
  if (input_rate_hz > 1.05 * model_rate_hz)
    return fmt::format("input at {:g} Hz is sampled at the model's {:g} Hz (the newest pose each period)", input_rate_hz,
                       model_rate_hz);
  return {};
}

Session::Session(std::unique_ptr<intent::Predictor> predictor, const SessionConfig& config)
    : config_(derived(config)),
      controller_(kinematics_, config_.controller),
      mapping_(config_.mapping),
      guidance_(config_.runtime.control) {
  if (predictor)
    prediction_stage_ = std::make_unique<runtime::PredictionStage>(std::move(predictor), config_.runtime.control.estimate);
  if (prediction_stage_ && config_.prediction_mode == PredictionMode::Thread) {
    running_ = true;
    prediction_thread_ = std::thread([this] { predictionLoop(); });
  }
}

Session::~Session() {
  running_ = false;
  if (prediction_thread_.joinable()) prediction_thread_.join();
}

void Session::setHandle(const Pose& handle) noexcept { handle_ = handle; }
void Session::setClutch(bool pressed) noexcept { clutch_ = pressed; }

void Session::setEePose(double stamp, const Pose& ee) noexcept {
  ee_ = ee;
  ee_stamp_ = stamp;
  input_.ee_stamp = stamp;
  const Eigen::Vector3d& tcp = config_.runtime.control.tcp;  // the tool point; the mapping keeps tool0
  input_.ee_position = tcp.isZero(0.0) ? ee.position : Eigen::Vector3d(ee.position + ee.orientation * tcp);
  input_.ee_rotation = ee.orientation;
  if (!mapping_ready_) {
    mapping_.reset(ee);
    mapping_ready_ = true;
  }
}

void Session::setJoints(double stamp, const robot::Joints& q, bool ee_from_joints) noexcept {
  q_ = q;
  joints_stamp_ = stamp;
  if (ee_from_joints) setEePose(stamp, kinematics_.fk(q));
}

bool Session::storeObjects(double stamp, int n) noexcept {
  const bool solve = n != object_count_ && n > 0 && config_.runtime.control.field == runtime::Field::Harmonic;
  object_count_ = n;
  objects_stamp_ = stamp;
  return solve;
}

void Session::setObjects(double stamp, const Eigen::Vector3d* centres, int count) {
  const int n = std::clamp(count, 0, kMaxObjects);
  std::copy_n(centres, n, objects_);
  if (!storeObjects(stamp, n)) return;
  std::vector<Object> scene(static_cast<std::size_t>(n));  // default-size boxes: only centres are known
  for (int k = 0; k < n; ++k) scene[static_cast<std::size_t>(k)].center = objects_[k];
  guidance_.setFields(runtime::solveHarmonicFields(config_.runtime.control.harmonic, scene));
}

void Session::setObjects(double stamp, const std::vector<Object>& objects) {
  const int n = std::min(static_cast<int>(objects.size()), kMaxObjects);
  for (int k = 0; k < n; ++k) objects_[k] = objects[static_cast<std::size_t>(k)].center;
  if (storeObjects(stamp, n))
    guidance_.setFields(runtime::solveHarmonicFields(config_.runtime.control.harmonic,
                                                     std::vector<Object>(objects.begin(), objects.begin() + n)));
}

void Session::restartPrediction(int count) noexcept {
  prediction_ = {};
  next_prediction_ = 0.0;
  ++generation_;
  if (prediction_stage_ && config_.prediction_mode == PredictionMode::Inline) prediction_stage_->reset(count);
  // Thread mode: the prediction thread resets its stage when it sees the new generation.
}

const RobotCommand& Session::commandNow(double t) noexcept {
  cmd_ = RobotCommand{};
  if (!mapping_ready_) return cmd_;
  if (!ee_.position.allFinite() || !ee_.orientation.coeffs().allFinite() || !handle_.position.allFinite() ||
      !handle_.orientation.coeffs().allFinite() || !q_.allFinite())
    return cmd_;  // invalid input: nothing to send (the force faults on its own)
  cmd_.mapping = mapping_.update(handle_, clutch_, ee_);
  cmd_.target = mapping_.target();
  if (!clutch_) return cmd_;
  const Eigen::Vector3d dp = cmd_.target.position - ee_.position;
  cmd_.linear = config_.twist_gain * dp;
  if (cmd_.linear.norm() > config_.max_twist_speed) cmd_.linear *= config_.max_twist_speed / cmd_.linear.norm();
  const Eigen::AngleAxisd dr(cmd_.target.orientation * ee_.orientation.conjugate());
  cmd_.angular = config_.twist_gain * dr.angle() * dr.axis();
  if (t - joints_stamp_ <= config_.joints_timeout) {
    const robot::ControlOutput u = controller_.compute(cmd_.target, q_);
    cmd_.joint_velocity = u.velocity;
    cmd_.status = u.status;
    cmd_.manipulability = u.manipulability;
  }
  cmd_.valid = true;
  return cmd_;
}

const TickOutput& Session::tick(double t) noexcept {
  const auto start = Clock::now();
  out_.robot_period = false;
  if (t + 1e-12 >= next_robot_) {
    next_robot_ += robotPeriod();
    if (next_robot_ <= t) next_robot_ = t + robotPeriod();  // a late driver: no burst of periods
    commandNow(t);
    out_.robot_period = true;
  }
  const bool fresh = t - objects_stamp_ <= config_.objects_timeout;
  const int count = fresh ? object_count_ : 0;
  if (count != active_count_ && count > 0) restartPrediction(count);
  active_count_ = count;
  input_.count = count;
  std::copy_n(objects_, count, input_.objects);
  input_.clutch = clutch_;
  if (prediction_stage_) {
    if (config_.prediction_mode == PredictionMode::Inline) {
      bool inputs_ok = count > 0 && input_.ee_position.allFinite() && t - input_.ee_stamp <= config_.runtime.control.ee_timeout;
      for (int k = 0; inputs_ok && k < count; ++k) inputs_ok = input_.objects[k].allFinite();
      if (inputs_ok && t + 1e-12 >= next_prediction_) {
        next_prediction_ = t + config_.runtime.control.prediction_period;
        const auto p0 = Clock::now();
        (void)prediction_stage_->predict(t, input_, prediction_);
        stats_.prediction.record(microsSince(p0), 0.0);
      }
    } else {
      PredictionInput& slot = to_prediction_.writeSlot();
      slot.t = t;
      slot.generation = generation_;
      slot.in = input_;
      to_prediction_.publish();
      if (predictions_.update() && predictions_.latest().generation == generation_) prediction_ = predictions_.latest();
    }
    out_.control = guidance_.guide(t, devicePeriod(), input_, prediction_);
  } else {
    out_.control = ControlOutput{};
    out_.control.fault = count > 0 ? Fault::None : Fault::NoObjects;
  }
  out_.count = count;
  for (int i = 0; i < kMaxObjects; ++i)
    out_.probabilities[i] = i < prediction_.count && i < count ? prediction_.probabilities[i] : 0.0;
  stats_.tick.record(microsSince(start), 0.0);
  return out_;
}

void Session::predictionLoop() {
  intent::enableFlushToZero();
  const double period = config_.runtime.control.prediction_period;
  int n = 0, generation = -1;
  double next = -1e18;
  auto wake = Clock::now();
  while (running_.load(std::memory_order_relaxed)) {
    // Poll at a fifth of the period: the newest input is taken as soon as a period is due.
    wake += std::chrono::nanoseconds(static_cast<std::int64_t>(period * 0.2e9));
    std::this_thread::sleep_until(wake);
    if (Clock::now() > wake + std::chrono::milliseconds(50)) wake = Clock::now();  // after a stall: no burst
    to_prediction_.update();
    const PredictionInput& pi = to_prediction_.latest();
    const runtime::InputSnapshot& in = pi.in;
    if (in.count < 1) continue;
    if (in.count != n || pi.generation != generation) {  // a new scene or task
      n = in.count;
      generation = pi.generation;
      prediction_stage_->reset(n);
      next = -1e18;
    }
    if (pi.t + 1e-12 < next || pi.t - in.ee_stamp > config_.runtime.control.ee_timeout) continue;
    bool ok = in.ee_position.allFinite();
    for (int k = 0; ok && k < n; ++k) ok = in.objects[k].allFinite();
    if (!ok) continue;
    next = pi.t + period;
    const auto p0 = Clock::now();
    runtime::PredictionResult& slot = predictions_.writeSlot();
    if (prediction_stage_->predict(pi.t, in, slot)) {
      slot.generation = generation;
      predictions_.publish();
    }
    stats_.prediction.record(microsSince(p0), 0.0);
  }
}

}  // namespace intentguide::session
