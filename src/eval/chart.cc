#include <decobench/eval/chart.h>
#include <fmt/format.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace decobench::eval {
namespace {

// Colour-blind-safe palette (Okabe–Ito), cycled.
const char* const kColours[] = {"#0072B2", "#E69F00", "#009E73", "#CC79A7",
                                "#56B4E9", "#D55E00", "#F0E442", "#000000"};

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// `text` broken at blanks into lines of at most `width` characters (a longer word stands alone).
std::vector<std::string> Wrap(const std::string& text, size_t width) {
  std::vector<std::string> lines;
  std::string line, word;
  auto flush_word = [&] {
    if (word.empty()) return;
    if (!line.empty() && line.size() + 1 + word.size() > width) {
      lines.push_back(line);
      line.clear();
    }
    line += (line.empty() ? "" : " ") + word;
    word.clear();
  };
  for (char c : text) {
    if (c == ' ') {
      flush_word();
    } else {
      word += c;
    }
  }
  flush_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

std::string BarChartSvg(const BarChart& chart) {
  const size_t n_series = chart.series.size(), n_groups = chart.groups.size();
  if (chart.values.size() != n_series) {
    throw std::invalid_argument(fmt::format("BarChartSvg: {} value rows for {} series",
                                            chart.values.size(), n_series));
  }
  for (size_t s = 0; s < n_series; ++s) {
    if (chart.values[s].size() != n_groups) {
      throw std::invalid_argument(fmt::format("BarChartSvg: series '{}' has {} values for {} groups",
                                              chart.series[s], chart.values[s].size(), n_groups));
    }
  }
  if (!(chart.y_max > 0.0)) throw std::invalid_argument("BarChartSvg: y_max must be positive");

  // Horizontal bars: one row group per group label, read left to right; no rotated text (SVG
  // renderers disagree on rotated text more than on anything else).
  size_t longest = 0;
  for (const std::string& g : chart.groups) longest = std::max(longest, g.size());
  const double bar = 9.0, gap = 8.0;
  const double group_height = std::max<double>(1, n_series) * bar + gap;
  const double left = 14 + 6.2 * longest, plot_w = 420;
  const double top = 48 + 16.0 * n_series;
  const double plot_h = n_groups * group_height;
  const double width = std::max(left + plot_w + 40, 20 + 8.5 * chart.title.size());
  // The caption wraps to the chart's width (a log written by several commands names them all).
  const std::vector<std::string> caption =
      Wrap(chart.caption, static_cast<size_t>(std::max(40.0, (width - 28) / 5.0)));
  const double height = top + plot_h + 46 + 12.0 * caption.size() + (caption.empty() ? 0 : 6);
  auto x_of = [&](double v) {
    return left + plot_w * std::clamp(v, 0.0, chart.y_max) / chart.y_max;
  };

  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0:.0f}\" height=\"{1:.0f}\" "
      "viewBox=\"0 0 {0:.0f} {1:.0f}\" font-family=\"sans-serif\" font-size=\"11\">\n"
      "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      "<text x=\"14\" y=\"22\" font-size=\"15\" font-weight=\"bold\">{2}</text>\n",
      width, height, Escape(chart.title));
  for (size_t s = 0; s < n_series; ++s) {
    const double y = 34 + 16.0 * s;
    svg += fmt::format(
        "<rect x=\"{0:.0f}\" y=\"{1:.0f}\" width=\"12\" height=\"10\" fill=\"{2}\"/>"
        "<text x=\"{3:.0f}\" y=\"{4:.0f}\">{5}</text>\n",
        left, y, kColours[s % 8], left + 16, y + 9, Escape(chart.series[s]));
  }
  // Value axis with grid lines every fifth of the range.
  for (int k = 0; k <= 5; ++k) {
    const double v = chart.y_max * k / 5, x = x_of(v);
    svg += fmt::format(
        "<line x1=\"{0:.1f}\" x2=\"{0:.1f}\" y1=\"{1:.0f}\" y2=\"{2:.0f}\" stroke=\"#ddd\"/>"
        "<text x=\"{0:.1f}\" y=\"{3:.0f}\" text-anchor=\"middle\">{4:g}</text>\n",
        x, top, top + plot_h, top + plot_h + 14, v);
  }
  svg += fmt::format("<text x=\"{:.0f}\" y=\"{:.0f}\" text-anchor=\"middle\">{}</text>\n",
                     left + plot_w / 2, top + plot_h + 32, Escape(chart.y_label));
  svg += fmt::format(
      "<line x1=\"{0:.0f}\" x2=\"{0:.0f}\" y1=\"{1:.0f}\" y2=\"{2:.0f}\" stroke=\"#333\"/>\n",
      left, top, top + plot_h);
  for (size_t g = 0; g < n_groups; ++g) {
    const double y0 = top + g * group_height + gap / 2;
    svg += fmt::format("<text x=\"{:.0f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text>\n", left - 6,
                       y0 + n_series * bar / 2 + 4, Escape(chart.groups[g]));
    for (size_t s = 0; s < n_series; ++s) {
      const std::optional<Bar>& b = chart.values[s][g];
      if (!b) continue;
      const double y = y0 + s * bar;
      svg += fmt::format(
          "<rect x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"{}\">"
          "<title>{}, {}: {:.2f} ± {:.2f}</title></rect>\n",
          left, y, x_of(b->value) - left, bar - 1, kColours[s % 8], Escape(chart.series[s]),
          Escape(chart.groups[g]), b->value, b->error);
      if (b->error > 0) {
        svg += fmt::format(
            "<line x1=\"{0:.1f}\" x2=\"{1:.1f}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#222\"/>\n",
            x_of(b->value - b->error), x_of(b->value + b->error), y + (bar - 1) / 2);
      }
    }
  }
  for (size_t i = 0; i < caption.size(); ++i) {
    svg += fmt::format("<text x=\"14\" y=\"{:.0f}\" font-size=\"9\" fill=\"#555\">{}</text>\n",
                       top + plot_h + 58 + 12.0 * i, Escape(caption[i]));
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace decobench::eval
