#include "granum/study/plots.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granum/study/iso_line.hpp"
#include "granum/study/svg.hpp"

namespace granum::study {

namespace {
// Blue-to-red colour ramp (like Design-Expert's contour colours).
std::string ramp(double t) {
  t = std::clamp(t, 0.0, 1.0);
  const int r = static_cast<int>(std::lround(255 * std::clamp(1.5 * t - 0.25, 0.0, 1.0) * 0.8 + 40));
  const int g = static_cast<int>(std::lround(255 * (1.0 - std::abs(2 * t - 1)) * 0.7 + 50));
  const int b = static_cast<int>(std::lround(255 * std::clamp(1.25 - 1.5 * t, 0.0, 1.0) * 0.8 + 40));
  return fmt::format("rgb({},{},{})", std::min(r, 255), std::min(g, 255), std::min(b, 255));
}
}  // namespace

std::string contour_svg(const ResponseModel& model, const Box& box, const ContourOptions& o) {
  Eigen::VectorXd base = o.fixed;
  if (base.size() != model.k()) {
    base.resize(model.k());
    for (int j = 0; j < model.k(); ++j) base(j) = model.coding[j].center();
  }
  const Box b2{Eigen::Vector2d(box.lower(o.fx), box.lower(o.fy)), Eigen::Vector2d(box.upper(o.fx), box.upper(o.fy))};
  auto f = [&](const Eigen::Vector2d& p) {
    Eigen::VectorXd x = base;
    x(o.fx) = p(0);
    x(o.fy) = p(1);
    return model.predict(x);
  };
  PlotFrame fr{b2.lower(0), b2.upper(0), b2.lower(1), b2.upper(1)};
  SvgDocument doc(fr.left + fr.width + 90, fr.top + fr.height + 60);
  const int cells = 36;  // colour cells per axis: enough for a smooth map, keeps the file small
  double vmin = INFINITY, vmax = -INFINITY;
  std::vector<double> v(cells * cells);
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const Eigen::Vector2d p(fr.x0 + (i + 0.5) / cells * (fr.x1 - fr.x0), fr.y0 + (j + 0.5) / cells * (fr.y1 - fr.y0));
      v[j * cells + i] = f(p);
      vmin = std::min(vmin, v[j * cells + i]);
      vmax = std::max(vmax, v[j * cells + i]);
    }
  const double cw = fr.width / cells, ch = fr.height / cells;
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const std::string c = ramp((v[j * cells + i] - vmin) / std::max(vmax - vmin, 1e-300));
      doc.rect(fr.left + i * cw, fr.top + fr.height - (j + 1) * ch, cw + 0.3, ch + 0.3, c, "none");
    }
  auto to_px = [&](const std::vector<Eigen::Vector2d>& pl) {
    std::vector<Eigen::Vector2d> q;
    for (const auto& p : pl) q.emplace_back(fr.px(p(0)), fr.py(p(1)));
    return q;
  };
  for (double lev : nice_ticks(vmin, vmax, o.levels)) {
    const IsoLine l = trace_iso_line(f, b2, lev, IsoLineOptions{121});
    for (const auto& pl : l.polylines) doc.polyline(to_px(pl), "black", 0.7);
    if (!l.polylines.empty() && !l.polylines.front().empty()) {
      const auto& mid = l.polylines.front()[l.polylines.front().size() / 2];
      doc.text(fr.px(mid(0)), fr.py(mid(1)) - 2, fmt::format("{:g}", lev), 10, "middle");
    }
  }
  for (double t : o.targets) {
    const IsoLine l = trace_iso_line(f, b2, t, IsoLineOptions{241});
    for (const auto& pl : l.polylines) doc.polyline(to_px(pl), "red", 2.5);
  }
  for (long r = 0; r < o.points.rows(); ++r)
    doc.circle(fr.px(o.points(r, o.fx)), fr.py(o.points(r, o.fy)), 3.5, "white", "black");
  for (const auto& m : o.marks) {
    doc.line(fr.px(m(0)) - 6, fr.py(m(1)) - 6, fr.px(m(0)) + 6, fr.py(m(1)) + 6, "black", 2);
    doc.line(fr.px(m(0)) - 6, fr.py(m(1)) + 6, fr.px(m(0)) + 6, fr.py(m(1)) - 6, "black", 2);
  }
  std::string title = model.response.empty() ? "Response" : model.response;
  if (!o.targets.empty()) title += fmt::format("  (red: target {:g})", o.targets.front());
  fr.draw_axes(doc, model.factors[o.fx], model.factors[o.fy], title);
  // Colour bar.
  for (int s = 0; s < 50; ++s)
    doc.rect(fr.left + fr.width + 20, fr.top + fr.height * (1 - (s + 1) / 50.0), 16, fr.height / 50 + 0.3, ramp(s / 49.0));
  doc.text(fr.left + fr.width + 40, fr.top + 10, fmt::format("{:.4g}", vmax), 10);
  doc.text(fr.left + fr.width + 40, fr.top + fr.height, fmt::format("{:.4g}", vmin), 10);
  return doc.str();
}

std::string predicted_vs_actual_svg(const ResponseSurfaceFit& fit) {
  const double lo = std::min(fit.y.minCoeff(), fit.fitted.minCoeff());
  const double hi = std::max(fit.y.maxCoeff(), fit.fitted.maxCoeff());
  const double pad = 0.05 * std::max(hi - lo, 1e-12);
  PlotFrame fr{lo - pad, hi + pad, lo - pad, hi + pad};
  SvgDocument doc(fr.left + fr.width + 30, fr.top + fr.height + 60);
  doc.line(fr.px(fr.x0), fr.py(fr.y0), fr.px(fr.x1), fr.py(fr.y1), "gray", 1, "4 3");
  for (long i = 0; i < fit.y.size(); ++i) doc.circle(fr.px(fit.y(i)), fr.py(fit.fitted(i)), 4, "steelblue", "black");
  fr.draw_axes(doc, "Actual", "Predicted", fmt::format("Predicted vs actual (R² = {:.4f})", fit.r2));
  return doc.str();
}

std::string residuals_vs_run_svg(const ResponseSurfaceFit& fit) {
  const Eigen::VectorXd& r = fit.diagnostics.studentized_external;
  double m = 3.5;
  for (long i = 0; i < r.size(); ++i)
    if (std::isfinite(r(i))) m = std::max(m, std::abs(r(i)) * 1.1);
  PlotFrame fr{0.5, static_cast<double>(r.size()) + 0.5, -m, m};
  SvgDocument doc(fr.left + fr.width + 30, fr.top + fr.height + 60);
  doc.line(fr.px(fr.x0), fr.py(0), fr.px(fr.x1), fr.py(0), "gray");
  for (double lim : {-3.0, 3.0}) doc.line(fr.px(fr.x0), fr.py(lim), fr.px(fr.x1), fr.py(lim), "red", 1, "5 3");
  std::vector<Eigen::Vector2d> pts;
  for (long i = 0; i < r.size(); ++i)
    if (std::isfinite(r(i))) pts.emplace_back(fr.px(i + 1.0), fr.py(r(i)));
  doc.polyline(pts, "steelblue", 1);
  for (const auto& p : pts) doc.circle(p.x(), p.y(), 4, "steelblue", "black");
  fr.draw_axes(doc, "Run number", "Externally studentized residual", "Residuals vs run");
  return doc.str();
}

}  // namespace granum::study
