// intentguide console: a person drives the simulated UR5 from a browser (console/web), sees
// the intent, feels the guidance through a virtual handle, records trials.
#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <random>
#include <thread>

#include "commands.hpp"
#include "intentguide/console/engine.hpp"
#include "intentguide/console/server.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/intent/lstm_predictor.hpp"
#include "intentguide/intent/methods.hpp"
#include "intentguide/session/parameters.hpp"
#include "intentguide/sim/scenes.hpp"
#include "intentguide/sim/trial_runner.hpp"

namespace intentguide::apps {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void onConsoleSignal(int) { g_stop = true; }

// The page: INTENTGUIDE_WEB, beside the executable in the build tree (build/console-web), or
// installed (<prefix>/share/intentguide/console).
std::string findWebRoot(const std::string& given) {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (!given.empty()) candidates.emplace_back(given);
  // NOLINTNEXTLINE(concurrency-mt-unsafe): read once at start-up
  if (const char* env = std::getenv("INTENTGUIDE_WEB")) candidates.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    candidates.push_back(exe.parent_path().parent_path() / "console-web");
    candidates.push_back(exe.parent_path().parent_path() / "share" / "intentguide" / "console");
  }
  for (const auto& c : candidates)
    if (fs::exists(c / "index.html") && fs::exists(c / "node_modules" / "three" / "build" / "three.module.js")) return c.string();
  throw std::runtime_error(
      "the console's page was not found (index.html with node_modules/three): build the target console_web "
      "(npm), or give --web DIR");
}

std::string randomToken() {
  std::random_device rd;
  return fmt::format("{:08x}{:08x}{:08x}", rd(), rd(), rd());
}

}  // namespace

void addConsole(CLI::App& app, Registry& registry) {
  struct Options {
    std::string scene{"training"}, model, bind{"127.0.0.1"}, web, record{"console-trials"}, config, replay;
    int objects{4}, port{8080}, seed{1};
    double duration{0.0}, input_timeout{console::ConsoleOptions{}.input_timeout};
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("console", "Drive the simulated UR5 from a browser: intent, guidance, recording");
  cmd->add_option("--scene", o->scene, "scene: " + fmt::format("{}", fmt::join(sim::sceneNames(), ", ")))->capture_default_str();
  cmd->add_option("--objects", o->objects, "objects of the random scene")->check(CLI::Range(1, 7))->capture_default_str();
  cmd->add_option("--model", o->model,
                  "model file (.igm) when the config says intent.method: lstm, lstm+filter or fusion-lstm (an intent model), or "
                  "trajectron (train --trajectron); default: the shipped one");
  cmd->add_option("--config", o->config, "session YAML (config/intentguide.yaml)");
  cmd->add_option("--port", o->port, "port (0: any free one)")->check(CLI::Range(0, 65535))->capture_default_str();
  cmd->add_option("--bind", o->bind, "address to listen on; not loopback: a token is printed and required")
      ->capture_default_str();
  cmd->add_option("--record", o->record, "folder for the recorded trials (one CSV per clutch press, never overwritten)")
      ->capture_default_str();
  cmd->add_option("--web", o->web, "the page's folder (default: found beside the program)");
  cmd->add_option("--seed", o->seed, "seed of scenes and prompts")->capture_default_str();
  cmd->add_option("--duration", o->duration, "s; > 0: stop after this long (tests)");
  cmd->add_option("--input-timeout", o->input_timeout,
                  "s without input from the controlling page (a frozen tab) before the clutch is released")
      ->check(CLI::Range(0.05, 60.0))
      ->capture_default_str();
  cmd->add_option("--replay", o->replay,
                  "play this trial file (EE and objects) with the predictor's probabilities, over and over")
      ->check(CLI::ExistingFile);
  registry["console"] = [o]() -> int {
    std::signal(SIGINT, onConsoleSignal);
    std::signal(SIGTERM, onConsoleSignal);
    console::ConsoleOptions co;
    co.scene = o->scene;
    co.objects = o->objects;
    co.seed = o->seed;
    co.input_timeout = o->input_timeout;
    co.record_dir = o->replay.empty() ? o->record : "";
    if (!o->replay.empty()) co.replay = std::make_shared<const Trial>(readTrialCsv(o->replay));
    co.session = o->config.empty() ? sim::simSessionConfig() : session::loadSessionConfig(o->config);
    if (o->config.empty() && !co.replay) co.session.runtime.intent.fusion.approach_m = console::kPointerApproachM;
    co.session.prediction_mode = session::PredictionMode::Thread;
    const std::shared_ptr<intent::IntentModel> model = runtime::loadIntentModel(co.session.runtime.intent, o->model, "--model");
    const std::shared_ptr<intent::TrajectronModel> trajectron =
        runtime::loadTrajectronModel(co.session.runtime.intent, o->model, "--model");
    const auto settings = co.session.runtime.intent;
    console::ConsoleEngine engine(co, [settings, model, trajectron] {
      return runtime::makeIntentPredictor(settings, model.get(), runtime::kMaxObjects, trajectron.get());
    });
    console::ServerOptions so;
    so.bind = o->bind;
    so.port = o->port;
    so.web_root = findWebRoot(o->web);
    const bool loopback = o->bind == "127.0.0.1" || o->bind == "localhost";
    if (!loopback) so.token = randomToken();
    console::ConsoleServer server(so, engine, [](const std::string& line) { fmt::print(stderr, "console: {}\n", line); });
    engine.start();
    const std::string host = loopback ? "127.0.0.1" : o->bind;
    fmt::print("intentguide console: http://{}:{}/{}\n", host, server.port(), so.token.empty() ? "" : "?token=" + so.token);
    if (o->replay.empty())
      fmt::print("  scene {}, intent method {}, trials recorded in {}\n", o->scene, runtime::toString(settings.method),
                 o->record);
    else
      fmt::print("  replaying {} ({:.2f} s), intent method {}\n", o->replay, co.replay->t.back(),
                 runtime::toString(settings.method));
    std::fflush(stdout);
    const auto start = std::chrono::steady_clock::now();
    while (!g_stop && (o->duration <= 0 || std::chrono::steady_clock::now() - start < std::chrono::duration<double>(o->duration)))
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    engine.stop();
    return 0;
  };
}

}  // namespace intentguide::apps
