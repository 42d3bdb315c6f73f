// The inline SVG plots of the HTML report (sim/harness_html.h): fingertip error over
// time (the paper's figure 6), its CDF, and a histogram. Pure functions of their
// inputs, numbers printed with fixed precision, so the same data give the same bytes.
// Colours come from the page's CSS classes: `pass`, `fail`, `opt` (an optional
// criterion), `ref` (a reference line such as a mean or a percentile).
#ifndef HANDLOOP_SIM_INTERNAL_HTML_PLOTS_H_
#define HANDLOOP_SIM_INTERNAL_HTML_PLOTS_H_

#include <optional>
#include <string>
#include <vector>

namespace handloop::sim::internal {

// A line across the plot at `value` (error-over-time: a horizontal bound in mm;
// histogram: a vertical line), labelled, with a CSS class.
struct PlotLine {
  double value = 0.0;
  std::string label;
  std::string css_class;  // pass, fail, opt or ref
};

struct ErrorSeries {
  double fps = 60.0;
  std::vector<std::optional<double>> tip_mm;       // per scenario frame; empty: not scored
  std::vector<std::optional<double>> keypoint_mm;  // per scenario frame
  std::vector<bool> lost;                          // tracked with status lost
  std::vector<bool> untracked;                     // dropped by the sensor or while busy
  std::vector<PlotLine> bounds;                    // criteria bounds and the mean
  std::vector<int> marked_frames;                  // the snapshots' frames, #1 first
  std::string snapshot_anchor;                     // "ID" of ID-1, ID-2, ... links
};
std::string ErrorOverTimeSvg(const ErrorSeries& series);

// A requirement "at least min_pct % of frames below bound_mm" from a criterion.
struct CdfRequirement {
  double bound_mm = 0.0;
  double min_pct = 0.0;
  std::string css_class;
};
// Step CDF of the per-frame tip errors with the 15/20/25/30 mm marks and their %.
std::string ErrorCdfSvg(std::vector<double> tip_mm, const std::vector<CdfRequirement>& required);

// Counts of values in equal bins from 0 to the largest value, with vertical lines.
std::string HistogramSvg(const std::vector<double>& values, const std::string& x_label,
                         const std::vector<PlotLine>& lines);

}  // namespace handloop::sim::internal

#endif  // HANDLOOP_SIM_INTERNAL_HTML_PLOTS_H_
