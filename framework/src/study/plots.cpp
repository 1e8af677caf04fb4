#include "granum/study/plots.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <utility>

#include <fmt/format.h>

#include "granum/study/distributions.hpp"
#include "granum/study/iso_line.hpp"
#include "granum/study/plot_frame.hpp"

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

namespace {
// Where the colour bar sits: right of the plot frame, as tall as it.
struct ColourBar {
  double x, top, width, height, vmin, vmax;
  double y(double v) const { return top + height * (1 - (v - vmin) / std::max(vmax - vmin, 1e-300)); }
};

// Label of the colour bar: the response and its unit, "AOR (deg)"; a "_deg" suffix that gave the unit is dropped
// from a plain column name so the unit is not written twice.
std::string colour_bar_label(const std::string& response, const std::string& unit, bool unit_from_suffix) {
  std::string name = response.empty() ? "Response" : response;
  if (unit.empty()) return name;
  const std::string suffix = "_" + unit;
  if (unit_from_suffix && name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
    name.erase(name.size() - suffix.size());
  return name + " (" + unit + ")";
}

// The colour scale with its ticks (the contour levels, so a line's label is found on the bar) and the target
// values in red: reading a colour back to a value needs both.
void draw_colour_bar(SvgDocument& doc, const ColourBar& cb, const std::vector<double>& ticks,
                     const std::vector<double>& targets, const std::string& label) {
  doc.begin_group("colour-bar");
  const int stripes = 100;
  for (int s = 0; s < stripes; ++s)
    doc.rect(cb.x, cb.top + cb.height * (1 - (s + 1.0) / stripes), cb.width, cb.height / stripes + 0.3,
             ramp((s + 0.5) / stripes));
  doc.rect(cb.x, cb.top, cb.width, cb.height, "none", "black");
  for (double v : ticks) {
    doc.line(cb.x + cb.width, cb.y(v), cb.x + cb.width + 4, cb.y(v), "black");
    doc.text(cb.x + cb.width + 7, cb.y(v) + 3.5, fmt::format("{:g}", v), 10);
  }
  for (double t : targets)
    if (t >= cb.vmin && t <= cb.vmax) doc.line(cb.x - 3, cb.y(t), cb.x + cb.width + 3, cb.y(t), "red", 2.5);
  double widest = 0;  // the label goes just right of the longest tick label
  for (double v : ticks) widest = std::max(widest, 6.0 * static_cast<double>(fmt::format("{:g}", v).size()));
  doc.text(cb.x + cb.width + 7 + widest + 16, cb.top + cb.height / 2, label, 12, "middle", -90);
  doc.end_group();
}

// A ringed dot (white halo, so it shows on any colour) and its label beside it, on the side with room.
void draw_reference_point(SvgDocument& doc, const PlotFrame& fr, const Eigen::Vector2d& xy, const std::string& label) {
  const double x = fr.px(xy(0)), y = fr.py(xy(1));
  doc.begin_group("reference-point");
  doc.circle(x, y, 7, "none", "white", 4);
  doc.circle(x, y, 7, "none", "black", 1.8);
  doc.circle(x, y, 2.2, "black", "none");
  const bool room_right = x < fr.left + fr.width - 8.0 * static_cast<double>(label.size());
  doc.halo_text(room_right ? x + 11 : x - 11, y - 7, label, 12, room_right ? "start" : "end");
  doc.end_group();
}

// Legend under the x-axis label for the symbols that have no label of their own.
void draw_contour_legend(SvgDocument& doc, const PlotFrame& fr, bool design_points, const std::string& marks_label,
                         const std::vector<std::string>& outside) {
  double x = fr.left;
  const double y = fr.top + fr.height + 72;
  doc.begin_group("legend");
  if (design_points) {
    doc.circle(x + 4, y - 4, 3.5, "white", "black");
    doc.text(x + 12, y, "design points", 11);
    x += 110;
  }
  if (!marks_label.empty()) {
    doc.line(x, y - 8, x + 8, y, "black", 2);
    doc.line(x, y, x + 8, y - 8, "black", 2);
    doc.text(x + 12, y, marks_label, 11);
    x += 24 + 6.5 * static_cast<double>(marks_label.size());
  }
  for (const auto& o : outside) {
    doc.text(x, y, o + ": outside the plotted range", 11);
    x += 12 + 6.5 * static_cast<double>(o.size() + 27);
  }
  doc.end_group();
}
}  // namespace

std::string unit_from_name(const std::string& name) {
  // Units as Granum's tables name them (aor_deg, wall_time_s, ...): the last "_word" before any ")" or ",".
  static const std::vector<std::pair<std::string, std::string>> known = {
      {"deg", "deg"}, {"rad", "rad"}, {"s", "s"}, {"ms", "ms"}, {"m", "m"}, {"mm", "mm"}, {"um", "µm"},
      {"kg", "kg"}, {"g", "g"}, {"n", "N"}, {"pa", "Pa"}, {"kpa", "kPa"}, {"mpa", "MPa"}, {"j", "J"},
      {"w", "W"}, {"percent", "%"}, {"pct", "%"}, {"rpm", "rpm"}, {"hz", "Hz"}};
  std::string s = name;
  while (!s.empty() && (s.back() == ')' || s.back() == ' ')) s.pop_back();
  s = s.substr(s.find_last_of(",(") == std::string::npos ? 0 : s.find_last_of(",(") + 1);
  const auto us = s.rfind('_');
  if (us == std::string::npos || us + 1 >= s.size()) return {};
  std::string word = s.substr(us + 1);
  for (char& c : word) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const auto& [key, unit] : known)
    if (word == key) return unit;
  return {};
}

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
  std::vector<std::string> outside;
  for (const auto& r : o.reference)
    if (r.xy(0) < fr.x0 || r.xy(0) > fr.x1 || r.xy(1) < fr.y0 || r.xy(1) > fr.y1)
      outside.push_back(r.label.empty() ? fmt::format("{} = {:g}, {} = {:g}", model.factors[o.fx], r.xy(0),
                                                      model.factors[o.fy], r.xy(1)) : r.label);
  const bool legend = o.points.rows() > 0 || !o.marks_label.empty() || !outside.empty();
  SvgDocument doc(fr.left + fr.width + 120, fr.top + fr.height + (legend ? 84 : 60));
  const int cells = 36;  // colour cells per axis: enough for a smooth map, keeps the file small
  // The range of the colour scale is taken on the cell corners too, so it is the model's range over the whole
  // plotted box (to the grid's resolution), not only over the cell centres.
  double vmin = INFINITY, vmax = -INFINITY;
  for (int j = 0; j <= cells; ++j)
    for (int i = 0; i <= cells; ++i) {
      const double v = f(Eigen::Vector2d(fr.x0 + i / double(cells) * (fr.x1 - fr.x0), fr.y0 + j / double(cells) * (fr.y1 - fr.y0)));
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    }
  std::vector<double> v(cells * cells);
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const Eigen::Vector2d p(fr.x0 + (i + 0.5) / cells * (fr.x1 - fr.x0), fr.y0 + (j + 0.5) / cells * (fr.y1 - fr.y0));
      v[j * cells + i] = f(p);
    }
  const double cw = fr.width / cells, ch = fr.height / cells;
  // Without anti-aliasing on the cell edges: smoothed edges of abutting cells show as a faint grid.
  doc.begin_group("colour-map", R"(shape-rendering="crispEdges")");
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const std::string c = ramp((v[j * cells + i] - vmin) / std::max(vmax - vmin, 1e-300));
      doc.rect(fr.left + i * cw, fr.top + fr.height - (j + 1) * ch, cw + 0.3, ch + 0.3, c, "none");
    }
  doc.end_group();
  auto to_px = [&](const std::vector<Eigen::Vector2d>& pl) {
    std::vector<Eigen::Vector2d> q;
    for (const auto& p : pl) q.emplace_back(fr.px(p(0)), fr.py(p(1)));
    return q;
  };
  const std::vector<double> levels = nice_ticks(vmin, vmax, o.levels);
  for (double lev : levels) {
    const IsoLine l = trace_iso_line(f, b2, lev, IsoLineOptions{121});
    for (const auto& pl : l.polylines) doc.polyline(to_px(pl), "black", 0.7);
    if (!l.polylines.empty() && !l.polylines.front().empty()) {
      const auto& mid = l.polylines.front()[l.polylines.front().size() / 2];
      doc.halo_text(fr.px(mid(0)), fr.py(mid(1)) - 2, fmt::format("{:g}", lev), 10, "middle");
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
  for (const auto& r : o.reference) {
    if (r.xy(0) < fr.x0 || r.xy(0) > fr.x1 || r.xy(1) < fr.y0 || r.xy(1) > fr.y1) continue;
    draw_reference_point(doc, fr, r.xy, r.label.empty() ? fmt::format("{} = {:g}, {} = {:g}", model.factors[o.fx], r.xy(0),
                                                                      model.factors[o.fy], r.xy(1)) : r.label);
  }
  std::string title = model.response.empty() ? "Response" : model.response;
  if (!o.targets.empty()) {
    // A target the model does not reach over the box has no red line: say so rather than leave it missing.
    const double t = o.targets.front();
    title += fmt::format("  (red: target {:g}{})", t, t > vmax ? ", above the plotted range" : t < vmin ? ", below the plotted range" : "");
  }
  fr.draw_axes(doc, model.factors[o.fx], model.factors[o.fy], title);
  const bool suffix = o.unit.empty();
  const std::string unit = suffix ? unit_from_name(model.response) : o.unit;
  draw_colour_bar(doc, ColourBar{fr.left + fr.width + 18, fr.top, 16, fr.height, vmin, vmax}, levels, o.targets,
                  colour_bar_label(model.response, unit, suffix));
  if (legend) draw_contour_legend(doc, fr, o.points.rows() > 0, o.marks_label, outside);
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

namespace {
// Rough width of a label in pixels (sans-serif averages about 0.6 em per character).
double label_width(const std::string& s, double size) { return 0.6 * size * static_cast<double>(s.size()); }

// The value axis of a bar chart: grid lines and ticks at every value of `ticks` (which end at or beyond the
// smallest and largest bar), tick labels and the axis label.
void draw_value_axis(SvgDocument& doc, const PlotFrame& fr, const std::vector<double>& ticks, const std::string& label) {
  doc.begin_group("value-axis");
  for (double v : ticks) {
    doc.line(fr.left, fr.py(v), fr.left + fr.width, fr.py(v), "#dddddd");
    doc.line(fr.left - 5, fr.py(v), fr.left, fr.py(v), "black");
    doc.text(fr.left - 8, fr.py(v) + 4, fmt::format("{:g}", v), 11, "end");
  }
  doc.line(fr.left, fr.top, fr.left, fr.top + fr.height, "black");
  doc.text(fr.left - 52, fr.top + fr.height / 2, label, 13, "middle", -90);
  doc.end_group();
}

// One label under each bar; slanted when the labels are wider than a bar's slot, so that none overlap.
void draw_category_labels(SvgDocument& doc, const PlotFrame& fr, const std::vector<std::string>& categories, bool slanted) {
  doc.begin_group("category-labels");
  for (std::size_t i = 0; i < categories.size(); ++i) {
    const double x = fr.px(static_cast<double>(i) + 1);
    if (slanted) doc.text(x + 4, fr.top + fr.height + 14, categories[i], 11, "end", -40);
    else doc.text(x, fr.top + fr.height + 18, categories[i], 11, "middle");
  }
  doc.end_group();
}

// A bar from zero to v (downwards when negative), its error bar and its value above (or below) its end.
void draw_bar(SvgDocument& doc, const PlotFrame& fr, double x, double v, double e, const std::string& colour) {
  const double half = 0.32;
  const double y0 = fr.py(0), y1 = fr.py(v);
  doc.rect(fr.px(x - half), std::min(y0, y1), fr.px(x + half) - fr.px(x - half), std::abs(y1 - y0), colour, "black");
  double end = v;
  if (e > 0) {
    const double ya = fr.py(v - e), yb = fr.py(v + e);
    doc.line(fr.px(x), ya, fr.px(x), yb, "black", 1.2);
    doc.line(fr.px(x) - 5, ya, fr.px(x) + 5, ya, "black", 1.2);
    doc.line(fr.px(x) - 5, yb, fr.px(x) + 5, yb, "black", 1.2);
    end = v >= 0 ? v + e : v - e;
  }
  doc.text(fr.px(x), v >= 0 ? fr.py(end) - 4 : fr.py(end) + 12, fmt::format("{:.4g}", v), 10, "middle");
}
}  // namespace

std::string bar_chart_svg(const BarChart& c) {
  const std::size_t n = c.values.size();
  auto err = [&](std::size_t i) { return i < c.errors.size() && std::isfinite(c.errors[i]) ? std::abs(c.errors[i]) : 0.0; };
  // The axis starts at zero (bars are lengths) and reaches past every bar end, error bar and the reference line.
  double lo = 0, hi = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(c.values[i])) continue;
    lo = std::min(lo, c.values[i] - err(i));
    hi = std::max(hi, c.values[i] + err(i));
  }
  if (c.has_reference && std::isfinite(c.reference)) { lo = std::min(lo, c.reference); hi = std::max(hi, c.reference); }
  // Head room for the value printed above the tallest bar.
  if (hi > 0) hi += 0.06 * (hi - lo);
  if (lo < 0) lo -= 0.06 * (hi - lo);
  std::vector<double> ticks = covering_ticks(lo, hi, 6);
  if (ticks.size() < 2) ticks = {lo, hi > lo ? hi : lo + 1};
  PlotFrame fr{0.5, static_cast<double>(n) + 0.5, ticks.front(), ticks.back()};
  fr.left = 80;
  fr.height = 300;
  fr.width = std::max(320.0, 56.0 * static_cast<double>(n));
  double widest = 0;
  for (const auto& s : c.categories) widest = std::max(widest, label_width(s, 11));
  const bool slanted = widest > 0.95 * fr.width / std::max<std::size_t>(n, 1);
  const double below = slanted ? 24 + 0.64 * widest + 8 : 34;  // sin 40° of the widest slanted label
  // Right margin: the reference line's label sits there, clear of the bars.
  const bool reference = c.has_reference && std::isfinite(c.reference);
  const double right = reference ? 12 + label_width(c.reference_label, 11) : 30;
  // A long title or note widens the bars' frame rather than leaving the chart in a corner.
  fr.width = std::max({fr.width, label_width(c.title, 14) + 30 - fr.left - right, label_width(c.note, 11) - right});
  const double w = fr.left + fr.width + right;
  SvgDocument doc(w, fr.top + fr.height + below + (c.note.empty() ? 10 : 28));
  draw_value_axis(doc, fr, ticks, c.value_label);
  doc.begin_group("bars");
  for (std::size_t i = 0; i < n; ++i)
    if (std::isfinite(c.values[i]))
      draw_bar(doc, fr, static_cast<double>(i) + 1, c.values[i], err(i), i < c.colours.size() ? c.colours[i] : "steelblue");
  doc.end_group();
  doc.line(fr.left, fr.py(0), fr.left + fr.width, fr.py(0), "black");
  if (reference) {
    doc.begin_group("reference");
    doc.line(fr.left, fr.py(c.reference), fr.left + fr.width, fr.py(c.reference), "red", 1.5, "6 4");
    doc.text(fr.left + fr.width + 6, fr.py(c.reference) + 4, c.reference_label, 11);
    doc.end_group();
  }
  std::vector<std::string> cats = c.categories;
  cats.resize(n);
  draw_category_labels(doc, fr, cats, slanted);
  doc.text(fr.left + fr.width / 2, fr.top - 14, c.title, 14, "middle");
  if (!c.note.empty()) doc.text(fr.left, fr.top + fr.height + below + 12, c.note, 11);
  return doc.str();
}

