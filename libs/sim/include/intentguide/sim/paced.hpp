#pragma once
// The simulated setup paced to the wall clock, for the nodes' `sim` mode (ROS 1 and ROS 2):
// trials of the project's simulator run back to back in one session (its force stream never
// pauses, between trials included), and every device period is handed to a publisher thread
// through a lock-free ring (DESIGN.md: the loop does no I/O). Knows nothing of ROS or DDS.
#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "intentguide/core/geometry.hpp"
#include "intentguide/intent/predictor.hpp"
#include "intentguide/runtime/spsc_ring.hpp"
#include "intentguide/session/session.hpp"

namespace intentguide::sim {

/// One device period of the simulated setup, or a trial boundary (announce_* set).
struct SimFrame {
  std::int64_t wall_ns{0};  ///< system clock when the force was computed (ns since the epoch)
  session::TickOutput out;
  session::RobotCommand command;
  Pose ee, handle;  ///< EE (world frame), handle (device frame)
  int count{0};
  Eigen::Vector3d objects[runtime::kMaxObjects];  ///< world frame (m)
  long step{0};
  int announce_goal{-1};         ///< >= 0: a trial starts with this goal (clutch pressed)
  bool announce_release{false};  ///< a trial ended (clutch released)
  int trial{0}, trial_goal{-1};
  bool reached{false};
  double duration{0.0};  ///< s, of the trial that ended
};
using SimRing = runtime::SpscRing<SimFrame, 8192>;

struct PacedSimOptions {
  std::string scene{"training"};  ///< makeScene() name
  std::string operator_profile{"expert"};
  int seed{1};
  session::SessionConfig session;
  bool realtime{true};  ///< try SCHED_FIFO + mlockall for the loop thread (said in `log`)
};

/// Runs trials until `stop` (or `keep_going` returns false), on the calling thread. A full
/// ring drops the frame (ring.dropped() counts), never waits. `log` gets one line per
/// notable event (the realtime setup), from the calling thread.
void runPacedSimulation(const PacedSimOptions& options, std::unique_ptr<intent::Predictor> predictor, SimRing& ring,
                        const std::atomic<bool>& stop, const std::function<void(const std::string&)>& log);

}  // namespace intentguide::sim
