#pragma once
// The shared-control session: the one place where the closed loop lives. It owns the frames
// (device → robot, stated once), the rates, the clutch mapping, the robot command (IK,
// velocity controller, joint limits, manipulability slow-down), the prediction and guidance
// stages with their fault policy, and the loop statistics. It knows nothing of ROS, of the
// simulator or of a browser: drivers push inputs, call tick() once per device period, and
// send what it returns (the handle force every period, a robot command every robot period).
//
//   handle pose, clutch ──► clutch mapping ──► target ──► velocity controller ──► joint velocities
//   EE pose, objects ────► prediction (own rate, inline or on its own thread) ──► goal
//                          └──────────────► guidance (device rate) ──► handle force (device frame)
//
// Threading: the inputs and tick() belong to one thread (the driver's device loop). With
// PredictionMode::Thread the predictor runs on a thread of its own, fed and read through
// lock-free triple buffers, so a slow predictor never delays the force; tick() never waits.
#include <Eigen/Geometry>
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "intentguide/robot/velocity_controller.hpp"
#include "intentguide/runtime/loop_stats.hpp"
#include "intentguide/runtime/settings.hpp"
#include "intentguide/runtime/triple_buffer.hpp"
#include "intentguide/teleop/clutch_mapping.hpp"

namespace intentguide::session {

using runtime::ControlOutput;
using runtime::Fault;
using runtime::kMaxObjects;

/// Where the predictor runs.
enum class PredictionMode {
  Inline,  ///< inside tick() when due: deterministic (simulation, experiments, tests)
  Thread,  ///< on its own thread at the prediction period: the force loop never waits (live)
};

/// Everything a session is made of, validated once by Session's constructor (and by
/// checkSessionConfig); every rate and limit the parts use derives from here.
struct SessionConfig {
  /// Prediction, guidance, safety and the intent method (config/intentguide.yaml).
  /// `runtime.guidance_rate` is the device rate (Hz); `runtime.control.shaping.device_to_robot`
  /// is THE device → robot rotation: the clutch mapping's copy is overwritten from it.
  runtime::RuntimeConfig runtime{};
  double robot_rate{125.0};                      ///< Hz, robot command period (UR5 CB3 125, e-series 500); ≤ device rate
  double objects_timeout{1.0};                   ///< s without a new object list: no objects, the force ramps to zero
  double joints_timeout{0.1};                    ///< s without a joint state: the joint command is zero
  double twist_gain{4.0};                        ///< 1/s: twist = gain · (target − EE), for MoveIt Servo
  double max_twist_speed{0.25};                  ///< m/s cap on the linear twist
  teleop::ClutchMappingConfig mapping{};         ///< handle → robot target (rotation from `runtime`)
  robot::VelocityControllerConfig controller{};  ///< target → joint velocities
  PredictionMode prediction_mode{PredictionMode::Inline};
};

/// Throws std::invalid_argument naming the field when a rate or limit is out of range or two
/// of them disagree (robot rate above the device rate, prediction period shorter than the
/// device period, a timeout shorter than the period it guards).
void checkSessionConfig(const SessionConfig& config);

/// The rate the predictor expects (Hz, from a model's metadata; 0 = any) against the rate its
/// input arrives at (Hz). The session feeds the predictor at the prediction period, so input
/// slower than the model's rate would repeat samples: refused with a message that says so.
/// Returns the message of a warning to show (empty if none); throws std::invalid_argument
/// when the input cannot feed the model.
std::string checkPredictionRate(double model_rate_hz, double input_rate_hz, double prediction_period_s);

/// What one device period produced.
struct TickOutput {
  ControlOutput control{};              ///< force (N, device frame), goal, confidence, fault
  int count{0};                         ///< objects in the scene
  double probabilities[kMaxObjects]{};  ///< per object; sum to 1 once predicted
  bool robot_period{false};             ///< true: `command` is new this tick
};

/// What one robot period produced.
struct RobotCommand {
  bool valid{false};                                    ///< false: send zero (no joints, clutch released)
  robot::Joints joint_velocity{robot::Joints::Zero()};  ///< rad/s for joint_group_vel_controller
  Eigen::Vector3d linear{Eigen::Vector3d::Zero()};      ///< m/s, world frame (MoveIt Servo twist)
  Eigen::Vector3d angular{Eigen::Vector3d::Zero()};     ///< rad/s, world frame
  Pose target{};                                        ///< the clutch mapping's target (world)
  teleop::MappingStatus mapping{teleop::MappingStatus::Frozen};
  robot::ControlStatus status{robot::ControlStatus::Ok};  ///< of the joint command
  double manipulability{0.0};                             ///< Yoshikawa, at the current joints (m³)
};

/// Timing of the session's loops (µs), for `intentguide bench` and the node's diagnostics.
/// Rings of the latest 16384 iterations; read prediction's after the session stopped.
struct SessionStats {
  runtime::LoopStats tick{1 << 14};        ///< tick(): compute time; lateness is the driver's to record
  runtime::LoopStats prediction{1 << 14};  ///< one prediction: compute time
};

class Session {
 public:
  /// `predictor` may be null: no prediction and no force (a plain teleoperation session).
  Session(std::unique_ptr<intent::Predictor> predictor, const SessionConfig& config);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Inputs, any rate, from the driver's thread. Real-time safe except setObjects with a new
  // object count under Field::Harmonic (solves the fields) and setJoints' forward kinematics.
  void setHandle(const Pose& handle) noexcept;  ///< device frame
  void setClutch(bool pressed) noexcept;
  void setEePose(double stamp, const Pose& ee) noexcept;  ///< world frame, stamp in s
  /// Joint state; with `ee_from_joints` the EE pose is its forward kinematics.
  void setJoints(double stamp, const robot::Joints& q, bool ee_from_joints) noexcept;
  /// Object centres (world); a change of their number restarts the prediction (the force
  /// ramps, never jumps). At most kMaxObjects are used.
  void setObjects(double stamp, const Eigen::Vector3d* centres, int count);
  void setObjects(double stamp, const std::vector<Eigen::Vector3d>& centres) {
    setObjects(stamp, centres.data(), static_cast<int>(centres.size()));
  }
  /// Objects with their shapes (the harmonic field's obstacles take their size; the centres
  /// version takes default boxes). Allocates: the simulator's loop, not a real-time one.
  void setObjects(double stamp, const std::vector<Object>& objects);

