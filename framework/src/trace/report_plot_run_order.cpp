// SVG: the declared model's residuals against run order, a zero line and their least-squares straight line, in
// the style of the residual plot. A drift in run order shows as a sloping line whatever the design, and a run that
// went wrong as a point off the band. Parts are <g class="..."> groups (axes, zero, points, fit).
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/study/plot_frame.hpp"
#include "granum/trace/trace_report.hpp"

namespace granum::trace {

std::string run_order_svg(const TraceResult& r) {
  using study::PlotFrame;
  using study::SvgDocument;
  const std::size_t n = std::min(r.run_order.size(), r.run_order_residual.size());
  if (n == 0) return "";
  const auto [tmin, tmax] = std::minmax_element(r.run_order.begin(), r.run_order.begin() + static_cast<long>(n));
  const double t0 = *tmin, t1 = *tmax;
  // Least-squares line of residual on run order (flat when every run order is equal).
  double tbar = 0, ebar = 0;
  for (std::size_t i = 0; i < n; ++i) { tbar += r.run_order[i]; ebar += r.run_order_residual[i]; }
  tbar /= static_cast<double>(n);
  ebar /= static_cast<double>(n);
  double stt = 0, ste = 0;
  for (std::size_t i = 0; i < n; ++i) {
    stt += (r.run_order[i] - tbar) * (r.run_order[i] - tbar);
    ste += (r.run_order[i] - tbar) * (r.run_order_residual[i] - ebar);
  }
  const double slope = stt > 0 ? ste / stt : 0.0, line0 = ebar + slope * (t0 - tbar), line1 = ebar + slope * (t1 - tbar);
  double lo = std::min({0.0, line0, line1}), hi = std::max({0.0, line0, line1});
  for (std::size_t i = 0; i < n; ++i) { lo = std::min(lo, r.run_order_residual[i]); hi = std::max(hi, r.run_order_residual[i]); }
  const double pad = 0.1 * (hi - lo + 1e-12), tpad = t1 > t0 ? 0.04 * (t1 - t0) : 0.5;
  PlotFrame f{t0 - tpad, t1 + tpad, lo - pad, hi + pad};
  SvgDocument doc(f.left + f.width + 40, f.top + f.height + 90);
  doc.begin_group("axes");
  f.draw_axes(doc, "run order", fmt::format("residual of {} (declared model)", r.response),
              "Declared-model residuals against run order");
  doc.end_group();
  doc.begin_group("zero");
  doc.line(f.left, f.py(0), f.left + f.width, f.py(0), "#888", 1.0);
  doc.end_group();
  doc.begin_group("points");
  for (std::size_t i = 0; i < n; ++i) doc.circle(f.px(r.run_order[i]), f.py(r.run_order_residual[i]), 4, "#d62728");
  doc.end_group();
  doc.begin_group("fit");
  doc.line(f.px(t0), f.py(line0), f.px(t1), f.py(line1), "#1f77b4", 2.0);
  doc.end_group();
  doc.text(f.left, f.top + f.height + 60,
           fmt::format("{} points; least-squares line: slope {:.4g} per unit of run order", n, slope), 12);
  return doc.str();
}

}  // namespace granum::trace
