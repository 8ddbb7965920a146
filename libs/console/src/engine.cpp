#include "intentguide/console/engine.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "intentguide/core/error.hpp"
#include "intentguide/core/rng.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/runtime/spsc_ring.hpp"
#include "intentguide/session/closed_loop.hpp"
#include "intentguide/session/realtime.hpp"
#include "intentguide/sim/scenes.hpp"
#include "intentguide/sim/trial_runner.hpp"

namespace intentguide::console {
namespace {

using Clock = std::chrono::steady_clock;
double nowS() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

struct Pointer {
  InputMsg in;
  double received{-1e9};  ///< steady clock, s
};

// One recorded sample (at the robot rate, and at each clutch edge).
struct Row {
  Row() {
    for (auto& o : objects) o.setZero();
  }
  double t{0.0};
  Pose ee;
  int count{0};
  Eigen::Vector3d objects[runtime::kMaxObjects];
  bool clutch{false};
  int prompted{-1};
};

// The hand on the virtual handle: a mass on a spring to where the pointer asks the EE to be
// (through the session's clutch mapping), pushed by the guidance force × gain.
class VirtualHandle final : public session::Operator {
 public:
  VirtualHandle(runtime::TripleBuffer<Pointer>& pointer, const VirtualHandleConfig& c, const std::atomic<bool>& guidance,
                const std::atomic<double>& gain, double input_timeout, std::uint64_t seed)
      : pointer_(pointer), c_(c), guidance_(guidance), gain_(gain), timeout_(input_timeout), rng_(seed) {}

  session::HandleCommand step(const session::OperatorView& v) override {
    if (pointer_.update()) last_ = pointer_.latest();
    const bool fresh = nowS() - last_.received < timeout_;
    const bool clutch = fresh && last_.in.clutch;
    if (clutch_ && !clutch && last_.in.clutch) ++timeouts_;
    if (clutch && !clutch_) {  // a press: a new prompt, another object than the last
      const int n = static_cast<int>(v.objects.size());
      if (n > 0) {
        int next = rng_.index(n);
        if (n > 1 && next == prompted_) next = (next + 1) % n;
        prompted_ = next;
      }
    }
    if (clutch && !clutch_) anchor_ = v.ee.position;
    clutch_ = clutch;
    Eigen::Vector3d target = x_;
    if (clutch && v.mapping.engaged()) {
      // The spring's anchor follows the pointer at a hand's speed at most: a pointer jump is a
      // reach, not a step the arm's IK would have to make in one period.
      const Eigen::Vector3d step = last_.in.target - anchor_;
      const double max_step = c_.max_speed * v.dt;
      anchor_ += step.norm() > max_step ? Eigen::Vector3d(step * (max_step / step.norm())) : step;
      Pose desired;
      desired.position = anchor_;
      desired.orientation = v.ee.orientation;
      target = v.mapping.handleFor(desired).position;
    }
    const double k = c_.stiffness, m = c_.mass, d = 2.0 * c_.damping_ratio * std::sqrt(k * m);
    Eigen::Vector3d f = k * (target - x_) - d * vel_;
    if (guidance_.load(std::memory_order_relaxed)) f += gain_.load(std::memory_order_relaxed) * v.force;
    vel_ += (f / m) * v.dt;
    x_ += vel_ * v.dt;
    Pose h;
    h.position = x_;
    return {h, clutch, prompted_};
  }
  [[nodiscard]] long long seq() const noexcept { return last_.in.seq; }
  [[nodiscard]] int inputTimeouts() const noexcept { return timeouts_; }
  [[nodiscard]] const Eigen::Vector3d& pointerTarget() const noexcept { return last_.in.target; }

