#include "tools/cli/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace handloop::cli {
namespace {

constexpr double kWidth = 720, kHeight = 360;
constexpr double kLeft = 60, kRight = 170, kTop = 30, kBottom = 45;
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#7f7f7f"};

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

std::string Coordinate(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f", value);
  return text;
}

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') {
      out += "&lt;";
    } else if (c == '>') {
      out += "&gt;";
    } else if (c == '&') {
      out += "&amp;";
    } else {
      out += c;
    }
  }
  return out;
}

// A step of 1, 2 or 5 times a power of ten giving about `ticks` intervals over span.
double TickStep(double span, int ticks) {
  const double raw = span / ticks;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * power >= raw) return m * power;
  }
  return 10.0 * power;
}

}  // namespace

std::string LinePlotSvg(const std::vector<PlotSeries>& series, const PlotLabels& labels) {
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min;
  double y_max = 0.0;
  for (const PlotSeries& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      x_min = std::min(x_min, s.x[i]);
      x_max = std::max(x_max, s.x[i]);
      if (std::isfinite(s.y[i])) y_max = std::max(y_max, s.y[i]);
    }
  }
  if (!std::isfinite(x_min)) x_min = 0, x_max = 1;
  if (x_max <= x_min) x_max = x_min + 1;
  if (labels.y_max > 0) y_max = labels.y_max;
  const double y_step = TickStep(y_max > 0 ? y_max : 1.0, 5);
  y_max = std::max(y_step, std::ceil(y_max / y_step) * y_step);
  const double plot_w = kWidth - kLeft - kRight, plot_h = kHeight - kTop - kBottom;
  const auto px = [&](double x) { return kLeft + (x - x_min) / (x_max - x_min) * plot_w; };
  const auto py = [&](double y) { return kTop + plot_h - std::min(y, y_max) / y_max * plot_h; };

  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + Number(kWidth) +
                    "\" height=\"" + Number(kHeight) +
                    "\" font-family=\"sans-serif\" font-size=\"12\">\n"
                    "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  svg += "<text x=\"" + Coordinate(kLeft) + "\" y=\"18\" font-size=\"14\">" + Escape(labels.title) +
         "</text>\n";
  // Axes, grid and ticks.
  for (double y = 0; y <= y_max + 1e-9; y += y_step) {
    svg += "<line x1=\"" + Coordinate(kLeft) + "\" x2=\"" + Coordinate(kLeft + plot_w) +
           "\" y1=\"" + Coordinate(py(y)) + "\" y2=\"" + Coordinate(py(y)) +
           "\" stroke=\"#ddd\"/>\n<text x=\"" + Coordinate(kLeft - 6) + "\" y=\"" +
           Coordinate(py(y) + 4) + "\" text-anchor=\"end\">" + Number(y) + "</text>\n";
  }
  const double x_step = TickStep(x_max - x_min, 8);
  for (double x = std::ceil(x_min / x_step) * x_step; x <= x_max + 1e-9; x += x_step) {
    svg += "<text x=\"" + Coordinate(px(x)) + "\" y=\"" + Coordinate(kTop + plot_h + 16) +
           "\" text-anchor=\"middle\">" + Number(x) + "</text>\n";
  }
  svg += "<rect x=\"" + Coordinate(kLeft) + "\" y=\"" + Coordinate(kTop) + "\" width=\"" +
         Coordinate(plot_w) + "\" height=\"" + Coordinate(plot_h) +
         "\" fill=\"none\" stroke=\"black\"/>\n";
  svg += "<text x=\"" + Coordinate(kLeft + plot_w / 2) + "\" y=\"" + Coordinate(kHeight - 8) +
         "\" text-anchor=\"middle\">" + Escape(labels.x_axis) + "</text>\n";
  svg += "<text transform=\"translate(16 " + Coordinate(kTop + plot_h / 2) +
         ") rotate(-90)\" text-anchor=\"middle\">" + Escape(labels.y_axis) + "</text>\n";
  // Lines and legend.
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    const std::string colour = kColours[k % (sizeof kColours / sizeof kColours[0])];
    std::string points;
    const auto flush = [&] {
      if (!points.empty()) {
        svg += "<polyline fill=\"none\" stroke=\"" + colour + "\" stroke-width=\"1.5\" points=\"" +
               points + "\"/>\n";
      }
      points.clear();
    };
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) {
        flush();
        continue;
      }
      points += (points.empty() ? "" : " ") + Coordinate(px(s.x[i])) + "," + Coordinate(py(s.y[i]));
    }
    flush();
    const double ly = kTop + 10 + 18.0 * k;
    svg += "<line x1=\"" + Coordinate(kWidth - kRight + 10) + "\" x2=\"" +
           Coordinate(kWidth - kRight + 30) + "\" y1=\"" + Coordinate(ly) + "\" y2=\"" +
           Coordinate(ly) + "\" stroke=\"" + colour + "\" stroke-width=\"2\"/>\n<text x=\"" +
           Coordinate(kWidth - kRight + 34) + "\" y=\"" + Coordinate(ly + 4) + "\">" +
           Escape(s.name) + "</text>\n";
  }
  svg += "</svg>\n";
  return svg;
}

}  // namespace handloop::cli
