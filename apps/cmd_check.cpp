#include <fmt/format.h>

#include <memory>

#include "commands.hpp"
#include "intentguide/core/trial.hpp"

namespace intentguide::apps {

void addCheck(CLI::App& app, Registry& registry) {
  auto files = std::make_shared<std::vector<std::string>>();
  auto* cmd = app.add_subcommand("check", "Validate trial CSV files against the trial contract");
  cmd->add_option("files", *files, "Trial files")->required();
  registry["check"] = [files] {
    for (const auto& f : *files) {
      const Trial t = readTrialCsv(f);
      fmt::print("{}: ok, {} rows, {:.3f} s, {} objects, {}\n", f, t.rows(), t.t.back() - t.t.front(), t.num_objects,
                 t.has_orientation ? "with orientation" : "position only");
      if (const std::string w = positionUnitsWarning(t); !w.empty()) fmt::print("warning: {}\n", w);
    }
    return 0;
  };
}

}  // namespace intentguide::apps
