#pragma once
// The standard picture of one trial: top view of the EE path among the objects, EE speed,
// and distance and direction angle to every object over time.
#include "intentguide/core/trial.hpp"
#include "intentguide/report/svg_plot.hpp"

namespace intentguide::report {

[[nodiscard]] Figure trialFigure(const Trial& trial);

}  // namespace intentguide::report
