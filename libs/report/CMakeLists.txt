intentguide_module(report
  SOURCES src/svg_plot.cpp src/trial_figure.cpp
  PUBLIC_DEPS intentguide::core
  PRIVATE_DEPS fmt::fmt)
