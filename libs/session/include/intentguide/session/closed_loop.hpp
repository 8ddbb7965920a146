#pragma once
// The closed loop of a session with a plant (the robot) and an operator (the hand on the
// handle), stepped at the device rate on simulated time. It is the one loop the simulator's
// trial runner, the experiments, the soak test and the ROS node's sim mode run; each of them
// only supplies the plant, the operator, the scene and an observer.
//
// One device period at t (dt = 1 / device rate):
//   1. the scene at t → Session::setObjects (when the source has a new list)
//   2. the operator feels the force of the previous period and moves the handle → setHandle, setClutch
//   3. Session::tick(t): robot command when due, prediction when due, the force
//   4. the observer sees the period (record, publish, pace; returns false to stop)
//   5. on a robot period the plant integrates the command for one robot period → setJoints
//      (when the plant reports a new state)
#include <Eigen/Geometry>
#include <functional>
#include <vector>

#include "intentguide/core/scene.hpp"
#include "intentguide/robot/ur5.hpp"
#include "intentguide/session/session.hpp"

namespace intentguide::session {

/// The robot the session commands.
class Plant {
 public:
  virtual ~Plant() = default;
  /// Applies `command` for `dt` seconds (joint velocities; no motion when it is not valid).
  virtual void apply(const RobotCommand& command, double dt) = 0;
  /// Joint positions now (rad).
  [[nodiscard]] virtual const robot::Joints& joints() const = 0;
  /// False when no new joint state arrived this period (a late or silent driver): the
  /// session keeps the last one and its timeouts decide.
  [[nodiscard]] virtual bool hasNewState() const { return true; }
};

/// The UR5 as a kinematic chain: joint velocities integrated exactly, clamped to the joint
/// limits (no dynamics, no controller lag).
class KinematicUr5 final : public Plant {
 public:
  explicit KinematicUr5(const robot::Joints& q0, const robot::Ur5Params& params = {}) : params_(params) { arm_.q = q0; }
  void apply(const RobotCommand& command, double dt) override {
    if (command.valid) arm_.step(command.joint_velocity, dt, params_);
  }
  [[nodiscard]] const robot::Joints& joints() const override { return arm_.q; }

 private:
  robot::Ur5Params params_;
  robot::KinematicArm arm_;
};

/// What the operator sees and feels at one device period.
struct OperatorView {
  double t{0.0}, dt{0.0};                ///< s
  const std::vector<Object>& objects;    ///< the scene now (world)
  const Pose& ee;                        ///< the robot's EE pose (world)
  const teleop::ClutchMapping& mapping;  ///< the session's mapping (to plan in the robot frame)
  const Eigen::Vector3d& force;          ///< N, device frame: the force on the handle now
};

/// What the operator does with the handle.
struct HandleCommand {
  Pose handle{};  ///< device frame
  bool clutch{true};
  int goal{-1};  ///< object the operator intends (the trial's `goal` column), −1 unknown
};

/// The hand on the handle: a simulated operator, a recorded trial, a browser, a device.
class Operator {
 public:
  virtual ~Operator() = default;
  virtual HandleCommand step(const OperatorView& view) = 0;
};

/// A hand that has let go: the handle stays where it is, the clutch released (between
/// trials; the robot holds, the force is zero).
class HandleAtRest final : public Operator {
 public:
  explicit HandleAtRest(const Pose& handle = {}) : handle_(handle) {}
  HandleCommand step(const OperatorView&) override { return {handle_, false, -1}; }

 private:
  Pose handle_;
};

/// The objects at time t (world), written into `out`. Returns false when the perception
/// delivered no new list this period (a 15 Hz camera, a dropped frame): `out` is then the
/// operator's view only, and the session keeps its last list until objects_timeout.
using SceneSource = std::function<bool(double t, std::vector<Object>& out)>;

/// One device period as the observer sees it.
struct LoopEvent {
  double t{0.0};                         ///< s
  const TickOutput& out;                 ///< what the session produced this period
  const HandleCommand& handle;           ///< what the operator did this period
  const Eigen::Vector3d& applied_force;  ///< N, device frame: the force the operator felt this period
  const std::vector<Object>& objects;    ///< the scene
  const Session& session;                ///< EE pose, joints' command, prediction
};

/// Called after every tick; return false to end the loop (before the plant moves).
using LoopObserver = std::function<bool(const LoopEvent&)>;

/// Runs the loop from t = 0 until the observer returns false or `max_duration` (s) has
/// passed; returns the time of the last period. `t0` offsets the session's clock (a session
/// that outlives one run: its timeouts and schedules continue); operator, scene and observer
/// see the run's own time from 0. The plant's joints at the start set the EE pose.
double runClosedLoop(Session& session, Plant& plant, Operator& op, const SceneSource& scene, double max_duration,
                     const LoopObserver& observer, double t0 = 0.0);

}  // namespace intentguide::session
