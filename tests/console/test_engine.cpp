// The console's loop without a browser: the pointer pulls the virtual handle and the arm
// follows; the guidance pushes toward the predicted goal; releasing the clutch freezes the
// robot; a press is recorded as one trial file.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "intentguide/console/engine.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/sim/trial_runner.hpp"

namespace c = intentguide::console;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

c::ConsoleState waitState(c::ConsoleEngine& e) {
  c::ConsoleState s;
  for (int i = 0; i < 200 && !e.latest(s); ++i) std::this_thread::sleep_for(5ms);
  return s;
}

// Holds the clutch with the pointer at `target` for `seconds`, as the page does (~100 Hz).
c::ConsoleState hold(c::ConsoleEngine& e, const Eigen::Vector3d& target, bool clutch, double seconds, long long& seq) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    e.setInput({++seq, target, clutch});
    std::this_thread::sleep_for(10ms);
  }
  return waitState(e);
}

// The simulated setup, the prediction on its own thread as live, trials recorded in `dir` (emptied).
c::ConsoleOptions simOptions(const fs::path& dir) {
  fs::remove_all(dir);
  c::ConsoleOptions o;
  o.session = intentguide::sim::simSessionConfig();
  o.session.prediction_mode = intentguide::session::PredictionMode::Thread;
  o.record_dir = dir.string();
  return o;
}

c::ConsoleEngine::PredictorFactory fusionFactory(const c::ConsoleOptions& o) {
  const auto settings = o.session.runtime.intent;
  return [settings] { return intentguide::runtime::makeIntentPredictor(settings, nullptr, intentguide::runtime::kMaxObjects); };
}

}  // namespace

TEST(ConsoleEngine, ThePointerPullsTheArmAndTheClutchFreezesIt) {
  const fs::path dir = fs::temp_directory_path() / "intentguide_console_engine_test";
  const c::ConsoleOptions o = simOptions(dir);
  c::ConsoleEngine engine(o, fusionFactory(o));
  engine.start();
  c::ConsoleState s = waitState(engine);
  ASSERT_GT(s.count, 0);
  long long seq = 0;
  s = hold(engine, s.ee.position, true, 0.3, seq);  // press where the EE is
  ASSERT_TRUE(s.clutch);
  ASSERT_GE(s.prompted, 0);
  const Eigen::Vector3d goal = s.objects[s.prompted];
  const Eigen::Vector3d above = goal + Eigen::Vector3d(0, 0, 0.08);
  const double d0 = (s.ee.position - above).norm();
  for (int i = 0; i < 5 && std::getenv("IG_DEBUG"); ++i) {
    s = hold(engine, above, true, 0.5, seq);
    std::printf("ee %.3f %.3f %.3f handle %.3f %.3f %.3f force %.2f %.2f %.2f fault %d robot %s valid %d target %.3f %.3f %.3f\n",
                s.ee.position.x(), s.ee.position.y(), s.ee.position.z(), s.handle.x(), s.handle.y(), s.handle.z(),
                s.force_device.x(), s.force_device.y(), s.force_device.z(), static_cast<int>(s.fault),
                intentguide::robot::toString(s.robot), s.command_valid, s.robot_target.x(), s.robot_target.y(),
                s.robot_target.z());
  }
  s = hold(engine, above, true, 2.5, seq);
  const double d1 = (s.ee.position - above).norm();
  EXPECT_LT(d1, 0.3 * d0) << "EE-pointer " << d0 << " -> " << d1;
  EXPECT_EQ(s.seq, seq);
  EXPECT_EQ(s.goal, s.prompted);
  EXPECT_GT(s.probabilities[s.prompted], 0.5);
  const Eigen::Vector3d frozen = hold(engine, above, false, 0.3, seq).ee.position;
  s = hold(engine, above + Eigen::Vector3d(0.2, 0.2, 0), false, 0.5, seq);
  EXPECT_LT((s.ee.position - frozen).norm(), 1e-3) << "the robot holds still with the clutch released";
  EXPECT_LT(s.force_device.norm(), 1e-9);
  EXPECT_GT(s.loop_rate, 900.0);
  engine.stop();
  int files = 0;
  for (const auto& f : fs::directory_iterator(dir)) {
    const auto t = intentguide::readTrialCsv(f.path().string());
    EXPECT_GT(t.rows(), 100u);
    EXPECT_EQ(t.goal.front(), t.goal.back());
    ++files;
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

// A page that stops sending (a frozen tab) has its clutch released after input_timeout: the
// press ends as its own trial file, and the release is counted for the page and the log.
TEST(ConsoleEngine, AFrozenPageReleasesTheClutchAfterTheInputTimeout) {
  const fs::path dir = fs::temp_directory_path() / "intentguide_console_timeout_test";
  c::ConsoleOptions o = simOptions(dir);
  o.input_timeout = 0.5;
  c::ConsoleEngine engine(o, fusionFactory(o));
  engine.start();
  c::ConsoleState s = waitState(engine);
  long long seq = 0;
  s = hold(engine, s.ee.position, true, 0.4, seq);
  ASSERT_TRUE(s.clutch);
  EXPECT_EQ(s.input_timeouts, 0);
  std::this_thread::sleep_for(100ms);  // silent, within the timeout: still pressed
  s = waitState(engine);
  EXPECT_TRUE(s.clutch);
  std::this_thread::sleep_for(800ms);  // silent past it
  s = waitState(engine);
  EXPECT_FALSE(s.clutch);
  EXPECT_EQ(s.input_timeouts, 1);
  EXPECT_LT(s.force_device.norm(), 1e-9);
  s = hold(engine, s.ee.position, false, 0.2, seq);  // input again, clutch released: no new count
  EXPECT_EQ(s.input_timeouts, 1);
  engine.stop();
  int files = 0;
  for (const auto& f : fs::directory_iterator(dir)) {
    EXPECT_GT(intentguide::readTrialCsv(f.path().string()).rows(), 10u);
    ++files;
  }
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}
