#pragma once
// A terminal progress bar for long commands: drawn on stderr only when it is a terminal
// (files and CI logs get one final line instead), with count, rate and ETA.
#include <chrono>
#include <cstddef>
#include <string>

namespace intentguide {

class ProgressBar {
 public:
  /// `total` steps of `unit` (e.g. "trials"); `enabled=false` silences it entirely.
  ProgressBar(std::string label, std::size_t total, std::string unit, bool enabled = true);
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  /// Advances by `n` steps; `note` is shown after the bar (e.g. the last loss).
  void tick(std::size_t n = 1, const std::string& note = {});
  /// Draws the final state and a newline (called by the destructor if not called before).
  void finish();

 private:
  void draw(bool final);
  std::string label_;
  std::size_t total_;
  std::size_t done_{0};
  std::string unit_;
  std::string note_;
  bool enabled_;
  bool tty_;
  bool finished_{false};
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace intentguide
