// intentguide command line: one subcommand per tool.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string_view>

#include "commands.hpp"
#include "intentguide/version.hpp"

int main(int argc, char** argv) {
  if (argc > 1 && std::string_view(argv[1]) == "console") return intentguide::apps::execConsole(argc, argv);
  CLI::App app{"intentguide: shared-control teleoperation with intent recognition and haptic guidance"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "intentguide " INTENTGUIDE_VERSION_STRING);
  intentguide::apps::Registry registry;
  intentguide::apps::addSimulate(app, registry);
  intentguide::apps::addCheck(app, registry);
  intentguide::apps::addDemo(app, registry);
  intentguide::apps::addPlot(app, registry);
  intentguide::apps::addEvaluate(app, registry);
  intentguide::apps::addImportKeras(app, registry);
  intentguide::apps::addTrain(app, registry);
  intentguide::apps::addBench(app, registry);
  intentguide::apps::addExperiment(app, registry);
  intentguide::apps::addConfig(app, registry);
  intentguide::apps::addPerceive(app, registry);
  intentguide::apps::addBag2Trials(app, registry);
  app.add_subcommand("console",
                     "Drive the simulated UR5 from a browser: intent, guidance, recording (intentguide console --help)")
      ->allow_extras();
  intentguide::apps::addSweep(app, registry);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    for (const auto* sub : app.get_subcommands())
      if (auto it = registry.find(sub->get_name()); it != registry.end()) return it->second();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "intentguide: error: %s\n", e.what());
    return 2;
  }
  return 0;
}
