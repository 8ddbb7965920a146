#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "intentguide/perception/config.hpp"
#include "intentguide/session/parameters.hpp"

namespace intentguide::apps {

void addConfig(CLI::App& app, Registry& registry) {
  auto file = std::make_shared<std::string>();
  auto perception = std::make_shared<bool>(false);
  auto* cmd =
      app.add_subcommand("config", "Print the default session configuration, or check FILE and print its effective values");
  cmd->add_option("file", *file, "YAML configuration to check");
  cmd->add_flag("--perception", *perception, "the perception configuration (config/perception.yaml) instead");
  registry["config"] = [file, perception] {
    if (*perception) {
      const auto c = file->empty() ? perception::PerceptionConfig{} : perception::loadPerceptionConfig(*file);
      fmt::print("{}", perception::formatPerceptionConfig(c));
      return 0;
    }
    const session::SessionConfig c = file->empty() ? session::SessionConfig{} : session::loadSessionConfig(*file);
    fmt::print("{}", session::formatSessionConfig(c));
    return 0;
  };
}

}  // namespace intentguide::apps
