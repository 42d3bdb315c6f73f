#include "sim/internal/html_plots.h"

#include <algorithm>
#include <cmath>

#include "sim/internal/html_text.h"

namespace handloop::sim::internal {
namespace {

constexpr double kWidth = 640.0;
constexpr double kHeight = 230.0;
constexpr double kLeft = 52.0;
constexpr double kRight = 14.0;
constexpr double kTop = 14.0;
constexpr double kBottom = 38.0;

std::string P(double value) { return Fixed(value, 1); }

// A step of 1, 2 or 5 times a power of ten giving about `count` ticks over range.
double NiceStep(double range, int count) {
  if (!(range > 0.0)) return 1.0;
  const double raw = range / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (factor * power >= raw) return factor * power;
  }
  return 10.0 * power;
}

// The top of an axis: range rounded up to its tick step.
double NiceMax(double value, int count) {
  if (!(value > 0.0) || !std::isfinite(value)) return 1.0;
  const double step = NiceStep(value, count);
  return std::ceil(value / step - 1e-9) * step;
}

class Axes {
 public:
  Axes(double x_max, double y_max) : x_max_(x_max), y_max_(y_max) {}
  double X(double x) const { return kLeft + (kWidth - kLeft - kRight) * x / x_max_; }
  double Y(double y) const {
    return kHeight - kBottom - (kHeight - kTop - kBottom) * std::min(y, y_max_) / y_max_;
  }
  double Left() const { return kLeft; }
  double Right() const { return kWidth - kRight; }
  double Top() const { return kTop; }
  double Bottom() const { return kHeight - kBottom; }

  // Frame, grid, tick labels and axis titles.
  std::string Frame(const std::string& x_title, const std::string& y_title) const {
    std::string svg;
    const double y_step = NiceStep(y_max_, 5);
    for (double y = 0.0; y <= y_max_ + 1e-9; y += y_step) {
      svg += "<line class=\"grid\" x1=\"" + P(Left()) + "\" y1=\"" + P(Y(y)) + "\" x2=\"" +
             P(Right()) + "\" y2=\"" + P(Y(y)) + "\"/><text class=\"tick\" x=\"" + P(Left() - 4) +
             "\" y=\"" + P(Y(y) + 4) + "\" text-anchor=\"end\">" + Fixed(y, y_step < 1 ? 1 : 0) +
             "</text>";
    }
    const double x_step = NiceStep(x_max_, 8);
    for (double x = 0.0; x <= x_max_ + 1e-9; x += x_step) {
      svg += "<text class=\"tick\" x=\"" + P(X(x)) + "\" y=\"" + P(Bottom() + 14) +
             "\" text-anchor=\"middle\">" + Fixed(x, x_step < 1 ? 1 : 0) + "</text>";
    }
    svg += "<rect class=\"axes\" x=\"" + P(Left()) + "\" y=\"" + P(Top()) + "\" width=\"" +
           P(Right() - Left()) + "\" height=\"" + P(Bottom() - Top()) + "\"/>";
    svg += "<text class=\"title\" x=\"" + P((Left() + Right()) / 2) + "\" y=\"" + P(kHeight - 6) +
           "\" text-anchor=\"middle\">" + EscapeHtml(x_title) + "</text>";
    svg += "<text class=\"title\" transform=\"translate(12 " + P((Top() + Bottom()) / 2) +
           ") rotate(-90)\" text-anchor=\"middle\">" + EscapeHtml(y_title) + "</text>";
    return svg;
  }