 private:
  runtime::TripleBuffer<Pointer>& pointer_;
  VirtualHandleConfig c_;
  const std::atomic<bool>& guidance_;
  const std::atomic<double>& gain_;
  double timeout_;
  Rng rng_;
  Pointer last_;
  bool clutch_{false};
  int prompted_{-1};
  int timeouts_{0};
  Eigen::Vector3d x_{Eigen::Vector3d::Zero()}, vel_{Eigen::Vector3d::Zero()}, anchor_{Eigen::Vector3d::Zero()};
};

std::string uniquePath(const std::string& dir, int& counter) {
  namespace fs = std::filesystem;
  const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  localtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d_%H%M%S", &tm);
  for (;;) {
    const fs::path p = fs::path(dir) / fmt::format("console_{}_{:03d}.csv", stamp, counter++);
    if (!fs::exists(p)) return p.string();
  }
}

}  // namespace

struct ConsoleEngine::Impl {
  ConsoleOptions o;
  PredictorFactory make;
  runtime::TripleBuffer<Pointer> pointer;
  std::mutex pointer_writers;
  runtime::TripleBuffer<ConsoleState> state;
  std::atomic<bool> guidance{true};
  std::atomic<double> gain{1.0};
  std::atomic<bool> stop{false}, restart{false};
  mutable std::mutex task_mutex;
  std::string scene;
  int objects{4};
  std::unique_ptr<runtime::SpscRing<Row, 4096>> rows = std::make_unique<runtime::SpscRing<Row, 4096>>();
  std::thread loop, recorder;
  std::mutex recorded_mutex;
  std::vector<std::string> recorded_new;
  std::atomic<int> recorded{0};
  std::atomic<bool> loop_done{false};

  void runLoop();
  void runReplay();
  void runRecorder();
};

ConsoleEngine::ConsoleEngine(ConsoleOptions options, PredictorFactory predictor) : impl_(std::make_unique<Impl>()) {
  impl_->o = std::move(options);
  impl_->make = std::move(predictor);
  impl_->scene = impl_->o.scene;
  impl_->objects = impl_->o.objects;
  if (!impl_->o.record_dir.empty()) std::filesystem::create_directories(impl_->o.record_dir);
}

ConsoleEngine::~ConsoleEngine() { stop(); }

void ConsoleEngine::start() {
  impl_->stop = false;
  impl_->loop_done = false;
  impl_->loop = std::thread([this] { impl_->runLoop(); });
  impl_->recorder = std::thread([this] { impl_->runRecorder(); });
}

void ConsoleEngine::stop() {
  impl_->stop = true;
  if (impl_->loop.joinable()) impl_->loop.join();
  if (impl_->recorder.joinable()) impl_->recorder.join();
}

void ConsoleEngine::setInput(const InputMsg& in) {
  const std::lock_guard<std::mutex> lock(impl_->pointer_writers);
  impl_->pointer.write({in, nowS()});
}

void ConsoleEngine::releaseInput() {
  const std::lock_guard<std::mutex> lock(impl_->pointer_writers);
  Pointer p = {InputMsg{}, nowS()};
  p.in.seq = -1;
  impl_->pointer.write(p);
}

void ConsoleEngine::setSettings(const SettingsMsg& s) {
  if (s.guidance) impl_->guidance = *s.guidance;
  if (s.gain) impl_->gain = *s.gain;
}

void ConsoleEngine::setTask(const TaskMsg& t) {
  {
    const std::lock_guard<std::mutex> lock(impl_->task_mutex);
    if (t.scene) impl_->scene = *t.scene;
    if (t.objects) impl_->objects = *t.objects;
    if (t.moving && *t.moving) impl_->scene = "dynamic";
  }
  impl_->restart = true;
}

void ConsoleEngine::reset() { impl_->restart = true; }

const ConsoleOptions& ConsoleEngine::options() const noexcept { return impl_->o; }

bool ConsoleEngine::latest(ConsoleState& out) {
  if (!impl_->state.update()) return false;
  out = impl_->state.latest();
  return true;
}

std::vector<std::string> ConsoleEngine::takeRecorded() {
  const std::lock_guard<std::mutex> lock(impl_->recorded_mutex);
  return std::exchange(impl_->recorded_new, {});
}

std::string ConsoleEngine::sceneName() const {
  const std::lock_guard<std::mutex> lock(impl_->task_mutex);
  return impl_->scene;
}

void ConsoleEngine::Impl::runReplay() {
  const Trial& tr = *o.replay;
  session::SessionConfig sc = o.session;
  sc.prediction_mode = session::PredictionMode::Inline;  // the same probabilities on every pass
  std::vector<Eigen::Vector3d> objs(static_cast<std::size_t>(tr.num_objects));
  while (!stop) {
    session::Session session(make(), sc);
    session.setHandle(Pose{});
    session.setClutch(true);
    const auto wall0 = Clock::now();
    const double dt = session.devicePeriod();
    std::size_t row = 0;
    bool fed = false;
    for (long i = 0; !stop && static_cast<double>(i) * dt <= tr.t.back(); ++i) {
      const double t = static_cast<double>(i) * dt;
      session::waitUntil(wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t)), 150.0);
      while (row + 1 < tr.rows() && tr.t[row + 1] <= t) ++row, fed = false;
      if (!fed) {
        Pose ee;
        ee.position = tr.ee_position[row];
        if (tr.has_orientation) ee.orientation = tr.ee_orientation[row];
        for (int k = 0; k < tr.num_objects; ++k) objs[static_cast<std::size_t>(k)] = tr.object(row, k);
        session.setEePose(t, ee);
        session.setObjects(t, objs);
        fed = true;
      }
      const auto& out = session.tick(t);
      ConsoleState& s = state.writeSlot();
      s.replay = true;
      s.replay_duration = tr.t.back();
      s.t = t;
      s.count = std::min(tr.num_objects, runtime::kMaxObjects);
      for (int k = 0; k < s.count; ++k) {
        s.objects[k] = objs[static_cast<std::size_t>(k)];
        s.probabilities[k] = out.probabilities[k];
      }
      s.goal = out.control.goal;
      s.prompted = tr.goal[row];
      s.force_device = out.control.force;
      s.force_world = sc.runtime.control.shaping.device_to_robot * out.control.force;
      s.ee = session.ee();
      s.clutch = true;
      s.guidance = guidance;
      s.fault = out.control.fault;
      s.trial_time = t;
      s.contact_time = -1.0;
      s.loop_rate = 1.0 / dt;
      state.publish();
    }
    for (int i = 0; i < 100 && !stop; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));  // a pause, then again
  }
  loop_done = true;
}

