// The SVG bar chart: a bar per value, gaps for missing ones, escaped text, bad shapes rejected.
#include <decobench/eval/chart.h>
#include <gtest/gtest.h>

#include <stdexcept>

namespace decobench::eval {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

BarChart TwoByThree() {
  BarChart c;
  c.title = "Table II <ablation> & more";
  c.groups = {"put_in_and_close", "sweep_and_drop", "Average"};
  c.series = {"learned", "learned + DeCo"};
  c.values = {{Bar{0, 0}, std::nullopt, Bar{0, 0}}, {Bar{90, 5}, Bar{40, 0}, Bar{65, 2.5}}};
  return c;
}

TEST(BarChartTest, OneBarPerValueAndAGapForAMissingOne) {
  const std::string svg = BarChartSvg(TwoByThree());
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  // Bars carry a tooltip; 5 of the 6 cells have a value.
  EXPECT_EQ(Count(svg, "<title>"), 5);
  EXPECT_NE(svg.find("learned + DeCo, put_in_and_close: 90.00 ± 5.00"), std::string::npos);
  // Error bars only where the error is positive (two of them).
  EXPECT_EQ(Count(svg, "stroke=\"#222\""), 2);
  EXPECT_NE(svg.find("Table II &lt;ablation&gt; &amp; more"), std::string::npos);
  EXPECT_EQ(svg.find("<ablation>"), std::string::npos);
}

TEST(BarChartTest, BarLengthIsProportionalToTheValue) {
  BarChart c;
  c.groups = {"a"};
  c.series = {"s"};
  c.values = {{Bar{50, 0}}};
  const std::string half = BarChartSvg(c);
  c.values = {{Bar{100, 0}}};
  const std::string full = BarChartSvg(c);
  auto length = [](const std::string& svg) {
    const size_t bar = svg.find("<title>");
    const size_t w = svg.rfind("width=\"", bar);
    return std::stod(svg.substr(w + 7));
  };
  EXPECT_NEAR(length(full), 2 * length(half), 0.2);
}

TEST(BarChartTest, ALongCaptionWrapsInsteadOfWideningTheChart) {
  BarChart c = TwoByThree();
  const std::string narrow = BarChartSvg(c);
  std::string command = "decobench eval --policy learned:model.json --deco on --variant K=0";
  c.caption = command + " && " + command + " && " + command + " && " + command;
  const std::string svg = BarChartSvg(c);
  auto width = [](const std::string& s) { return std::stod(s.substr(s.find("width=\"") + 7)); };
  EXPECT_EQ(width(svg), width(narrow));
  EXPECT_GE(Count(svg, "font-size=\"9\""), 2) << "the caption takes several lines";
  EXPECT_EQ(Count(svg, "K=0"), 4) << "no word of it is lost";
}

TEST(BarChartTest, MismatchedShapesAreRejected) {
  BarChart c = TwoByThree();
  c.values.pop_back();
  EXPECT_THROW(BarChartSvg(c), std::invalid_argument);
  c = TwoByThree();
  c.values[1].pop_back();
  try {
    BarChartSvg(c);
    FAIL() << "a short series must be rejected";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("learned + DeCo"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace decobench::eval