 private:
  double x_max_;
  double y_max_;
};

std::string Open() {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" class=\"plot\" viewBox=\"0 0 " + P(kWidth) +
         " " + P(kHeight) + "\" width=\"" + P(kWidth) + "\" height=\"" + P(kHeight) +
         "\" font-family=\"sans-serif\">";
}

// A polyline through the scored frames, broken where a frame is not scored.
std::string SeriesPath(const Axes& axes, const std::vector<std::optional<double>>& values,
                       const std::string& css_class) {
  std::string d;
  bool open = false;
  for (size_t i = 0; i < values.size(); ++i) {
    if (!values[i]) {
      open = false;
      continue;
    }
    d += (open ? " L" : " M") + P(axes.X(static_cast<double>(i))) + " " + P(axes.Y(*values[i]));
    open = true;
  }
  if (d.empty()) return "";
  return "<path class=\"" + css_class + "\" d=\"" + d.substr(1) + "\"/>";
}

std::string HorizontalLine(const Axes& axes, const PlotLine& line) {
  const double y = axes.Y(line.value);
  return "<line class=\"bound " + line.css_class + "\" x1=\"" + P(axes.Left()) + "\" y1=\"" + P(y) +
         "\" x2=\"" + P(axes.Right()) + "\" y2=\"" + P(y) + "\"/><text class=\"label " +
         line.css_class + "\" x=\"" + P(axes.Right() - 4) + "\" y=\"" + P(y - 3) +
         "\" text-anchor=\"end\">" + EscapeHtml(line.label) + "</text>";
}

std::string VerticalLine(const Axes& axes, double x, const std::string& label,
                         const std::string& css_class, int row) {
  return "<line class=\"bound " + css_class + "\" x1=\"" + P(axes.X(x)) + "\" y1=\"" +
         P(axes.Top()) + "\" x2=\"" + P(axes.X(x)) + "\" y2=\"" + P(axes.Bottom()) +
         "\"/><text class=\"label " + css_class + "\" x=\"" + P(axes.X(x) + 3) + "\" y=\"" +
         P(axes.Top() + 11 + 12 * row) + "\">" + EscapeHtml(label) + "</text>";
}

// The colour of a verdict class.
std::string Colour(const std::string& name) {
  if (name == "pass") return "#2a9d2a";
  if (name == "fail") return "#d11";
  if (name == "opt") return "#b08c00";
  return "#777";  // ref
}

// Presentation attributes for an element's classes, so the plots look the same in
// any viewer, with or without the page's CSS. Text elements get fill colours, others
// strokes.
std::string Attributes(const std::string& classes, bool text) {
  std::vector<std::string> names;
  for (size_t at = 0; at < classes.size();) {
    const size_t end = std::min(classes.find(' ', at), classes.size());
    if (end > at) names.push_back(classes.substr(at, end - at));
    at = end + 1;
  }
  const auto has = [&names](const char* name) {
    return std::find(names.begin(), names.end(), name) != names.end();
  };
  std::string verdict;
  for (const char* name : {"pass", "fail", "opt", "ref"}) {
    if (has(name)) verdict = Colour(name);
  }
  if (text) {
    std::string colour = !verdict.empty() ? verdict : "#333";
    if (has("tick")) colour = "#555";
    if (has("tip")) colour = "#1f5fbf";
    if (has("keypoint")) colour = "#7f9cc6";
    if (has("lostlabel")) colour = "#b34";
    // A white halo keeps labels readable over the lines.
    return "font-size=\"" + std::string(has("title") ? "11" : "10") + "\" fill=\"" + colour + "\"" +
           (has("label") ? " stroke=\"#fff\" stroke-width=\"3\" paint-order=\"stroke\"" : "");
  }
  if (has("grid")) return "stroke=\"#eee\"";
  if (has("axes")) return "fill=\"none\" stroke=\"#888\"";
  if (has("tip")) return "fill=\"none\" stroke=\"#1f5fbf\" stroke-width=\"1.6\"";
  if (has("keypoint")) return "fill=\"none\" stroke=\"#9bb8e0\" stroke-width=\"1\"";
  if (has("lost")) return "fill=\"#f5b7b7\" fill-opacity=\"0.55\"";
  if (has("untracked")) return "stroke=\"#777\"";
  if (has("bar")) return "fill=\"#7a9fd6\"";
  if (has("mark")) return "fill=\"none\" stroke=\"#d11\" stroke-width=\"1.5\"";
  if (has("req")) return "fill=\"none\" stroke=\"" + verdict + "\" stroke-width=\"2.5\"";
  if (has("bound")) {
    return "stroke=\"" + verdict + "\" stroke-width=\"1.2\" stroke-dasharray=\"" +
           (has("ref") ? "2 3" : "5 3") + "\"";
  }
  return "";
}

// Every class="..." of the plot's elements (not the root's) becomes attributes.
std::string Inline(const std::string& svg) {
  std::string out;
  size_t copied = 0;
  const std::string key = " class=\"";
  for (size_t at = svg.find(key, svg.find('>')); at != std::string::npos;
       at = svg.find(key, copied)) {
    const size_t end = svg.find('"', at + key.size());
    const size_t tag = svg.rfind('<', at);
    const bool text = svg.compare(tag, 5, "<text") == 0;
    out += svg.substr(copied, at - copied) + " " +
           Attributes(svg.substr(at + key.size(), end - at - key.size()), text);
    copied = end + 1;
  }
  return out + svg.substr(copied);
}

}  // namespace

