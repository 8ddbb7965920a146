#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "intentguide/core/trial.hpp"

namespace intentguide::apps {

/// `names` with "all" in front (the --method choices of evaluate and plot).
inline std::vector<std::string> withAll(const std::vector<std::string>& names) {
  std::vector<std::string> v{"all"};
  v.insert(v.end(), names.begin(), names.end());
  return v;
}

/// Moves a trial's EE point to the tool point, as the runtime reads it: `--tcp-offset` m along
/// the tool axis, or the session config's `tcp_m` (EE frame; `config_file` names it). Both set:
/// InputError naming the file and the key.
void moveToToolPoint(Trial& trial, double tcp_offset, const Eigen::Vector3d& config_tcp, const std::string& config_file);

/// evaluate's and plot's `--resample linear|hold` into `mode` (how trials reach the 100 Hz grid).
void addResampleOption(CLI::App* cmd, std::string& mode);
/// The Resample that addResampleOption's value names.
[[nodiscard]] inline Resample resampleMode(const std::string& mode) { return mode == "hold" ? Resample::Hold : Resample::Linear; }

/// Multiplies the trials' positions by `position_scale` (`--position-scale`: 0.001 for files in
/// millimetres), then warns on stderr, once, when some still do not look like metres
/// (positionUnitsWarning): how many, and the first one's message.
void toMetres(std::vector<Trial>& trials, double position_scale);

/// Subcommand name -> action run after parsing (returns the exit code).
using Registry = std::map<std::string, std::function<int()>>;

void addSimulate(CLI::App& app, Registry& registry);
void addCheck(CLI::App& app, Registry& registry);
void addDemo(CLI::App& app, Registry& registry);
void addPlot(CLI::App& app, Registry& registry);
void addEvaluate(CLI::App& app, Registry& registry);
void addImportKeras(CLI::App& app, Registry& registry);
void addTrain(CLI::App& app, Registry& registry);
void addBench(CLI::App& app, Registry& registry);
void addExperiment(CLI::App& app, Registry& registry);
void addConfig(CLI::App& app, Registry& registry);
void addPerceive(CLI::App& app, Registry& registry);
void addBag2Trials(CLI::App& app, Registry& registry);
void addSweep(CLI::App& app, Registry& registry);
void addConsole(CLI::App& app, Registry& registry);
/// `intentguide console ...`: runs the intentguide-console program beside this one (see
/// apps/CMakeLists.txt for why it is a program of its own). Returns only on failure.
int execConsole(int argc, char** argv);

}  // namespace intentguide::apps
