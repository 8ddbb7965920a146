#include "intentguide/report/svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <stdexcept>

namespace intentguide::report {
namespace {

std::string escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// "Nice" tick step for a range (1, 2, 5 × 10^k).
double niceStep(double range, int target) {
  const double raw = range / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (raw <= m * mag) return m * mag;
  return 10.0 * mag;
}

}  // namespace

std::string paletteColor(int index) {
  static const char* colors[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7", "#D55E00", "#56B4E9",
                                 "#F0E442", "#000000", "#882255", "#44AA99", "#999999", "#332288"};
  constexpr int kColors = static_cast<int>(std::size(colors));
  return colors[static_cast<std::size_t>(((index % kColors) + kColors) % kColors)];
}

Panel::Panel(std::string title, std::string xlabel, std::string ylabel)
    : title_(std::move(title)), xlabel_(std::move(xlabel)), ylabel_(std::move(ylabel)) {}

void Panel::rect(double x0, double y0, double x1, double y1, const std::string& fill, const std::string& label) {
  shapes_.push_back({false, std::min(x0, x1), std::min(y0, y1), std::max(x0, x1), std::max(y0, y1), fill, label});
}
void Panel::circle(double cx, double cy, double r, const std::string& fill, const std::string& label) {
  shapes_.push_back({true, cx, cy, r, 0.0, fill, label});
}
void Panel::text(double x, double y, const std::string& s) { labels_.push_back({x, y, s}); }
void Panel::setLimits(double xmin, double xmax, double ymin, double ymax) {
  fixed_ = true;
  xmin_ = xmin;
  xmax_ = xmax;
  ymin_ = ymin;
  ymax_ = ymax;
}

std::string Panel::render(double ox, double oy, double w, double h) const {
  double x0 = xmin_, x1 = xmax_, y0 = ymin_, y1 = ymax_;
  if (!fixed_) {
    x0 = y0 = std::numeric_limits<double>::infinity();
    x1 = y1 = -std::numeric_limits<double>::infinity();
    auto grow = [&](double x, double y) {
      if (!std::isfinite(x) || !std::isfinite(y)) return;
      x0 = std::min(x0, x);
      x1 = std::max(x1, x);
      y0 = std::min(y0, y);
      y1 = std::max(y1, y);
    };
    for (const auto& s : series_)
      for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) grow(s.x[i], s.y[i]);
    for (const auto& s : shapes_) {
      if (s.circle) {
        grow(s.a - s.c, s.b - s.c);
        grow(s.a + s.c, s.b + s.c);
      } else {
        grow(s.a, s.b);
        grow(s.c, s.d);
      }
    }
    if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
    if (x1 - x0 < 1e-12) x0 -= 0.5, x1 += 0.5;
    if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
    const double mx = 0.05 * (x1 - x0), my = 0.08 * (y1 - y0);
    x0 -= mx, x1 += mx, y0 -= my, y1 += my;
  }
  const double left = ox + 62, right = ox + w - 14, top = oy + 30, bottom = oy + h - 46;
  double pw = right - left, ph = bottom - top;
  if (equal_) {
    const double sx = pw / (x1 - x0), sy = ph / (y1 - y0);
    if (sx > sy) {
      const double extra = (pw / sy - (x1 - x0)) / 2;
      x0 -= extra, x1 += extra;
    } else {
      const double extra = (ph / sx - (y1 - y0)) / 2;
      y0 -= extra, y1 += extra;
    }
  }
  auto X = [&](double x) { return left + (x - x0) / (x1 - x0) * pw; };
  auto Y = [&](double y) { return bottom - (y - y0) / (y1 - y0) * ph; };
  std::string out;
  out +=
      fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="#ffffff" stroke="#444" stroke-width="1"/>)"
                  "\n",
                  left, top, pw, ph);
  out += fmt::format(
      R"(<defs><clipPath id="c{0:.0f}_{1:.0f}"><rect x="{2:.1f}" y="{3:.1f}" width="{4:.1f}" height="{5:.1f}"/></clipPath></defs>)"
      "\n",
      ox, oy, left, top, pw, ph);
  // Ticks and grid.
  const double xs = niceStep(x1 - x0, 6), ys = niceStep(y1 - y0, 5);
  for (double v = std::ceil(x0 / xs) * xs; v <= x1 + 1e-12; v += xs) {
    out += fmt::format(R"(<line x1="{0:.1f}" y1="{1:.1f}" x2="{0:.1f}" y2="{2:.1f}" stroke="#e5e5e5"/>)"
                       "\n",
                       X(v), top, bottom);
    out += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-size="11" text-anchor="middle">{:g}</text>)"
                       "\n",
                       X(v), bottom + 14, std::abs(v) < 1e-12 ? 0.0 : v);
  }
  for (double v = std::ceil(y0 / ys) * ys; v <= y1 + 1e-12; v += ys) {
    out += fmt::format(R"(<line x1="{0:.1f}" y1="{1:.1f}" x2="{2:.1f}" y2="{1:.1f}" stroke="#e5e5e5"/>)"
                       "\n",
                       left, Y(v), right);
    out += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-size="11" text-anchor="end">{:g}</text>)"
                       "\n",
                       left - 4, Y(v) + 4, std::abs(v) < 1e-12 ? 0.0 : v);
  }
  out += fmt::format(R"svg(<g clip-path="url(#c{:.0f}_{:.0f})">)svg"
                     "\n",
                     ox, oy);
  for (const auto& s : shapes_) {
    if (s.circle)
      out +=
          fmt::format(R"(<ellipse cx="{:.1f}" cy="{:.1f}" rx="{:.1f}" ry="{:.1f}" fill="{}" fill-opacity="0.55" stroke="#333"/>)"
                      "\n",
                      X(s.a), Y(s.b), s.c / (x1 - x0) * pw, s.c / (y1 - y0) * ph, s.fill);
    else
      out += fmt::format(
          R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="{}" fill-opacity="0.55" stroke="#333"/>)"
          "\n",
          X(s.a), Y(s.d), X(s.c) - X(s.a), Y(s.b) - Y(s.d), s.fill);
  }
  for (const auto& s : series_) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.markers) {
      for (std::size_t i = 0; i < n; ++i)
        if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
          out += fmt::format(R"(<circle cx="{:.1f}" cy="{:.1f}" r="2.5" fill="{}"/>)"
                             "\n",
                             X(s.x[i]), Y(s.y[i]), s.color);
      continue;
    }
    std::string d;
    bool pen = false;
    for (std::size_t i = 0; i < n; ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) {
        pen = false;
        continue;
      }
      d += fmt::format("{}{:.1f},{:.1f} ", pen ? "L" : "M", X(s.x[i]), Y(s.y[i]));
      pen = true;
    }
    out += fmt::format(R"(<path d="{}" fill="none" stroke="{}" stroke-width="{:.1f}"{} stroke-linejoin="round"/>)"
                       "\n",
                       d, s.color, s.width, s.dashed ? R"( stroke-dasharray="6,4")" : "");
  }
  for (const auto& l : labels_)
    out += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-size="11">{}</text>)"
                       "\n",
                       X(l.x), Y(l.y), escape(l.s));
  out += "</g>\n";
  out += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-size="14" font-weight="bold" text-anchor="middle">{}</text>)"
                     "\n",
                     left + pw / 2, oy + 20, escape(title_));
  out += fmt::format(R"(<text x="{:.1f}" y="{:.1f}" font-size="12" text-anchor="middle">{}</text>)"
                     "\n",
                     left + pw / 2, bottom + 32, escape(xlabel_));
  out += fmt::format(
      R"svg(<text x="{0:.1f}" y="{1:.1f}" font-size="12" text-anchor="middle" transform="rotate(-90 {0:.1f} {1:.1f})">{2}</text>)svg"
      "\n",
      ox + 16, top + ph / 2, escape(ylabel_));
  // Legend.
  double ly = top + 14;
  for (const auto& s : series_) {
    if (s.label.empty()) continue;
    out += fmt::format(R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="{}" stroke-width="2.5"{}/>)"
                       R"(<text x="{:.1f}" y="{:.1f}" font-size="11">{}</text>)"
                       "\n",
                       right - 150, ly - 4, right - 130, ly - 4, s.color, s.dashed ? R"( stroke-dasharray="6,4")" : "",
                       right - 125, ly, escape(s.label));
    ly += 15;
  }
  for (const auto& s : shapes_) {
    if (s.label.empty()) continue;
    out += fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="14" height="10" fill="{}" fill-opacity="0.55" stroke="#333"/>)"
                       R"(<text x="{:.1f}" y="{:.1f}" font-size="11">{}</text>)"
                       "\n",
                       right - 147, ly - 11, s.fill, right - 125, ly, escape(s.label));
    ly += 15;
  }
  return out;
}

