#include <fmt/format.h>

#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "intentguide/core/error.hpp"
#include "intentguide/core/trial.hpp"
#include "intentguide/report/trial_figure.hpp"

namespace intentguide::apps {

void addPlot(CLI::App& app, Registry& registry) {
  struct Options {
    std::string file, out;
    bool force{false};
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("plot", "Draw a trial file as an SVG figure (top view, speed, distances, angles)");
  cmd->add_option("file", opt->file, "Trial CSV")->required();
  cmd->add_option("--out", opt->out, "Output SVG (default: the trial's name with .svg)");
  cmd->add_flag("--force", opt->force, "Replace an existing output file");
  registry["plot"] = [opt] {
    const Trial t = readTrialCsv(opt->file);
    std::string out = opt->out.empty() ? std::filesystem::path(opt->file).replace_extension(".svg").string() : opt->out;
    if (!opt->force && std::filesystem::exists(out))
      throw InputError(out, 0, "--out", "exists; refusing to overwrite (use --force)", "option");
    report::trialFigure(t).save(out);
    fmt::print("wrote {}\n", out);
    return 0;
  };
}

}  // namespace intentguide::apps