void ConsoleEngine::Impl::runLoop() {
  if (o.replay) return runReplay();
  Rng rng(static_cast<std::uint64_t>(o.seed));
  session::RealtimeConfig rt;
  (void)session::enableRealtime(rt);
  long overruns = 0;
  while (!stop) {
    std::string scene_name;
    int n = 4;
    {
      const std::lock_guard<std::mutex> lock(task_mutex);
      scene_name = scene;
      n = objects;
    }
    const sim::SceneSpec spec = sim::makeScene(scene_name, rng, n);
    session::Session session(make(), o.session);
    sim::SimConfig sc;
    sc.session = o.session;
    session::KinematicUr5 plant(sim::startJoints(sc, rng), session.kinematics().params());
    VirtualHandle hand(pointer, o.handle, guidance, gain, o.input_timeout, rng.next());
    restart = false;
    const auto wall0 = Clock::now();
    double window_start = 0.0, late_max = 0.0, shown_late = 0.0, shown_rate = 0.0;
    long window_periods = 0;
    bool clutch = false;
    double press_t = 0.0, contact = -1.0;
    Row row;
    const session::SceneSource source = [&](double t, std::vector<Object>& out) {
      spec.objectsAt(t, out);
      return true;
    };
    const session::LoopObserver observer = [&](const session::LoopEvent& e) {
      if (stop || restart) return false;
      const auto deadline = wall0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(e.t));
      session::waitUntil(deadline, rt.spin_us);
      const double late_us = std::chrono::duration<double, std::micro>(Clock::now() - deadline).count();
      late_max = std::max(late_max, late_us);
      if (late_us > 1e6 * session.devicePeriod()) ++overruns;
      ++window_periods;
      if (e.t - window_start >= 1.0) {
        shown_rate = static_cast<double>(window_periods) / (e.t - window_start);
        shown_late = late_max;
        window_start = e.t;
        window_periods = 0;
        late_max = 0.0;
      }
      const bool pressed = e.handle.clutch;
      if (pressed && !clutch) press_t = e.t, contact = -1.0;
      const int count = std::min(static_cast<int>(e.objects.size()), runtime::kMaxObjects);
      const int prompted = e.handle.goal;
      if (pressed && contact < 0 && prompted >= 0 && prompted < count) {
        const Eigen::Vector3d d = e.session.ee().position - e.objects[static_cast<std::size_t>(prompted)].center;
        if (d.head<2>().norm() < o.contact_radius && d.z() < o.contact_height) contact = e.t - press_t;
      }
      ConsoleState& s = state.writeSlot();
      s.t = e.t;
      s.count = count;
      for (int k = 0; k < count; ++k) {
        s.objects[k] = e.objects[static_cast<std::size_t>(k)].center;
        s.probabilities[k] = e.out.probabilities[k];
      }
      s.goal = e.out.control.goal;
      s.prompted = prompted;
      s.force_device = e.out.control.force;
      s.force_world = o.session.runtime.control.shaping.device_to_robot * e.out.control.force;
      s.ee = e.session.ee();
      s.handle = e.handle.handle.position;
      s.pointer = hand.pointerTarget();
      s.q = plant.joints();
      s.clutch = pressed;
      s.guidance = guidance;
      s.gain = gain;
      s.fault = e.out.control.fault;
      s.robot = e.session.command().status;
      s.command_valid = e.session.command().valid;
      s.robot_target = e.session.command().target.position;
      s.seq = hand.seq();
      s.trial_time = pressed ? e.t - press_t : 0.0;
      s.contact_time = contact;
      s.loop_rate = shown_rate;
      s.late_max_us = shown_late;
      s.overruns = overruns;
      s.input_timeouts = hand.inputTimeouts();
      s.recorded = recorded.load(std::memory_order_relaxed);
      state.publish();
      if (!o.record_dir.empty() && (e.out.robot_period || pressed != clutch)) {
        row.t = e.t;
        row.ee = e.session.ee();
        row.count = count;
        for (int k = 0; k < count; ++k) row.objects[k] = s.objects[k];
        row.clutch = pressed;
        row.prompted = prompted;
        (void)rows->push(row);
      }
      clutch = pressed;
      return true;
    };
    (void)session::runClosedLoop(session, plant, hand, source, 1e9, observer);
  }
  // The last row says the clutch is released, so the recorder closes an open trial.
  Row last;
  last.clutch = false;
  while (!rows->push(last)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  loop_done = true;
}

