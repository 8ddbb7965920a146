#pragma once
// The console's loop: the session core driving the simulated UR5 with a *virtual handle*
// (a mass-spring-damper pulled by the browser's pointer and pushed by the guidance force, as a
// hand on a haptic device is), in real time at the device rate, on its own thread. The web
// server only sets inputs and reads snapshots; it never waits for the loop, nor the loop for it.
#include <Eigen/Geometry>
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "intentguide/console/protocol.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/intent/predictor.hpp"
#include "intentguide/robot/ur5.hpp"
#include "intentguide/robot/velocity_controller.hpp"
#include "intentguide/runtime/shared_control.hpp"
#include "intentguide/runtime/triple_buffer.hpp"
#include "intentguide/session/session.hpp"

namespace intentguide::console {

/// The virtual handle's dynamics (device frame, SI units).
struct VirtualHandleConfig {
  double mass{0.3};         ///< kg
  double stiffness{300.0};  ///< N/m, pointer -> handle spring
  double damping_ratio{1.0};
  double max_speed{0.35};  ///< m/s (world): how fast the spring's anchor follows the pointer
};

/// m: the page's pointer moves the hand in a plane 0.25 m up (console/web/app.js, input.height),
/// some 0.2 m over the objects' centres, and Q/E lower it onto one: without a session file the
/// console measures fusion's progress to each object's approach segment up to that height
/// (intent.fusion.approach_m), where the default's distance to the centre would favour an
/// object ahead of the one the hand stands over.
inline constexpr double kPointerApproachM = 0.2;

struct ConsoleOptions {
  std::string scene{"training"};  ///< sim::makeScene name
  int objects{4};                 ///< for the "random" scene
  int seed{1};
  std::string record_dir;  ///< each clutch press -> one trial CSV here; empty: no recording
  session::SessionConfig session;
  VirtualHandleConfig handle{};
  double contact_radius{0.04};          ///< m: EE within this of the prompted object's centre line...
  double contact_height{0.12};          ///< m: ...and at most this above its centre = contact
  std::shared_ptr<const Trial> replay;  ///< set: play this trial (EE and objects) through the predictor, over and over
  double input_timeout{1.0};            ///< s without input from the controller (a frozen tab): the clutch is released
};

/// One device period, for the page (world frame unless said; m, N, s).
struct ConsoleState {
  ConsoleState() {
    for (auto& o : objects) o.setZero();
  }
  double t{0.0};
  int count{0};
  Eigen::Vector3d objects[runtime::kMaxObjects];
  double probabilities[runtime::kMaxObjects]{};
  int goal{-1};                                           ///< predicted
  int prompted{-1};                                       ///< the object the operator is asked to reach
  Eigen::Vector3d force_device{Eigen::Vector3d::Zero()};  ///< N, on the handle
  Eigen::Vector3d force_world{Eigen::Vector3d::Zero()};   ///< N, the same in the world frame
  Pose ee;
  Eigen::Vector3d handle{Eigen::Vector3d::Zero()};   ///< device frame
  Eigen::Vector3d pointer{Eigen::Vector3d::Zero()};  ///< where the pointer asks the EE to go
  robot::Joints q{robot::Joints::Zero()};
  bool clutch{false}, guidance{true};
  double gain{1.0};
  runtime::Fault fault{runtime::Fault::None};
  robot::ControlStatus robot{robot::ControlStatus::Ok};  ///< of the joint command
  bool command_valid{false};
  Eigen::Vector3d robot_target{Eigen::Vector3d::Zero()};  ///< the clutch mapping's target
  long long seq{-1};                                      ///< the last input applied (the page's round-trip marker)
  double trial_time{0.0};                                 ///< s since the clutch press
  double contact_time{-1.0};                              ///< s from press to contact with the prompted object, -1 not yet
  double loop_rate{0.0};                                  ///< periods per second over the last second
  double late_max_us{0.0};                                ///< largest wake-up lateness over the last second
  long overruns{0};                                       ///< periods woken more than one period late, since start
  int input_timeouts{0};        ///< clutch presses released by ConsoleOptions::input_timeout (no input that long), since start
  int recorded{0};              ///< trial files written
  bool replay{false};           ///< a replayed trial, not the live arm (q is not known)
  double replay_duration{0.0};  ///< s
};

class ConsoleEngine {
 public:
  using PredictorFactory = std::function<std::unique_ptr<intent::Predictor>()>;
  ConsoleEngine(ConsoleOptions options, PredictorFactory predictor);
  ~ConsoleEngine();
  ConsoleEngine(const ConsoleEngine&) = delete;
  ConsoleEngine& operator=(const ConsoleEngine&) = delete;

  void start();
  void stop();

  /// From the controlling client (any thread; writers are serialised, the loop never waits).
  void setInput(const InputMsg& in);
  /// The controller left or gave up control: clutch released (the force ramps to zero).
  void releaseInput();
  void setSettings(const SettingsMsg& s);
  void setTask(const TaskMsg& t);
  void reset();

  /// The newest snapshot (one reader: the broadcaster). False when none is newer.
  bool latest(ConsoleState& out);
  /// Trial files written since the last call (for the page).
  std::vector<std::string> takeRecorded();
  [[nodiscard]] std::string sceneName() const;
  [[nodiscard]] const ConsoleOptions& options() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace intentguide::console
