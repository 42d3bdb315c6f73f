// Line charts as self-contained SVG text, for the documents handloop writes (the
// ablation's figures). Deliberately small: axes with ticks, one polyline per series,
// a legend; NaN values break a line.
#ifndef HANDLOOP_TOOLS_CLI_SVG_PLOT_H_
#define HANDLOOP_TOOLS_CLI_SVG_PLOT_H_

#include <string>
#include <vector>

namespace handloop::cli {

struct PlotSeries {
  std::string name;
  std::vector<double> x;
  std::vector<double> y;  // same size as x; NaN: no value (a gap)
};

struct PlotLabels {
  std::string title;
  std::string x_axis;
  std::string y_axis;
  double y_max = 0.0;  // > 0: clip the y axis there (values above are drawn at the top)
};

// The chart of every series over their common range; deterministic text.
std::string LinePlotSvg(const std::vector<PlotSeries>& series, const PlotLabels& labels);

}  // namespace handloop::cli

#endif  // HANDLOOP_TOOLS_CLI_SVG_PLOT_H_
