// SVG drum cross-section with particles, profile, fitted line and the AOR value.
#include "granum/output/svg_picture.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "granum/core/atomic_file.hpp"
#include "granum/output/xml.hpp"

namespace granum {

namespace {
const char* mark_colour(const DrumSection::Mark& m) {
  if (m.used) return "blue";
  if (m.drop == "shell_band") return "#e08000";
  if (m.drop == "outlier") return "red";
  if (m.drop == "trimmed") return "#777777";
  return "#bbbbbb";
}
}  // namespace

std::string drum_section_svg(const DrumSection& aor, const DrumPictureOptions& opt) {
  Real extent = opt.drum_radius;
  if (!(extent > 0)) {
    extent = 1e-3;
    for (const DrumSection::Disc& d : aor.particles) extent = std::max({extent, std::abs(d.x) + d.r, std::abs(d.y) + d.r});
  }
  const Real px = opt.size_px;
  const Real margin = 0.06 * px;
  const Real scale = (px / 2 - margin) / extent;  // pixels per metre
  const Real cx = px / 2, cy = px / 2;
  auto X = [&](Real x) { return cx + x * scale; };
  auto Y = [&](Real y) { return cy - y * scale; };  // SVG y points down
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out,
                 "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                 "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{0}\" height=\"{0}\" viewBox=\"0 0 {0} {0}\">\n"
                 "  <rect x=\"0\" y=\"0\" width=\"{0}\" height=\"{0}\" fill=\"white\"/>\n",
                 opt.size_px);
  fmt::format_to(out, "  <circle class=\"drum\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"none\" stroke=\"black\" "
                 "stroke-width=\"2\"/>\n", cx, cy, extent * scale);
  fmt::format_to(out, "  <g fill=\"#d9b36c\" stroke=\"#8a6d2f\" stroke-width=\"0.5\">\n");
  for (const DrumSection::Disc& d : aor.particles)
    fmt::format_to(out, "    <circle class=\"particle\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\"/>\n", X(d.x), Y(d.y),
                   d.r * scale);
  fmt::format_to(out, "  </g>\n");
  const std::string label = !aor.has_fit ? "AOR not measured: " + aor.message
                            : !aor.valid ? fmt::format("AOR {:.2f}\u00b0 NOT VALID: {}", aor.angle_deg, aor.message)
                                         : fmt::format("AOR = {:.2f}\u00b0 (R\u00b2 = {:.3f}, {} points)", aor.angle_deg,
                                                       aor.r_squared, std::count_if(aor.profile.begin(), aor.profile.end(), [](const DrumSection::Mark& m) { return m.used; }));
  fmt::format_to(out, "  <text class=\"aor\" x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"{}\">{}</text>\n",
                 margin / 2, margin * 0.6, opt.size_px / 40, xml_escape(label));
  if (aor.shell_band_radius > 0)
    fmt::format_to(out, "  <circle class=\"shell-band\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"{:.2f}\" fill=\"none\" "
                   "stroke=\"#e08000\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>\n", cx, cy, aor.shell_band_radius * scale);
  for (const DrumSection::Mark& p : aor.profile)
    fmt::format_to(out, "  <circle class=\"{}\" data-drop=\"{}\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"2\" fill=\"{}\" stroke=\"{}\"/>\n",
                   p.used ? "profile-used" : "profile-dropped", p.used ? "" : p.drop, X(p.x), Y(p.y),
                   p.used ? "blue" : "none", mark_colour(p));
  if (aor.has_fit) {
    // The fit over its own x-range, extended by 10 % at each end so the line is visible beyond the points.
    const Real ext = 0.1 * (aor.fit_x_max - aor.fit_x_min);
    const Real x0 = aor.fit_x_min - ext, x1 = aor.fit_x_max + ext;
    fmt::format_to(out, "  <line class=\"fit\" x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"red\" "
                   "stroke-width=\"2\"{}/>\n", X(x0), Y(aor.slope * x0 + aor.intercept), X(x1),
                   Y(aor.slope * x1 + aor.intercept), aor.valid ? "" : " stroke-dasharray=\"8 5\"");
    // The angle: a horizontal reference from the lower end of the fitted line and an arc up to the line.
    const bool rising = aor.slope > 0;
    const Real xa = rising ? x0 : x1, ya = aor.slope * xa + aor.intercept;
    const Real arm = 0.25 * (x1 - x0) * scale, th = std::atan(std::abs(aor.slope));
    const Real sx = X(xa), sy = Y(ya), dir = rising ? 1 : -1;
    fmt::format_to(out, "  <path class=\"angle-arc\" d=\"M {:.2f} {:.2f} H {:.2f} M {:.2f} {:.2f} A {:.2f} {:.2f} 0 0 {} "
                   "{:.2f} {:.2f}\" fill=\"none\" stroke=\"red\" stroke-width=\"1\"/>\n",
                   sx, sy, sx + dir * 1.2 * arm, sx + dir * arm, sy, arm, arm, rising ? 0 : 1,
                   sx + dir * arm * std::cos(th), sy - arm * std::sin(th));
  }
  // A scale bar of a round number of millimetres, about a fifth of the drum's diameter.
  {
    const Real want = 0.4 * extent * 1e3;
    const Real p10 = std::pow(10.0, std::floor(std::log10(want)));
    const Real mm = want >= 5 * p10 ? 5 * p10 : (want >= 2 * p10 ? 2 * p10 : p10);
    const Real bx = px - margin / 2 - mm * 1e-3 * scale, by = px - margin * 1.2;
    fmt::format_to(out, "  <path class=\"scale\" d=\"M {:.2f} {:.2f} v 6 H {:.2f} v -6\" fill=\"none\" stroke=\"black\" "
                   "stroke-width=\"1.5\"/>\n  <text class=\"scale\" x=\"{:.2f}\" y=\"{:.2f}\" font-family=\"sans-serif\" "
                   "font-size=\"{}\">{:g} mm</text>\n",
                   bx, by, bx + mm * 1e-3 * scale, bx, by - 4, opt.size_px / 55, mm);
  }
  // The legend: one entry per kind of profile point present.
  {
    static constexpr const char* kinds[][2] = {{"", "profile point, fitted"}, {"shell_band", "in the shell band"},
                                               {"trimmed", "trimmed at an end"}, {"outlier", "outlier"},
                                               {"sparse", "too few particles"}};
    Real ly = margin * 1.1;
    const int fs = opt.size_px / 60;
    fmt::format_to(out, "  <g class=\"legend\" font-family=\"sans-serif\" font-size=\"{}\">\n", fs);
    for (const auto& k : kinds) {
      const bool present = std::any_of(aor.profile.begin(), aor.profile.end(), [&](const DrumSection::Mark& m) {
        return std::string_view(k[0]).empty() ? m.used : (!m.used && m.drop == k[0]);
      });
      if (!present) continue;
      DrumSection::Mark m;
      m.used = std::string_view(k[0]).empty();
      m.drop = k[0];
      fmt::format_to(out, "    <circle class=\"legend-mark\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\" stroke=\"{}\"/><text class=\"legend\" x=\"{:.1f}\" "
                     "y=\"{:.1f}\">{}</text>\n", px - 0.3 * px, ly, m.used ? "blue" : "none", mark_colour(m),
                     px - 0.3 * px + 8, ly + fs * 0.35, k[1]);
      ly += fs * 1.4;
    }
    fmt::format_to(out, "  </g>\n");
  }
  if (!opt.title.empty())
    fmt::format_to(out, "  <text class=\"title\" x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"{}\">{}</text>\n",
                   margin / 2, px - margin * 0.3, opt.size_px / 50, xml_escape(opt.title));
  fmt::format_to(out, "</svg>\n");
  return fmt::to_string(b);
}

void write_drum_section_svg(const std::filesystem::path& path, const DrumSection& aor, const DrumPictureOptions& opt) {
  write_file_atomically(path, drum_section_svg(aor, opt));
}

}  // namespace granum
