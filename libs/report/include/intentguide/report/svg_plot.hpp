#pragma once
// Dependency-free SVG figures (line plots, scatter, rectangles/circles, text) for reports:
// readable in any browser, diffable, and produced without Python or a plotting library.
#include <string>
#include <vector>

namespace intentguide::report {

/// A colour from a fixed, colour-blind-friendly palette (Okabe-Ito's eight, then four of Paul
/// Tol's muted ones), cycled by index: twelve series before a colour repeats.
[[nodiscard]] std::string paletteColor(int index);

struct Series {
  std::string label;  ///< legend entry; empty: not in the legend
  std::vector<double> x, y;
  std::string color{"#000000"};
  double width{1.5};  ///< stroke width (px)
  bool dashed{false};
  bool markers{false};  ///< draw points instead of a line
};

/// One panel with axes, ticks, labels and legend. Shapes are given in data coordinates.
class Panel {
 public:
  Panel(std::string title, std::string xlabel, std::string ylabel);
  void add(Series s) { series_.push_back(std::move(s)); }
  void rect(double x0, double y0, double x1, double y1, const std::string& fill, const std::string& label = {});
  void circle(double cx, double cy, double r, const std::string& fill, const std::string& label = {});
  void text(double x, double y, const std::string& s);
  /// Fixes the axis ranges (default: fitted to the data with a margin).
  void setLimits(double xmin, double xmax, double ymin, double ymax);
  /// Same scale on both axes (for top views).
  void setEqualAspect(bool on) { equal_ = on; }
  /// SVG elements for this panel placed at (ox, oy) with size w x h (px).
  [[nodiscard]] std::string render(double ox, double oy, double w, double h) const;

 private:
  struct Shape {
    bool circle;
    double a, b, c, d;
    std::string fill, label;
  };
  struct Label {
    double x, y;
    std::string s;
  };
  std::string title_, xlabel_, ylabel_;
  std::vector<Series> series_;
  std::vector<Shape> shapes_;
  std::vector<Label> labels_;
  bool fixed_{false}, equal_{false};
  double xmin_{0}, xmax_{1}, ymin_{0}, ymax_{1};
};

/// Panels laid out in a grid, written as one SVG document.
class Figure {
 public:
  Figure(int columns, double panel_width = 520, double panel_height = 360);
  Panel& add(Panel p);
  [[nodiscard]] std::string svg() const;
  /// Writes the SVG file (throws std::runtime_error naming the path on failure).
  void save(const std::string& path) const;

 private:
  int columns_;
  double pw_, ph_;
  std::vector<Panel> panels_;
};

}  // namespace intentguide::report