std::string ErrorOverTimeSvg(const ErrorSeries& series) {
  const size_t frames = series.tip_mm.size();
  double y_max = 10.0;
  for (const auto& values : {series.tip_mm, series.keypoint_mm}) {
    for (const std::optional<double>& value : values) {
      if (value) y_max = std::max(y_max, *value);
    }
  }
  // Bounds far above the data are drawn at the top edge (their labels say where).
  const double data_max = y_max;
  for (const PlotLine& line : series.bounds) {
    if (std::isfinite(line.value) && line.value <= 2.0 * data_max) {
      y_max = std::max(y_max, line.value);
    }
  }
  const Axes axes(std::max<double>(1.0, static_cast<double>(frames) - 1.0),
                  NiceMax(y_max * 1.05, 5));
  std::string svg = Open();
  // Lost runs shaded, untracked frames as ticks along the bottom.
  for (size_t i = 0; i < frames;) {
    if (!series.lost[i]) {
      ++i;
      continue;
    }
    size_t end = i;
    while (end < frames && series.lost[end]) ++end;
    const double x0 = axes.X(std::max(0.0, i - 0.5));
    const double x1 = axes.X(std::min(frames - 1.0, end - 0.5));
    svg += "<rect class=\"lost\" x=\"" + P(x0) + "\" y=\"" + P(axes.Top()) + "\" width=\"" +
           P(std::max(1.0, x1 - x0)) + "\" height=\"" + P(axes.Bottom() - axes.Top()) +
           "\"><title>lost: frames " + std::to_string(i) + "-" + std::to_string(end - 1) +
           "</title></rect>";
    i = end;
  }
  svg += axes.Frame("frame (" + Fixed(series.fps, 0) + " fps)", "error (mm)");
  for (size_t i = 0; i < frames; ++i) {
    if (!series.untracked[i]) continue;
    const double x = axes.X(static_cast<double>(i));
    svg += "<line class=\"untracked\" x1=\"" + P(x) + "\" y1=\"" + P(axes.Bottom()) + "\" x2=\"" +
           P(x) + "\" y2=\"" + P(axes.Bottom() - 6) + "\"/>";
  }
  for (const PlotLine& line : series.bounds) {
    if (std::isfinite(line.value)) svg += HorizontalLine(axes, line);
  }
  svg += SeriesPath(axes, series.keypoint_mm, "series keypoint");
  svg += SeriesPath(axes, series.tip_mm, "series tip");
  for (size_t rank = 0; rank < series.marked_frames.size(); ++rank) {
    const int frame = series.marked_frames[rank];
    if (frame < 0 || static_cast<size_t>(frame) >= frames || !series.tip_mm[frame]) continue;
    const std::string number = std::to_string(rank + 1);
    const double x = axes.X(frame);
    const double y = axes.Y(*series.tip_mm[frame]);
    svg += "<a href=\"#" + series.snapshot_anchor + "-" + number +
           "\"><circle class=\"mark\" cx=\"" + P(x) + "\" cy=\"" + P(y) +
           "\" r=\"5\"/><text class=\"label\" x=\"" + P(x + 6) + "\" y=\"" + P(y - 6) + "\">#" +
           number + "</text></a>";
  }
  svg += "<text class=\"legend tip\" x=\"" + P(axes.Left() + 6) + "\" y=\"" + P(axes.Top() + 12) +
         "\">fingertip error</text><text class=\"legend keypoint\" x=\"" + P(axes.Left() + 110) +
         "\" y=\"" + P(axes.Top() + 12) +
         "\">21-keypoint error</text><text class=\"legend lostlabel\" x=\"" + P(axes.Left() + 230) +
         "\" y=\"" + P(axes.Top() + 12) + "\">shaded: lost</text>";
  return Inline(svg + "</svg>");
}

