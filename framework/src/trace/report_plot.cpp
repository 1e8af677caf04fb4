// SVG: per-condition residual (measured mean − prediction) before and after, with ±2 pure-error sd of a mean.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/study/plot_frame.hpp"
#include "granum/trace/trace_report.hpp"

namespace granum::trace {

std::string residual_plot_svg(const TraceResult& r) {
  using study::PlotFrame;
  using study::SvgDocument;
  const int g = static_cast<int>(r.per_condition.size());
  double lo = 0, hi = 0;
  for (const auto& c : r.per_condition) {
    for (double v : {c.residual_before, c.residual_after})
      if (std::isfinite(v)) { lo = std::min(lo, v); hi = std::max(hi, v); }
  }
  const double sd = r.error_before.pure_error_sd;
  if (std::isfinite(sd)) { lo = std::min(lo, -2 * sd); hi = std::max(hi, 2 * sd); }
  const double pad = 0.1 * (hi - lo + 1e-12);
  PlotFrame f{0.5, g + 0.5, lo - pad, hi + pad};
  f.width = std::max(360.0, 40.0 * g);
  SvgDocument doc(f.left + f.width + 160, f.top + f.height + 70);
  f.draw_axes(doc, "condition (order of first appearance)", fmt::format("residual of {} (measured − predicted)", r.response),
              r.added ? fmt::format("Residual per condition: declared vs declared + {}", *r.added)
                      : std::string("Residual per condition (declared model; nothing added)"));
  doc.line(f.px(0.5), f.py(0), f.px(g + 0.5), f.py(0), "#888", 1.0);
  for (int i = 0; i < g; ++i) {
    const auto& c = r.per_condition[static_cast<std::size_t>(i)];
    // ±2 sd of a condition mean from pure error: what replicate noise alone would give.
    if (std::isfinite(sd) && c.n > 0) {
      const double band = 2 * sd / std::sqrt(static_cast<double>(c.n));
      doc.rect(f.px(i + 1 - 0.3), f.py(band), f.px(i + 1.3) - f.px(i + 0.7), f.py(-band) - f.py(band), "#eeeeee");
    }
    doc.circle(f.px(i + 1 - 0.1), f.py(c.residual_before), 5, "#d62728");
    if (r.added) doc.circle(f.px(i + 1 + 0.1), f.py(c.residual_after), 5, "#1f77b4");
  }
  const double lx = f.left + f.width + 15;
  doc.circle(lx, f.top + 10, 5, "#d62728");
  doc.text(lx + 10, f.top + 14, "declared", 12);
  if (r.added) {
    doc.circle(lx, f.top + 30, 5, "#1f77b4");
    doc.text(lx + 10, f.top + 34, "+ " + *r.added, 12);
  }
  doc.rect(lx - 5, f.top + 45, 10, 10, "#eeeeee");
  doc.text(lx + 10, f.top + 54, "±2 pure-error sd", 12);
  return doc.str();
}

}  // namespace granum::trace