void ConsoleEngine::Impl::runRecorder() {
  Row r;
  Trial trial;
  bool open = false;
  int counter = 0;
  const auto close = [&] {
    open = false;
    if (trial.rows() < 2) return;
    const double t0 = trial.t.front();
    for (auto& t : trial.t) t -= t0;
    try {
      const std::string path = uniquePath(o.record_dir, counter);
      writeTrialCsv(path, trial, false);
      recorded.fetch_add(1);
      const std::lock_guard<std::mutex> lock(recorded_mutex);
      recorded_new.push_back(path);
    } catch (const std::exception& e) {
      const std::lock_guard<std::mutex> lock(recorded_mutex);
      recorded_new.push_back(std::string("error: ") + e.what());
    }
  };
  for (;;) {
    if (!rows->pop(r)) {
      if (loop_done) break;  // the loop pushed its last row before saying so
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      continue;
    }
    if (r.clutch && !open) {
      trial = Trial{};
      trial.num_objects = r.count;
      trial.has_orientation = true;
      trial.setMeta("source", "intentguide console");
      trial.setMeta("scene", scene);
      trial.setMeta("goal_source", "the prompted object");
      open = r.count > 0;
    }
    if (open && r.clutch) {
      if (r.count != trial.num_objects || (trial.rows() && r.t <= trial.t.back())) continue;
      trial.t.push_back(r.t);
      trial.ee_position.push_back(r.ee.position);
      trial.ee_orientation.push_back(r.ee.orientation);
      trial.goal.push_back(r.prompted);
      for (int k = 0; k < r.count; ++k) trial.object_position.push_back(r.objects[k]);
    }
    if (open && !r.clutch) close();
  }
  if (open) close();
}

}  // namespace intentguide::console