Figure::Figure(int columns, double panel_width, double panel_height)
    : columns_(std::max(1, columns)), pw_(panel_width), ph_(panel_height) {}

Panel& Figure::add(Panel p) {
  panels_.push_back(std::move(p));
  return panels_.back();
}

std::string Figure::svg() const {
  const int n = static_cast<int>(panels_.size());
  const int cols = std::min(columns_, std::max(1, n));
  const int rows = (n + cols - 1) / cols;
  std::string out = fmt::format(
      R"(<svg xmlns="http://www.w3.org/2000/svg" width="{0:.0f}" height="{1:.0f}" viewBox="0 0 {0:.0f} {1:.0f}" font-family="DejaVu Sans, Arial, sans-serif">)"
      "\n<rect width=\"100%\" height=\"100%\" fill=\"#fafafa\"/>\n",
      pw_ * cols, ph_ * std::max(rows, 1));
  for (int i = 0; i < n; ++i) {
    const int row = i / cols, col = i % cols;  // grid position of panel i
    out += panels_[static_cast<std::size_t>(i)].render(col * pw_, row * ph_, pw_, ph_);
  }
  out += "</svg>\n";
  return out;
}

void Figure::save(const std::string& path) const {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  const std::string s = svg();
  f.write(s.data(), static_cast<std::streamsize>(s.size()));
  if (!f) throw std::runtime_error("cannot write figure " + path);
}

}  // namespace intentguide::report
