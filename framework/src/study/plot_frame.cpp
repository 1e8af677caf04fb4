// Axes and ticks of the study's and the trace's plots.
#include "granum/study/plot_frame.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace granum::study {

namespace {
// Step of about (hi - lo)/n rounded to 1, 2, 2.5 or 5 times a power of ten: tick labels stay short.
double nice_tick_step(double lo, double hi, int n) {
  const double raw = (hi - lo) / std::max(1, n);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (m * mag >= raw) return m * mag;
  return 10 * mag;
}

// Ticks first, first + step, ... up to last (within rounding), with -0 and 1e-17 residues written as 0.
std::vector<double> tick_run(double first, double last, double step) {
  std::vector<double> t;
  const long count = std::lround((last - first) / step);
  if (!(count >= 0 && count <= 1000)) return t;  // non-finite or degenerate range: no ticks rather than a hang
  for (long i = 0; i <= count; ++i) {
    const double v = first + static_cast<double>(i) * step;
    t.push_back(std::abs(v) < 1e-9 * step ? 0.0 : v);
  }
  return t;
}
}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int n) {
  if (!(hi > lo)) return {lo};
  const double step = nice_tick_step(lo, hi, n);
  const double first = std::ceil(lo / step - 1e-9) * step, last = std::floor(hi / step + 1e-9) * step;
  if (last < first) return {};
  return tick_run(first, last, step);
}

std::vector<double> covering_ticks(double lo, double hi, int n) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return {0.0, 1.0};  // nothing to scale to: a unit axis
  if (!(hi > lo)) {
    // A single value (all bars equal, or all zero): give the axis a span around it so it still has a scale.
    const double pad = lo != 0 ? 0.5 * std::abs(lo) : 0.5;
    return covering_ticks(lo - pad, hi + pad, n);
  }
  const double step = nice_tick_step(lo, hi, n);
  return tick_run(std::floor(lo / step + 1e-9) * step, std::ceil(hi / step - 1e-9) * step, step);
}

void PlotFrame::draw_axes(SvgDocument& doc, const std::string& xlabel, const std::string& ylabel,
                          const std::string& title) const {
  doc.rect(left, top, width, height, "none", "black");
  for (double v : nice_ticks(x0, x1)) {
    doc.line(px(v), top + height, px(v), top + height + 5, "black");
    doc.text(px(v), top + height + 18, fmt::format("{:g}", v), 11, "middle");
  }
  for (double v : nice_ticks(y0, y1)) {
    doc.line(left - 5, py(v), left, py(v), "black");
    doc.text(left - 8, py(v) + 4, fmt::format("{:g}", v), 11, "end");
  }
  doc.text(left + width / 2, top + height + 38, xlabel, 13, "middle");
  doc.text(left - 48, top + height / 2, ylabel, 13, "middle", -90);
  doc.text(left + width / 2, top - 14, title, 14, "middle");
}

}  // namespace granum::study