std::string ErrorCdfSvg(std::vector<double> tip_mm, const std::vector<CdfRequirement>& required) {
  std::sort(tip_mm.begin(), tip_mm.end());
  const double largest = tip_mm.empty() ? 0.0 : tip_mm.back();
  const Axes axes(NiceMax(std::max(40.0, largest * 1.02), 8), 100.0);
  std::string svg = Open() + axes.Frame("fingertip error (mm)", "% of scored frames");
  for (const double bound : {15.0, 20.0, 25.0, 30.0}) {
    const double below =
        tip_mm.empty()
            ? std::nan("")
            : 100.0 * (std::lower_bound(tip_mm.begin(), tip_mm.end(), bound) - tip_mm.begin()) /
                  tip_mm.size();
    svg += VerticalLine(axes, bound, Fixed(below, 0) + "%", "ref", 0);
  }
  if (!tip_mm.empty()) {
    std::string d = "M" + P(axes.X(0)) + " " + P(axes.Y(0));
    for (size_t i = 0; i < tip_mm.size(); ++i) {
      d += " L" + P(axes.X(tip_mm[i])) + " " + P(axes.Y(100.0 * i / tip_mm.size())) + " L" +
           P(axes.X(tip_mm[i])) + " " + P(axes.Y(100.0 * (i + 1) / tip_mm.size()));
    }
    d += " L" + P(axes.Right()) + " " + P(axes.Y(100.0));
    svg += "<path class=\"series tip\" d=\"" + d + "\"/>";
  }
  for (const CdfRequirement& requirement : required) {
    const double x = axes.X(requirement.bound_mm);
    const double y = axes.Y(requirement.min_pct);
    svg += "<path class=\"req " + requirement.css_class + "\" d=\"M" + P(x - 6) + " " + P(y) +
           " L" + P(x + 6) + " " + P(y) + " M" + P(x) + " " + P(y) + " L" + P(x) + " " + P(y - 8) +
           "\"/><text class=\"label " + requirement.css_class + "\" x=\"" + P(x + 8) + "\" y=\"" +
           P(y + 4) + "\">&#8805; " + Fixed(requirement.min_pct, 0) + "%</text>";
  }
  return Inline(svg + "</svg>");
}

std::string HistogramSvg(const std::vector<double>& values, const std::string& x_label,
                         const std::vector<PlotLine>& lines) {
  std::vector<double> finite;
  for (const double value : values) {
    if (std::isfinite(value)) finite.push_back(value);
  }
  std::sort(finite.begin(), finite.end());
  // The axis ends a little past the 99th percentile: a few outliers (a first frame's
  // initialization) would squeeze the rest into one bar; they are counted instead.
  double top = finite.empty() ? 1.0 : finite[static_cast<size_t>(0.99 * (finite.size() - 1))] * 1.5;
  if (!finite.empty()) top = std::min(top, finite.back());
  for (const PlotLine& line : lines) {
    if (line.css_class == "ref" && std::isfinite(line.value)) top = std::max(top, line.value);
  }
  const double x_max = NiceMax(top * 1.02, 8);
  constexpr int kBins = 40;
  std::vector<int> counts(kBins, 0);
  int beyond = 0;
  for (const double value : finite) {
    if (value > x_max) {
      ++beyond;
      continue;
    }
    ++counts[std::clamp(static_cast<int>(value / x_max * kBins), 0, kBins - 1)];
  }
  const int most = *std::max_element(counts.begin(), counts.end());
  const Axes axes(x_max, NiceMax(std::max(4, most), 4));
  std::string svg = Open() + axes.Frame(x_label, "frames");
  for (int bin = 0; bin < kBins; ++bin) {
    if (counts[bin] == 0) continue;
    const double x0 = axes.X(x_max * bin / kBins);
    const double x1 = axes.X(x_max * (bin + 1) / kBins);
    const double y = axes.Y(counts[bin]);
    svg += "<rect class=\"bar\" x=\"" + P(x0) + "\" y=\"" + P(y) + "\" width=\"" +
           P(std::max(0.5, x1 - x0 - 1.0)) + "\" height=\"" + P(axes.Bottom() - y) + "\"><title>" +
           std::to_string(counts[bin]) + "</title></rect>";
  }
  int row = 0;
  std::vector<std::string> off_scale;
  for (const PlotLine& line : lines) {
    if (!std::isfinite(line.value)) continue;
    if (line.value > x_max) {
      off_scale.push_back(line.label);
      continue;
    }
    svg += VerticalLine(axes, line.value, line.label, line.css_class, row++);
  }
  if (beyond > 0) {
    off_scale.insert(off_scale.begin(), std::to_string(beyond) + " frame" +
                                            (beyond == 1 ? "" : "s") + " > " + Fixed(x_max, 0) +
                                            " (max " + Fixed(finite.back(), 1) + ")");
  }
  for (size_t i = 0; i < off_scale.size(); ++i) {
    svg += "<text class=\"label\" x=\"" + P(axes.Right() - 4) + "\" y=\"" +
           P(axes.Top() + 12 + 12 * i) + "\" text-anchor=\"end\">" + EscapeHtml(off_scale[i]) +
           " &#8594;</text>";
  }
  return Inline(svg + "</svg>");
}

}  // namespace handloop::sim::internal
