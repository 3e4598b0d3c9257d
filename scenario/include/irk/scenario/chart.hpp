#pragma once
// Line charts of time series: panels stacked over a shared x axis, a legend, ticks chosen 1-2-5.

#include <string>
#include <utility>
#include <vector>

#include "irk/scenario/raster.hpp"

namespace irk {

struct Series {
  std::string label;   ///< Shown in the chart's legend when not empty (once per label).
  Rgb color;
  std::vector<double> x, y;  ///< Non-finite y breaks the line.
  double width = 1.6;
  bool dashed = false;  ///< A reference line: short dashes.
  /// A dash pattern along the whole curve (px on, px off; 0: solid), so that curves that coincide
  /// stay told apart (methodPattern).
  double dash_on = 0.0, dash_off = 0.0;
  double marker = 0.0;  ///< The radius (px) of a dot at each point (0: none), for a few points.
};

/// The line of method k: solid for the first, then dash patterns and thinner lines, so that a
/// later method drawn over an earlier one it equals leaves both visible.
void methodPattern(std::size_t k, Series& s);

struct Panel {
  std::string ylabel;  ///< Written up the left side.
  std::string note;    ///< Written inside the panel's top left corner.
  Rgb note_color{40, 40, 40};
  std::vector<Series> series;
  /// Fixed y ticks with their labels (the rung axis); empty: 1-2-5 ticks from the data.
  std::vector<std::pair<double, std::string>> yticks;
  double ymin = 0.0, ymax = 0.0;  ///< Used when ymin < ymax; otherwise from the data.
};

struct Chart {
  std::string title;
  std::string xlabel;
  std::vector<Panel> panels;
  int width = 1200;
  int panel_height = 170;
  /// Fixed x ticks with their labels (a sweep's values); empty: 1-2-5 ticks from the data.
  std::vector<std::pair<double, std::string>> xticks = {};
};

/// At most about `max_points` points of (x, y): the minimum and maximum of each bucket, in order,
/// so that spikes survive. Non-finite values are kept as line breaks.
void decimate(std::vector<double>& x, std::vector<double>& y, std::size_t max_points);

/// Ticks between lo and hi at a 1-2-5 step giving about `count` of them.
std::vector<double> niceTicks(double lo, double hi, int count);

/// A tick label with as many decimals as the step needs.
std::string tickLabel(double value, double step);

Image renderChart(const Chart& chart);

}  // namespace irk
