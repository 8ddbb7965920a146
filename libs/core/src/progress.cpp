#include "intentguide/core/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <utility>

namespace intentguide {

ProgressBar::ProgressBar(std::string label, std::size_t total, std::string unit, bool enabled)
    : label_(std::move(label)),
      total_(total),
      unit_(std::move(unit)),
      enabled_(enabled),
      tty_(isatty(fileno(stderr)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {
  if (enabled_ && tty_) draw(false);
}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::tick(std::size_t n, const std::string& note) {
  done_ += n;
  if (!note.empty()) note_ = note;
  const auto now = std::chrono::steady_clock::now();
  // A terminal gets a redrawn bar; a log file a line at most every 10 s.
  const auto every = tty_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(10000);
  if (enabled_ && (now - last_draw_ > every || (tty_ && done_ >= total_))) {
    last_draw_ = now;
    draw(false);
  }
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (enabled_) draw(true);
}

void ProgressBar::draw(bool final) {
  constexpr int width = 30;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double frac = total_ > 0 ? static_cast<double>(done_) / static_cast<double>(total_) : 1.0;
  const int filled = static_cast<int>(std::lround(frac * width));
  std::string bar(static_cast<std::size_t>(filled > width ? width : filled), '#');
  bar.resize(width, '.');
  std::string eta;
  if (done_ > 0 && done_ < total_)
    eta = fmt::format(" ETA {:.0f}s", elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_));
  const std::string line = fmt::format("{} [{}] {}/{} {} {:.1f}s{}{}{}", label_, bar, done_, total_, unit_, elapsed, eta,
                                       note_.empty() ? "" : "  ", note_);
  if (tty_)
    std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), final ? "\n" : "");
  else
    std::fprintf(stderr, "%s\n", line.c_str());
  std::fflush(stderr);
}

}  // namespace intentguide
