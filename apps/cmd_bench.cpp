#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>

#include <thread>
#include "commands.hpp"
#include "intentguide/intent/engine.hpp"
#include "intentguide/intent/fma_peak.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/runtime/threaded_runtime.hpp"
#ifdef INTENTGUIDE_HAVE_TORCH
#include "intentguide/training/trainer.hpp"
#endif

namespace intentguide::apps {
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

void addBench(CLI::App& app, Registry& registry) {
  struct Options {
    bool json{false};
    int reps{200};
    double loop_seconds{5.0};
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("bench", "Time the intent engine against LibTorch and the FMA bound (medians, one run)");
  cmd->add_flag("--json", opt->json, "Print one JSON object");
  cmd->add_option("--loop-seconds", opt->loop_seconds, "Length of the threaded loop run (s)")
      ->check(CLI::Range(0.5, 600.0))
      ->capture_default_str();
  cmd->add_option("--reps", opt->reps, "Timed repetitions per figure")->check(CLI::Range(5, 100000))->capture_default_str();
  registry["bench"] = [opt] {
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
    {
      auto fusion = intent::makeFusion();
      fusion->reset(7);
      std::vector<Eigen::Vector3d> objects(7);
      for (int k = 0; k < 7; ++k) objects[static_cast<std::size_t>(k)] = Eigen::Vector3d(0.5 + 0.02 * k, -0.3 + 0.1 * k, 0.05);
      double probs[7];
      double t = 0.0;
      j["fusion_n7_us"] = medianMicros(std::max(1000, opt->reps * 10), [&] {
        t += 0.01;
        intent::Sample s;
        s.t = t;
        s.ee = Eigen::Vector3d(0.25 + 0.002 * std::fmod(t, 10.0), 0.1, 0.3);  // 2 mm per sample: an evidence step each
        s.has_rotation = true;
        s.objects = objects.data();
        s.count = 7;
        (void)fusion->update(s, probs);
      });
      j["lstm_over_fusion_n7"] = j["intent_n7_us"].get<double>() / j["fusion_n7_us"].get<double>();
      j["fusion_core_share_at_10ms"] = j["fusion_n7_us"].get<double>() / 1e4;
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
    // The threaded loop for `loop_seconds`: guidance at 1 kHz, LSTM prediction of 7 objects every 10 ms.
    {
      intent::IntentModel m;
      m.network = net;
      runtime::ThreadedRuntime rt(std::make_unique<intent::LstmPredictor>(m, 7), runtime::RuntimeConfig{});
      runtime::InputSnapshot in;
      in.count = 7;
      for (int k = 0; k < 7; ++k) in.objects[k] = Eigen::Vector3d(0.5 + 0.02 * k, -0.3 + 0.1 * k, 0.05);
      in.clutch = true;
      rt.start(7);
      const auto t0 = std::chrono::steady_clock::now();
      while (std::chrono::steady_clock::now() - t0 < std::chrono::duration<double>(opt->loop_seconds)) {
        const double s = rt.now();
        in.ee_position = Eigen::Vector3d(0.25 + 0.05 * s, 0.1, 0.3);
        in.ee_stamp = s;
        rt.setInputs(in);
        std::this_thread::sleep_for(std::chrono::milliseconds(8));  // a 125 Hz robot
      }
      rt.stop();
      const auto gc = rt.guidanceStats().compute(), gj = rt.guidanceStats().jitter(), pc = rt.predictionStats().compute();
      j["loop_seconds"] = opt->loop_seconds;
      j["loop_guidance_iterations"] = gc.samples;
      j["loop_guidance_p50_us"] = gc.p50_us;
      j["loop_guidance_p99_us"] = gc.p99_us;
      j["loop_guidance_max_us"] = gc.max_us;
      j["loop_period_jitter_p50_us"] = gj.p50_us;
      j["loop_period_jitter_p99_us"] = gj.p99_us;
      j["loop_prediction_p50_us"] = pc.p50_us;
      j["loop_prediction_p99_us"] = pc.p99_us;
    }
    if (opt->json) {
      fmt::print("{}\n", j.dump());
      return 0;
    }
    fmt::print("intent engine, thesis network (LSTM100-LSTM50-Dense20-Dense1), window 40, medians of {} runs\n", opt->reps);
    for (const auto& [k, v] : j.items()) fmt::print("  {:<22} {:.4g}\n", k, v.get<double>());
    return 0;
  };
}

}  // namespace intentguide::apps
