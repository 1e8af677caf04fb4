// SVG: the Box-Cox profile log-likelihood of the declared model against lambda, its maximum, the 95 % cut and the
// named powers (log, sqrt, none), in the style of the residual plot (study::PlotFrame axes and ticks). Each part is
// a <g class="..."> group (axes, named, profile, cut, maximum) so that readers and tests can find it.
#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/study/plot_frame.hpp"
#include "granum/trace/trace_report.hpp"

namespace granum::trace {

std::string boxcox_profile_svg(const TraceResult& r) {
  using study::PlotFrame;
  using study::SvgDocument;
  const BoxCoxProfile& p = r.boxcox_profile;
  if (!p.valid || p.lambda.size() < 2) return "";
  // Vertical range: from a little below the cut to just above the maximum; a profile that falls far (hundreds of
  // units at the grid's ends) would otherwise squeeze the cut and the maximum into a few pixels.
  double lowest = p.loglik_max;
  for (double l : p.loglik)
    if (std::isfinite(l)) lowest = std::min(lowest, l);
  const double bottom = std::min(std::max(lowest, p.loglik_max - 12.0), p.cut - 1.0);
  const double span = p.loglik_max - bottom;
  PlotFrame f{p.lambda.front(), p.lambda.back(), bottom, p.loglik_max + 0.1 * span};
  SvgDocument doc(f.left + f.width + 40, f.top + f.height + 70);
  doc.begin_group("axes");
  f.draw_axes(doc, "Box-Cox power λ", fmt::format("profile log-likelihood of {}", r.response),
              fmt::format("Box-Cox profile of the declared model (maximum at λ = {:.3g})", p.lambda_max));
  doc.end_group();
  doc.begin_group("named");
  for (const auto& [value, name] : {std::pair{0.0, "log"}, std::pair{0.5, "sqrt"}, std::pair{1.0, "none"}}) {
    if (value < f.x0 || value > f.x1) continue;
    doc.line(f.px(value), f.top, f.px(value), f.top + f.height, "#888", 1.0, "2,3");
    // How far below the maximum the named power lies (it may be off the plotted range): along its line, reading
    // down from the top.
    std::string below;
    for (std::size_t k = 0; k < p.lambda.size(); ++k)
      if (std::abs(p.lambda[k] - value) < 1e-9 && std::isfinite(p.loglik[k]))
        below = fmt::format(": max − {:.3g}", p.loglik_max - p.loglik[k]);
    doc.text(f.px(value) - 4, f.top + 6, fmt::format("{} (λ = {:g}){}", name, value, below), 11, "end", -90);
  }
  doc.end_group();
  // The curve, broken where it leaves the plotted range (a point below the bottom or undefined).
  doc.begin_group("profile");
  std::vector<Eigen::Vector2d> run;
  for (std::size_t k = 0; k <= p.lambda.size(); ++k) {
    const bool in = k < p.lambda.size() && std::isfinite(p.loglik[k]) && p.loglik[k] >= f.y0;
    if (in) run.emplace_back(f.px(p.lambda[k]), f.py(p.loglik[k]));
    if (!in || k == p.lambda.size()) {
      doc.polyline(run, "#1f77b4", 2.0);
      run.clear();
    }
  }
  doc.end_group();
  doc.begin_group("cut");
  doc.line(f.left, f.py(p.cut), f.left + f.width, f.py(p.cut), "#d62728", 1.2, "6,4");
  doc.halo_text(f.left + f.width - 6, f.py(p.cut) - 6,
                fmt::format("95 % cut: max − {:.2f} (χ²₁ 0.95 / 2)", p.loglik_max - p.cut), 11, "end");
  doc.end_group();
  doc.begin_group("maximum");
  doc.line(f.px(p.lambda_max), f.py(p.loglik_max), f.px(p.lambda_max), f.top + f.height, "#d62728", 1.0, "2,2");
  doc.circle(f.px(p.lambda_max), f.py(p.loglik_max), 5, "#d62728");
  doc.halo_text(f.px(p.lambda_max) + 8, f.py(p.loglik_max) - 8, fmt::format("maximum λ = {:.3g}", p.lambda_max), 12);
  doc.end_group();
  return doc.str();
}

}  // namespace granum::trace