  /// One device period at time t (s, the inputs' clock): prediction when due (Inline), the
  /// guidance force, and the robot command when a robot period is due. Real-time safe after
  /// the first objects: no allocation, no exceptions, no locks (given a real-time-safe predictor).
  const TickOutput& tick(double t) noexcept;
  /// A new task in the same session (the next trial): the prediction restarts from nothing at
  /// the next tick, the force ramps from where it is. Real-time safe.
  void restartPrediction() noexcept { active_count_ = -1; }

  /// The robot command of the latest robot period.
  [[nodiscard]] const RobotCommand& command() const noexcept { return cmd_; }
  /// Runs a robot period now, whatever the schedule (a driver with its own robot timer).
  const RobotCommand& commandNow(double t) noexcept;

  [[nodiscard]] const SessionConfig& config() const noexcept { return config_; }
  [[nodiscard]] const teleop::ClutchMapping& mapping() const noexcept { return mapping_; }
  [[nodiscard]] const robot::Ur5Kinematics& kinematics() const noexcept { return kinematics_; }
  [[nodiscard]] bool hasEe() const noexcept { return ee_stamp_ > -1e8; }
  [[nodiscard]] const Pose& ee() const noexcept { return ee_; }
  [[nodiscard]] const runtime::PredictionResult& prediction() const noexcept { return prediction_; }
  [[nodiscard]] long faultCount(Fault f) const noexcept { return guidance_.faultCount(f); }
  [[nodiscard]] const SessionStats& stats() const noexcept { return stats_; }
  [[nodiscard]] double devicePeriod() const noexcept { return 1.0 / config_.runtime.guidance_rate; }
  [[nodiscard]] double robotPeriod() const noexcept { return 1.0 / config_.robot_rate; }

 private:
  void predictionLoop();
  void restartPrediction(int count) noexcept;
  /// Records the new object count and stamp; true when harmonic fields must be solved.
  bool storeObjects(double stamp, int n) noexcept;

  SessionConfig config_;
  robot::Ur5Kinematics kinematics_;
  robot::VelocityController controller_;
  teleop::ClutchMapping mapping_;
  std::unique_ptr<runtime::PredictionStage> prediction_stage_;  // null: no guidance
  runtime::GuidanceStage guidance_;
  runtime::InputSnapshot input_{};
  runtime::PredictionResult prediction_{};
  Pose handle_{}, ee_{};
  bool clutch_{false}, mapping_ready_{false};
  double ee_stamp_{-1e9}, joints_stamp_{-1e9}, objects_stamp_{-1e9};
  double next_prediction_{0.0}, next_robot_{0.0};
  robot::Joints q_{robot::Joints::Zero()};
  Eigen::Vector3d objects_[kMaxObjects];
  int object_count_{0}, active_count_{-1};
  TickOutput out_{};
  RobotCommand cmd_{};
  SessionStats stats_{};
  // PredictionMode::Thread: inputs out (stamped with the tick's time), predictions back.
  struct PredictionInput {
    double t{-1e9};
    int generation{0};  ///< bumped at each restart: the thread resets its predictor
    runtime::InputSnapshot in{};
  };
  int generation_{0};
  runtime::TripleBuffer<PredictionInput> to_prediction_;
  runtime::TripleBuffer<runtime::PredictionResult> predictions_;
  std::atomic<bool> running_{false};
  std::thread prediction_thread_;
};

}  // namespace intentguide::session
