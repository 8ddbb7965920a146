// intentguide-console: the program behind `intentguide console` (apps/CMakeLists.txt says why
// it is separate). Same command line: intentguide-console console [options].
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "intentguide/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"intentguide console: drive the simulated UR5 from a browser"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "intentguide " INTENTGUIDE_VERSION_STRING);
  intentguide::apps::Registry registry;
  intentguide::apps::addConsole(app, registry);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return registry.at("console")();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "intentguide console: error: %s\n", e.what());
    return 2;
  }
}