std::string effects_bar_svg(const ResponseSurfaceFit& fit, double alpha) {
  // Terms by |t|, largest first: the ones that matter stand at the left, the critical line shows which do.
  std::vector<const CoefficientEstimate*> e;
  for (std::size_t t = 0; t < fit.estimates.size(); ++t) {
    const bool intercept = t < fit.model.terms.size() && fit.model.terms[t].is_intercept();
    if (!intercept && !fit.estimates[t].aliased && std::isfinite(fit.estimates[t].t)) e.push_back(&fit.estimates[t]);
  }
  std::stable_sort(e.begin(), e.end(), [](const auto* a, const auto* b) { return std::abs(a->t) > std::abs(b->t); });
  BarChart c;
  c.title = fmt::format("Pareto chart of the effects on {}", fit.model.response.empty() ? "the response" : fit.model.response);
  c.value_label = "|t| of the coded coefficient";
  for (const auto* x : e) {
    c.categories.push_back(x->term);
    c.values.push_back(std::abs(x->t));
    c.colours.push_back(x->t >= 0 ? "#f28e2b" : "#4e79a7");
  }
  const double tc = t_critical_two_sided(alpha, fit.df_residual);
  if (std::isfinite(tc)) {
    c.has_reference = true;
    c.reference = tc;
    c.reference_label = fmt::format("t crit {:.3g}", tc);
    c.note = fmt::format("orange: positive, blue: negative coefficient; red: two-sided t crit, alpha = {:g}, {:g} df",
                         alpha, fit.df_residual);
  }
  if (c.note.empty()) c.note = "orange: positive coefficient, blue: negative";
  return bar_chart_svg(c);
}

std::string group_means_svg(const OneWayAnova& a, const std::string& response, const std::string& title, double level) {
  // Pooled interval: every group mean has sd sqrt(MS_within / n_g), with the within-groups df of the ANOVA.
  const double tq = t_critical_two_sided(1 - level, a.df_within);
  BarChart c;
  c.title = title.empty() ? fmt::format("Mean {} per group ({:g} % intervals, pooled variance)", response, 100 * level) : title;
  c.value_label = response;
  for (const auto& g : a.groups) {
    c.categories.push_back(g.name);
    c.values.push_back(g.mean);
    c.errors.push_back(g.count > 0 ? tq * std::sqrt(a.ms_within / g.count) : 0.0);
  }
  return bar_chart_svg(c);
}

}  // namespace granum::study
