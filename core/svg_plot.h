#pragma once
// Minimal SVG line plots for run directories and reports (loss curves, stability curves).
#include <string>
#include <vector>

namespace sixpack::core {

struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
};

struct PlotOptions {
  std::string title, x_label, y_label;
  bool log_y = false;
  double y_min = 0, y_max = 0;  // both 0: from the data
  int width = 640, height = 400;
};

// An SVG document with one polyline per series, axes with ticks, and a legend.
std::string line_plot_svg(const std::vector<PlotSeries>& series, const PlotOptions& options);

}  // namespace sixpack::core
