#include "intentguide/runtime/shared_control.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "intentguide/runtime/settings.hpp"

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

const char* toString(Field f) noexcept { return f == Field::Harmonic ? "harmonic" : "potential"; }

const std::vector<IntentMethod>& intentMethods() {
  static const std::vector<IntentMethod> all{IntentMethod::Fusion,     IntentMethod::Lstm,    IntentMethod::LstmFilter,
                                             IntentMethod::FusionLstm, IntentMethod::Bayes,   IntentMethod::Javdani,
                                             IntentMethod::Hmm,        IntentMethod::Closing, IntentMethod::Nearest,
                                             IntentMethod::Heading,    IntentMethod::Angle,   IntentMethod::Trajectron};
  return all;
}

const char* toString(IntentMethod m) noexcept {
  switch (m) {
    case IntentMethod::Fusion: return "fusion";
    case IntentMethod::Lstm: return "lstm";
    case IntentMethod::LstmFilter: return "lstm+filter";
    case IntentMethod::FusionLstm: return "fusion-lstm";
    case IntentMethod::Bayes: return "bayes";
    case IntentMethod::Javdani: return "javdani";
    case IntentMethod::Hmm: return "hmm";
    case IntentMethod::Closing: return "closing";
    case IntentMethod::Nearest: return "nearest";
    case IntentMethod::Heading: return "heading";
    case IntentMethod::Angle: return "angle";
    case IntentMethod::Trajectron: return "trajectron";
  }
  return "?";
}

IntentMethod intentMethodFromString(const std::string& name) {
  for (IntentMethod m : intentMethods())
    if (name == toString(m)) return m;
  std::string valid;
  for (IntentMethod m : intentMethods()) valid += (valid.empty() ? "" : " | ") + std::string(toString(m));
  throw std::invalid_argument("unknown intent method '" + name + "' (valid: " + valid + ")");
}

bool needsModel(IntentMethod m) { return intent::methodNeedsModel(toString(m)); }

bool needsTrajectronModel(IntentMethod m) { return intent::methodNeedsTrajectron(toString(m)); }

std::unique_ptr<intent::Predictor> makeIntentPredictor(const IntentSettings& settings, const intent::IntentModel* model,
                                                       int max_objects, const intent::TrajectronModel* trajectron) {
  intent::MethodOptions o;
  o.model = model;
  o.trajectron = trajectron;
  o.max_objects = max_objects;
  o.fusion = settings.fusion;
  o.fusion_lstm = settings.fusion_lstm;
  return intent::makeMethod(toString(settings.method), o);
}

std::unique_ptr<intent::IntentModel> loadIntentModel(const IntentSettings& settings, const std::string& path,
                                                     const std::string& option, std::string* loaded) {
  if (!needsModel(settings.method)) return nullptr;
  const std::string file = path.empty() ? intent::shippedModel(true, option) : path;
  auto model = std::make_unique<intent::IntentModel>(intent::loadModel(file));
  if (loaded) *loaded = file;
  return model;
}

std::unique_ptr<intent::TrajectronModel> loadTrajectronModel(const IntentSettings& settings, const std::string& path,
                                                             const std::string& option, std::string* loaded) {
  if (!needsTrajectronModel(settings.method)) return nullptr;
  const std::string file = path.empty() ? intent::shippedTrajectronModel(option) : path;
  auto model = std::make_unique<intent::TrajectronModel>(intent::loadTrajectron(file));
  if (loaded) *loaded = file;
  return model;
}

PredictionStage::PredictionStage(std::unique_ptr<intent::Predictor> predictor, const intent::GoalEstimateConfig& estimate)
    : predictor_(std::move(predictor)), estimator_(estimate) {
  if (!predictor_) throw std::invalid_argument("PredictionStage: no predictor");
}

void PredictionStage::reset(int num_objects) {
  if (num_objects < 1 || num_objects > kMaxObjects) throw std::invalid_argument("PredictionStage: object count outside [1, 16]");
  n_ = num_objects;
  predictor_->reset(num_objects);
  estimator_.reset();
}

bool PredictionStage::predict(double t, const InputSnapshot& in, PredictionResult& out) noexcept {
  if (in.count != n_) return false;
  intent::Sample s{t, in.ee_position, in.ee_rotation, true, in.objects, in.count};
  if (!predictor_->update(s, scratch_)) return false;
  out.goal = estimator_.update(scratch_, n_);
  out.count = n_;
  std::copy_n(scratch_, n_, out.probabilities);
  out.stamp = t;
  return true;
}

GuidanceStage::GuidanceStage(const SharedControlConfig& config) : config_(config), shaper_(config.shaping) {}

void GuidanceStage::reset() {
  shaper_.reset();
  out_ = {};
  has_last_ = false;
  velocity_.setZero();
}

double GuidanceStage::agreement(const Eigen::Vector3d& to_goal) const noexcept {
  const double speed = velocity_.norm(), distance = to_goal.norm();
  if (!config_.agreement_gating || distance <= 1e-6) return 1.0;
  if (speed <= config_.agreement_speed) return config_.agreement_speed > 0.0 ? 1.0 : 0.0;
  const double c = velocity_.dot(to_goal) / (speed * distance);
  return std::clamp((c - config_.agreement_cos) / (1.0 - config_.agreement_cos), 0.0, 1.0);
}

Eigen::Vector3d GuidanceStage::goalForce(const InputSnapshot& in, int goal) const noexcept {
  Eigen::Vector3d f;
  if (config_.field == Field::Harmonic && fields_ && static_cast<int>(fields_->size()) == in.count)
    f = (*fields_)[static_cast<std::size_t>(goal)].force(config_.potential, in.ee_position);
  else
    f = guidance::attractiveForce(config_.potential, in.ee_position, in.objects[goal]);
  for (int k = 0; k < in.count; ++k)
    if (k != goal) f += guidance::repulsiveForce(config_.repulsion, in.ee_position, in.objects[k]);
  return f;
}

