// The SVG figures of the reports: well-formed, text escaped, data where the axes say, gaps
// at NaN, files refused when they cannot be written, a palette that does not repeat too soon.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>
#include <string>

#include "intentguide/report/svg_plot.hpp"

using namespace intentguide::report;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {
int count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}
}  // namespace

TEST(SvgPlot, TextIsEscapedAndTheDocumentIsBalanced) {
  Figure fig(2);
  Panel p("p < 0.5 & \"q\"", "t [s]", "p(object)");
  Series s;
  s.label = "fusion <shipped>";
  s.x = {0, 1, 2};
  s.y = {0, 0.5, 1};
  p.add(s);
  fig.add(p);
  fig.add(Panel("second", "x", "y"));
  const std::string svg = fig.svg();
  EXPECT_EQ(svg.rfind("<svg", 0) == 0 || svg.find("<svg") < 64, true) << svg.substr(0, 80);
  EXPECT_THAT(svg, HasSubstr("p &lt; 0.5 &amp;"));
  EXPECT_THAT(svg, HasSubstr("fusion &lt;shipped&gt;"));
  EXPECT_THAT(svg, Not(HasSubstr("p < 0.5")));
  EXPECT_EQ(count(svg, "<svg"), count(svg, "</svg>"));
  EXPECT_EQ(count(svg, "<g"), count(svg, "</g>"));
  EXPECT_EQ(count(svg, "<text"), count(svg, "</text>"));
}

TEST(SvgPlot, DataIsPlacedByTheAxesAndNanBreaksTheLine) {
  Panel p("t", "x", "y");
  p.setLimits(0, 10, 0, 10);
  Series s;
  s.x = {0, 10, std::nan(""), 0, 10};
  s.y = {0, 10, 5, 10, 0};
  p.add(s);
  const std::string out = p.render(0, 0, 500, 400);
  const std::string tag = "<path d=\"";
  const std::size_t at = out.find(tag);
  ASSERT_NE(at, std::string::npos) << out;
  const std::size_t begin = at + tag.size();
  const std::string d = out.substr(begin, out.find('"', begin) - begin);
  EXPECT_EQ(count(d, "M"), 2) << "the NaN starts a new sub-path: " << d;
  EXPECT_EQ(count(d, "L"), 2) << d;
  // First point (0, 0) at the bottom left, second (10, 10) at the top right: y grows upward.
  double x0, y0, x1, y1;
  ASSERT_EQ(std::sscanf(d.c_str(), "M%lf,%lf L%lf,%lf", &x0, &y0, &x1, &y1), 4) << d;
  EXPECT_LT(x0, x1);
  EXPECT_GT(y0, y1);
  EXPECT_GE(x0, 0.0);
  EXPECT_LE(x1, 500.0);
  EXPECT_GE(y1, 0.0);
  EXPECT_LE(y0, 400.0);
}

TEST(SvgPlot, SavingWhereNothingCanBeWrittenNamesThePath) {
  Figure fig(1);
  fig.add(Panel("t", "x", "y"));
  try {
    fig.save("/nonexistent-dir/figure.svg");
    ADD_FAILURE() << "saved into a folder that does not exist";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent-dir/figure.svg"));
  }
}

TEST(SvgPlot, PaletteHasTwelveDistinctColoursBeforeItRepeats) {
  // The harness's figure draws ten methods side by side; a repeated colour made two of them alike.
  std::set<std::string> colours;
  for (int i = 0; i < 12; ++i) colours.insert(paletteColor(i));
  EXPECT_EQ(colours.size(), 12U);
  EXPECT_EQ(paletteColor(12), paletteColor(0));
  EXPECT_EQ(paletteColor(-1), paletteColor(11));
}
