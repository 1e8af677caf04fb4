// The posterior drawn over the response-surface contour plot: the plot of plots.cpp, with an overlay in the
// same frame (PlotFrame defaults) holding the HDR contour, the solution band and the MAP.
#include <cmath>

#include <fmt/format.h>

#include "granum/study/distributions.hpp"
#include "granum/study/iso_line.hpp"
#include "granum/study/plots.hpp"
#include "granum/uncertainty/posterior_report.hpp"
#include "granum/study/plot_frame.hpp"

namespace granum::uncertainty {

namespace {
// Body of an SvgDocument (between its white background and </svg>).
std::string svg_body(const std::string& doc) {
  const std::string bg = "fill=\"white\"/>\n";
  const auto a = doc.find(bg);
  const auto b = doc.rfind("</svg>");
  if (a == std::string::npos || b == std::string::npos) return {};
  return doc.substr(a + bg.size(), b - a - bg.size());
}
}  // namespace

std::string posterior_svg(const CalibrationProblem& pb, const PosteriorResult& post, const LikelihoodTerm& term,
                          const SolutionBand* band) {
  const int fx = post.hdr ? post.hdr->fx : 0, fy = post.hdr ? post.hdr->fy : 1;
  const Parameter& px = pb.parameters[static_cast<std::size_t>(fx)];
  const Parameter& py = pb.parameters[static_cast<std::size_t>(fy)];
  const study::ResponseModel& m = term.surrogate->model;
  // Surrogate factors on the axes.
  int sx = -1, sy = -1;
  for (std::size_t f = 0; f < term.parameter.size(); ++f) {
    if (term.parameter[f] == fx) sx = static_cast<int>(f);
    if (term.parameter[f] == fy) sy = static_cast<int>(f);
  }
  if (sx < 0 || sy < 0) return {};
  study::Box box{Eigen::VectorXd(m.k()), Eigen::VectorXd(m.k())};
  const Eigen::VectorXd base = term.factors(post.map);
  for (int f = 0; f < m.k(); ++f) { box.lower(f) = base(f) - 1; box.upper(f) = base(f) + 1; }
  box.lower(sx) = px.lower;
  box.upper(sx) = px.upper;
  box.lower(sy) = py.lower;
  box.upper(sy) = py.upper;
  study::ContourOptions co;
  co.fx = sx;
  co.fy = sy;
  co.fixed = base;
  co.targets = {term.data.mean};
  co.marks = {Eigen::Vector2d(post.map(fx), post.map(fy))};
  std::string svg = study::contour_svg(m, box, co);

  study::PlotFrame fr{px.lower, px.upper, py.lower, py.upper};
  SvgDocument over(fr.left + fr.width + 90, fr.top + fr.height + 60);
  auto to_px = [&](const std::vector<Eigen::Vector2d>& pl) {
    std::vector<Eigen::Vector2d> q;
    for (const auto& p : pl) q.emplace_back(fr.px(p(0)), fr.py(p(1)));
    return q;
  };
  const study::Box b2{Eigen::Vector2d(px.lower, py.lower), Eigen::Vector2d(px.upper, py.upper)};
  if (band && !band->empty()) {
    // Edges of the band: the measured mean is z noise scales from the prediction.
    double scale = 0, df = 0;
    term.noise(post.map, scale, df);
    const double z = study::t_critical_two_sided(1 - post.level, std::min(df, 1e7));
    auto g = [&](const Eigen::Vector2d& p) {
      Eigen::VectorXd t = post.map;
      t(fx) = p(0);
      t(fy) = p(1);
      double s = 0, d = 0;
      term.noise(t, s, d);
      return (term.predict(t) - term.data.mean) / s;
    };
    for (double level : {-z, z})
      for (const auto& pl : study::trace_iso_line(g, b2, level, study::IsoLineOptions{161}).polylines) over.polyline(to_px(pl), "darkred", 1.0);
  }
  if (post.hdr) {
    const HdrGrid& h = *post.hdr;
    const study::IsoLine l = study::trace_iso_line([&](const Eigen::Vector2d& p) { return h.at(p(0), p(1)); }, b2, h.threshold,
                                     study::IsoLineOptions{static_cast<int>(std::max<long>(61, 2 * h.xs.size()))});
    for (const auto& pl : l.polylines) over.polyline(to_px(pl), "blue", 2.5);
  }
  over.text(fr.left + fr.width / 2, fr.top + fr.height + 54,
            fmt::format("blue: {:g} % HDR   red: measured mean {:.4g}   dark red: its {:g} % band   x: MAP",
                        100 * post.level, term.data.mean, 100 * post.level), 11, "middle");
  const auto at = svg.rfind("</svg>");
  if (at != std::string::npos) svg.insert(at, svg_body(over.str()));
  return svg;
}

}  // namespace granum::uncertainty
