// Grouped bar charts as standalone SVG (no plotting dependency): the success tables' figure form.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace decobench::eval {

// One bar: a value with an error half-width (e.g. mean ± std over seeds).
struct Bar {
  double value = 0.0;
  double error = 0.0;
};

struct BarChart {
  std::string title;
  std::string caption;                // a line under the plot (e.g. the command that made it)
  std::string y_label = "success %";  // the value axis (horizontal)
  double y_max = 100.0;               // its end
  std::vector<std::string> groups;    // one row of bars each, top to bottom (tasks, "Average")
  std::vector<std::string> series;    // one bar per group each, in the legend
  // values[s][g]: series s in group g; nullopt leaves a gap.
  std::vector<std::vector<std::optional<Bar>>> values;
};

// The chart as an SVG document. Throws std::invalid_argument when `values` does not have one
// row per series and one entry per group.
std::string BarChartSvg(const BarChart& chart);

}  // namespace decobench::eval
