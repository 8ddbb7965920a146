// `intentguide bench`: the engine against LibTorch and the FMA bound, fusion, the guidance
// step and the session's device loop, all in one run (ratios within the run).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include <thread>

#include "intentguide/experiments/experiments.hpp"
#include "intentguide/intent/engine.hpp"
#include "intentguide/intent/fma_peak.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/intent/trajectron.hpp"
#include "intentguide/runtime/settings.hpp"
#include "intentguide/session/realtime.hpp"
#include "intentguide/session/session.hpp"
#ifdef INTENTGUIDE_HAVE_TORCH
#include "intentguide/training/trainer.hpp"
#endif

namespace intentguide::experiments {
namespace {

template <class F>
double medianMicros(int reps, F&& f) {
  std::vector<double> t;
  t.reserve(static_cast<std::size_t>(reps));
  f();  // warm-up
  for (int i = 0; i < reps; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(t.size() / 2), t.end());
  return t[t.size() / 2];
}

}  // namespace

int runBench(const BenchOptions& options) {
  const BenchOptions* opt = &options;
  intent::enableFlushToZero();
  Rng rng(1);
  auto net = std::make_shared<const intent::Network>(intent::randomThesisNetwork(rng, 2));
  nlohmann::ordered_json j;
  auto engineAt = [&](int n) {
    intent::InferenceEngine e(net, n, 40);
    std::vector<float> in(static_cast<std::size_t>(n) * 80), out(static_cast<std::size_t>(n));
    for (auto& v : in) v = static_cast<float>(rng.uniform(-1, 1));
    return medianMicros(opt->reps, [&] { e.forward(in.data(), n, 40, out.data()); });
  };
  j["intent_n1_us"] = engineAt(1);
  j["intent_n7_us"] = engineAt(7);
  j["intent_n50_us"] = engineAt(50);
  {
    // The streaming variant: one step of 7 objects with the state carried (the same layers,
    // the last LSTM returning sequences).
    std::vector<intent::Layer> layers = net->layers();
    std::get<intent::LstmLayer>(layers[1]).return_sequences = true;
    intent::InferenceEngine e(std::make_shared<const intent::Network>(2, layers), 7, 1);
    std::vector<float> in(14), out(7);
    for (auto& v : in) v = static_cast<float>(rng.uniform(-1, 1));
    j["stream_step_n7_us"] = medianMicros(std::max(1000, opt->reps * 10), [&] { e.step(in.data(), 7, out.data()); });
  }
#ifdef INTENTGUIDE_HAVE_TORCH
  {
    training::TorchReference ref(*net);
    std::vector<float> in(7 * 80), out(7);
    for (auto& v : in) v = static_cast<float>(rng.uniform(-1, 1));
    j["torch_n7_us"] = medianMicros(std::max(20, opt->reps / 4), [&] { ref.forward(in.data(), 7, 40, out.data()); });
  }
#endif
  const double macs = static_cast<double>(net->multiplyAdds(40, 7));
  std::vector<double> peaks;
  peaks.reserve(5);
  for (int i = 0; i < 5; ++i) peaks.push_back(2.0 * intent::measureFmaPeakGflops());
  std::sort(peaks.begin(), peaks.end());
  const double peak = peaks[2];
  j["macs_n7"] = macs;
  j["fma_peak_gflops"] = peak;
  j["bound_n7_us"] = 2.0 * macs / (peak * 1e3);
  j["engine_vs_bound_n7"] = j["intent_n7_us"].get<double>() / j["bound_n7_us"].get<double>();
  if (j.contains("torch_n7_us")) j["torch_over_engine_n7"] = j["torch_n7_us"].get<double>() / j["intent_n7_us"].get<double>();
  // The shipped method (fusion) on 7 objects, one prediction, against the LSTM window forward
  // measured above in the same run; and its share of one core at the 10 ms prediction period.
  // fusion-lstm (fusion × the windowed LSTM, on the same network) likewise.
  {
    std::vector<Eigen::Vector3d> objects(7);
    for (int k = 0; k < 7; ++k) objects[static_cast<std::size_t>(k)] = Eigen::Vector3d(0.5 + 0.02 * k, -0.3 + 0.1 * k, 0.05);
    intent::IntentModel model;
    model.network = net;
    auto timePredictor = [&](intent::Predictor& p, int reps) {
      auto* predictor = &p;
      predictor->reset(7);
      double probs[7];
      double t = 0.0;
      auto step = [&] {
        t += 0.01;
        intent::Sample s;
        s.t = t;
        s.ee = Eigen::Vector3d(0.25 + 0.002 * std::fmod(t, 10.0), 0.1, 0.3);  // 2 mm per sample: an evidence step each
        s.rotation = Eigen::Quaterniond(Eigen::AngleAxisd(0.1 * t, Eigen::Vector3d::UnitX()));
        s.has_rotation = true;
        s.objects = objects.data();
        s.count = 7;
        (void)predictor->update(s, probs);
      };
      for (int i = 0; i < model.window; ++i) step();  // the LSTM's window fills
      return medianMicros(reps, step);
    };
    auto timeMethod = [&](const std::string& name, int reps) {
      intent::MethodOptions mo;
      mo.model = &model;
      mo.max_objects = 7;
      return timePredictor(*intent::makeMethod(name, mo), reps);
    };
    j["fusion_n7_us"] = timeMethod("fusion", std::max(1000, opt->reps * 10));
    j["lstm_over_fusion_n7"] = j["intent_n7_us"].get<double>() / j["fusion_n7_us"].get<double>();
    j["fusion_core_share_at_10ms"] = j["fusion_n7_us"].get<double>() / 1e4;
    j["fusion_lstm_n7_us"] = timeMethod("fusion-lstm", opt->reps);
    j["fusion_lstm_core_share_at_10ms"] = j["fusion_lstm_n7_us"].get<double>() / 1e4;
    // The Robot Trajectron-style baseline (the trained shape, random weights): one update.
    Rng trajectron_rng(5);
    j["trajectron_n7_us"] =
        timePredictor(*intent::makeTrajectron(intent::randomTrajectron(trajectron_rng), 7), std::max(1000, opt->reps * 10));
    j["trajectron_over_fusion_n7"] = j["trajectron_n7_us"].get<double>() / j["fusion_n7_us"].get<double>();
  }
  // One guidance update (fault checks, dual-phase force, shaping), single-threaded.
  {
    runtime::GuidanceStage g(runtime::SharedControlConfig{});
    runtime::InputSnapshot in;
    in.count = 7;
    for (int k = 0; k < 7; ++k) in.objects[k] = Eigen::Vector3d(0.5 + 0.02 * k, -0.3 + 0.1 * k, 0.05);
    in.clutch = true;
    in.ee_stamp = 0.0;
    runtime::PredictionResult p;
    p.count = 7;
    p.goal = 3;
    p.stamp = 0.0;
    std::fill_n(p.probabilities, 7, 0.1);
    p.probabilities[3] = 0.4;
    double t = 0.0;
    j["guidance_step_us"] = medianMicros(std::max(1000, opt->reps * 10), [&] {
      in.ee_position = Eigen::Vector3d(0.3 + 1e-7 * t, 0.1, 0.3);
      (void)g.guide(t, 1e-3, in, p);
    });
  }
  // The session's device loop for `loop_seconds` each way: 1 kHz ticks on a thread of their
  // own, LSTM prediction of 7 objects every 10 ms on the session's prediction thread, EE at
  // 125 Hz. Reference in the same run: plain sleep_until on the normal scheduler; then
  // SCHED_FIFO + mlockall (where permitted) and a spin before each deadline.
  intent::IntentModel m;
  m.network = net;
  auto runLoop = [&](bool realtime) {
    session::SessionConfig sc;
    sc.prediction_mode = session::PredictionMode::Thread;
    session::Session ses(std::make_unique<intent::LstmPredictor>(m, 7), sc);
    std::vector<Eigen::Vector3d> objects;
    objects.reserve(7);
    for (int k = 0; k < 7; ++k) objects.emplace_back(0.5 + 0.02 * k, -0.3 + 0.1 * k, 0.05);
    ses.setClutch(true);
    session::PeriodicWait wait(1e-3, realtime ? session::RealtimeConfig{}.spin_us : 0.0);
    std::string rt_message;
    std::thread loop([&] {
      if (realtime) rt_message = session::enableRealtime({}).message;
      const long n = std::lround(opt->loop_seconds * 1000.0);
      for (long i = 0; i < n; ++i) {
        (void)wait.wait();
        const double t = static_cast<double>(i) * 1e-3;
        if (i % 8 == 0) {
          Pose ee;
          ee.position = Eigen::Vector3d(0.25 + 0.05 * t, 0.1, 0.3);
          ses.setEePose(t, ee);
        }
        if (i % 100 == 0) ses.setObjects(t, objects);
        (void)ses.tick(t);
      }
    });
    loop.join();
    return std::make_pair(wait.stats().jitter(), rt_message);
  };
  const auto [plain, plain_msg] = runLoop(false);
  const auto [rt, rt_msg] = runLoop(true);
  j["loop_seconds"] = opt->loop_seconds;
  j["loop_period_jitter_p50_us"] = rt.p50_us;
  j["loop_period_jitter_p99_us"] = rt.p99_us;
  j["loop_period_jitter_max_us"] = rt.max_us;
  j["loop_sleep_until_jitter_p99_us"] = plain.p99_us;
  j["loop_sleep_until_jitter_max_us"] = plain.max_us;
  j["loop_jitter_p99_ratio"] = plain.p99_us > 0 ? rt.p99_us / plain.p99_us : 0.0;
  if (!opt->json) fmt::print("{}\n", rt_msg);
  if (opt->json) {
    fmt::print("{}\n", j.dump());
    return 0;
  }
  fmt::print("intent engine, thesis network (LSTM100-LSTM50-Dense20-Dense1), window 40, medians of {} runs\n", opt->reps);
  for (const auto& [k, v] : j.items()) fmt::print("  {:<22} {:.4g}\n", k, v.get<double>());
  return 0;
}

}  // namespace intentguide::experiments