const ControlOutput& GuidanceStage::guide(double t, double dt, const InputSnapshot& in, const PredictionResult& p) noexcept {
  Fault fault = Fault::None;
  bool valid = in.count >= 1 && in.count <= kMaxObjects && in.ee_position.allFinite() && in.ee_rotation.coeffs().allFinite();
  for (int k = 0; valid && k < in.count; ++k) valid = in.objects[k].allFinite();
  if (in.count < 1)
    fault = Fault::NoObjects;
  else if (!valid)
    fault = Fault::InvalidInput;
  else if (t - in.ee_stamp > config_.ee_timeout)
    fault = Fault::StaleEe;
  else if (t - p.stamp > config_.prediction_timeout || p.count != in.count)
    fault = Fault::StalePrediction;
  else if (!in.clutch)
    fault = Fault::ClutchReleased;
  if (in.ee_position.allFinite() && dt > 0) {
    if (has_last_) velocity_ += dt / (config_.agreement_tau + dt) * ((in.ee_position - last_ee_) / dt - velocity_);
    last_ee_ = in.ee_position;
    has_last_ = true;
  }
  Eigen::Vector3d world = Eigen::Vector3d::Zero();
  out_.goal = p.goal;
  out_.confidence = 0.0;
  if (fault == Fault::None && p.goal >= 0 && p.goal < in.count) {
    if (config_.blend_goals) {
      double total = 0.0;
      for (int g = 0; g < in.count; ++g) {
        const double w = std::isfinite(p.probabilities[g]) ? std::max(p.probabilities[g], 0.0) : 0.0;
        if (w <= 0.0) continue;
        world += w * agreement(in.objects[g] - in.ee_position) * goalForce(in, g);
        total += w;
      }
      world = total > 0.0 ? Eigen::Vector3d(world / total)
                          : Eigen::Vector3d(agreement(in.objects[p.goal] - in.ee_position) * goalForce(in, p.goal));
    } else {
      world = agreement(in.objects[p.goal] - in.ee_position) * goalForce(in, p.goal);
    }
    out_.confidence = p.probabilities[p.goal];
  }
  shaper_.step(world, in.ee_rotation, out_.confidence, std::max(in.count, 1), fault == Fault::None, dt);
  out_.force = shaper_.command();
  if (fault != out_.fault && fault != Fault::None) ++fault_counts_[static_cast<int>(fault)];  // counted once per onset
  out_.fault = fault;
  return out_;
}

SharedControl::SharedControl(std::unique_ptr<intent::Predictor> predictor, const SharedControlConfig& config, int max_objects)
    : config_(config),
      max_objects_(std::min(max_objects, kMaxObjects)),
      prediction_stage_(std::move(predictor), config.estimate),
      guidance_(config) {
  if (max_objects < 1 || max_objects > kMaxObjects) throw std::invalid_argument("SharedControl: max_objects must be in [1, 16]");
}

void SharedControl::reset(int num_objects) {
  if (num_objects < 1 || num_objects > max_objects_)
    throw std::invalid_argument("SharedControl: object count outside [1, max_objects]");
  prediction_stage_.reset(num_objects);
  guidance_.reset();
  input_ = {};
  prediction_ = {};
  next_prediction_ = 0.0;
}

std::shared_ptr<const HarmonicFields> solveHarmonicFields(const guidance::HarmonicConfig& grid,
                                                          const std::vector<Object>& objects) {
  auto fields = std::make_shared<HarmonicFields>();
  fields->reserve(objects.size());
  for (std::size_t g = 0; g < objects.size(); ++g) {
    std::vector<Object> others;
    for (std::size_t k = 0; k < objects.size(); ++k)
      if (k != g) others.push_back(objects[k]);
    fields->emplace_back(grid, objects[g], others);
  }
  return fields;
}

void SharedControl::setScene(const std::vector<Object>& objects) {
  if (config_.field == Field::Harmonic) guidance_.setFields(solveHarmonicFields(config_.harmonic, objects));
}

void SharedControl::restartPrediction(int num_objects) {
  if (num_objects < 1 || num_objects > max_objects_)
    throw std::invalid_argument("SharedControl: object count outside [1, max_objects]");
  prediction_stage_.reset(num_objects);
  prediction_ = {};
  next_prediction_ = 0.0;
}

void SharedControl::setEePose(double stamp, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) noexcept {
  input_.ee_stamp = stamp;
  input_.ee_position = config_.tcp.isZero(0.0) ? p : Eigen::Vector3d(p + q * config_.tcp);
  input_.ee_rotation = q;
}

const ControlOutput& SharedControl::step(double t, double dt, const Eigen::Vector3d* objects, int count, bool clutch) noexcept {
  input_.count = std::clamp(count, 0, kMaxObjects);
  std::copy_n(objects, input_.count, input_.objects);
  input_.clutch = clutch;
  bool inputs_ok = input_.count > 0 && input_.ee_position.allFinite() && t - input_.ee_stamp <= config_.ee_timeout;
  for (int k = 0; inputs_ok && k < input_.count; ++k) inputs_ok = input_.objects[k].allFinite();
  if (inputs_ok && t + 1e-12 >= next_prediction_) {
    next_prediction_ = t + config_.prediction_period;
    (void)prediction_stage_.predict(t, input_, prediction_);
  }
  return guidance_.guide(t, dt, input_, prediction_);
}

}  // namespace intentguide::runtime
