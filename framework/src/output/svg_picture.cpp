// SVG drum cross-section with particles, profile, fitted line and the AOR value.
#include "granum/output/svg_picture.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <string_view>

#include "granum/core/atomic_file.hpp"
#include "granum/io/svg_document.hpp"

namespace granum {

namespace {
const char* mark_colour(const DrumSection::Mark& m) {
  if (m.used) return "blue";
  if (m.drop == "shell_band") return "#e08000";
  if (m.drop == "outlier") return "red";
  if (m.drop == "trimmed") return "#777777";
  return "#bbbbbb";
}

// Pixel coordinates with two decimals: a 63 000-sphere bed stays sharp without long numbers.
std::string px2(Real v) { return fmt::format("{:.2f}", v); }
std::string px1(Real v) { return fmt::format("{:.1f}", v); }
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
  SvgDocument doc(opt.size_px, opt.size_px);
  doc.element("circle", {{"class", "drum"}, {"cx", px2(cx)}, {"cy", px2(cy)}, {"r", px2(extent * scale)},
                         {"fill", "none"}, {"stroke", "black"}, {"stroke-width", "2"}});
  doc.begin_group({{"fill", "#d9b36c"}, {"stroke", "#8a6d2f"}, {"stroke-width", "0.5"}});
  for (const DrumSection::Disc& d : aor.particles)
    doc.element("circle", {{"class", "particle"}, {"cx", px2(X(d.x))}, {"cy", px2(Y(d.y))}, {"r", px2(d.r * scale)}});
  doc.end_group();
  const std::string label = !aor.has_fit ? "AOR not measured: " + aor.message
                            : !aor.valid ? fmt::format("AOR {:.2f}\u00b0 NOT VALID: {}", aor.angle_deg, aor.message)
                                         : fmt::format("AOR = {:.2f}\u00b0 (R\u00b2 = {:.3f}, {} points)", aor.angle_deg,
                                                       aor.r_squared, std::count_if(aor.profile.begin(), aor.profile.end(), [](const DrumSection::Mark& m) { return m.used; }));
  const std::string sans = "sans-serif";
  doc.element("text", {{"class", "aor"}, {"x", px1(margin / 2)}, {"y", px1(margin * 0.6)}, {"font-family", sans},
                       {"font-size", fmt::format("{}", opt.size_px / 40)}}, label);
  if (aor.shell_band_radius > 0)
    doc.element("circle", {{"class", "shell-band"}, {"cx", px2(cx)}, {"cy", px2(cy)}, {"r", px2(aor.shell_band_radius * scale)},
                           {"fill", "none"}, {"stroke", "#e08000"}, {"stroke-width", "1"}, {"stroke-dasharray", "4 3"}});
  for (const DrumSection::Mark& p : aor.profile)
    doc.element("circle", {{"class", p.used ? "profile-used" : "profile-dropped"}, {"data-drop", p.used ? "" : p.drop},
                           {"cx", px2(X(p.x))}, {"cy", px2(Y(p.y))}, {"r", "2"}, {"fill", p.used ? "blue" : "none"},
                           {"stroke", mark_colour(p)}});
  if (aor.has_fit) {
    // The fit over its own x-range, extended by 10 % at each end so the line is visible beyond the points.
    const Real ext = 0.1 * (aor.fit_x_max - aor.fit_x_min);
    const Real x0 = aor.fit_x_min - ext, x1 = aor.fit_x_max + ext;
    std::vector<SvgAttribute> line{{"class", "fit"}, {"x1", px2(X(x0))}, {"y1", px2(Y(aor.slope * x0 + aor.intercept))},
                                   {"x2", px2(X(x1))}, {"y2", px2(Y(aor.slope * x1 + aor.intercept))},
                                   {"stroke", "red"}, {"stroke-width", "2"}};
    if (!aor.valid) line.push_back({"stroke-dasharray", "8 5"});  // a fit that is not a valid measurement: dashed
    doc.element("line", line);
    // The angle: a horizontal reference from the lower end of the fitted line and an arc up to the line.
    const bool rising = aor.slope > 0;
    const Real xa = rising ? x0 : x1, ya = aor.slope * xa + aor.intercept;
    const Real arm = 0.25 * (x1 - x0) * scale, th = std::atan(std::abs(aor.slope));
    const Real sx = X(xa), sy = Y(ya), dir = rising ? 1 : -1;
    doc.element("path", {{"class", "angle-arc"},
                         {"d", fmt::format("M {:.2f} {:.2f} H {:.2f} M {:.2f} {:.2f} A {:.2f} {:.2f} 0 0 {} {:.2f} {:.2f}",
                                           sx, sy, sx + dir * 1.2 * arm, sx + dir * arm, sy, arm, arm, rising ? 0 : 1,
                                           sx + dir * arm * std::cos(th), sy - arm * std::sin(th))},
                         {"fill", "none"}, {"stroke", "red"}, {"stroke-width", "1"}});
  }
  // A scale bar of a round number of millimetres, about a fifth of the drum's diameter.
  {
    const Real want = 0.4 * extent * 1e3;
    const Real p10 = std::pow(10.0, std::floor(std::log10(want)));
    const Real mm = want >= 5 * p10 ? 5 * p10 : (want >= 2 * p10 ? 2 * p10 : p10);
    const Real bx = px - margin / 2 - mm * 1e-3 * scale, by = px - margin * 1.2;
    doc.element("path", {{"class", "scale"}, {"d", fmt::format("M {:.2f} {:.2f} v 6 H {:.2f} v -6", bx, by, bx + mm * 1e-3 * scale)},
                         {"fill", "none"}, {"stroke", "black"}, {"stroke-width", "1.5"}});
    doc.element("text", {{"class", "scale"}, {"x", px2(bx)}, {"y", px2(by - 4)}, {"font-family", sans},
                         {"font-size", fmt::format("{}", opt.size_px / 55)}}, fmt::format("{:g} mm", mm));
  }
  // The legend: one entry per kind of profile point present.
  {
    static constexpr const char* kinds[][2] = {{"", "profile point, fitted"}, {"shell_band", "in the shell band"},
                                               {"trimmed", "trimmed at an end"}, {"outlier", "outlier"},
                                               {"sparse", "too few particles"}};
    Real ly = margin * 1.1;
    const int fs = opt.size_px / 60;
    doc.begin_group({{"class", "legend"}, {"font-family", sans}, {"font-size", fmt::format("{}", fs)}});
    for (const auto& k : kinds) {
      const bool present = std::any_of(aor.profile.begin(), aor.profile.end(), [&](const DrumSection::Mark& m) {
        return std::string_view(k[0]).empty() ? m.used : (!m.used && m.drop == k[0]);
      });
      if (!present) continue;
      DrumSection::Mark m;
      m.used = std::string_view(k[0]).empty();
      m.drop = k[0];
      doc.element("circle", {{"class", "legend-mark"}, {"cx", px1(px - 0.3 * px)}, {"cy", px1(ly)}, {"r", "3"},
                             {"fill", m.used ? "blue" : "none"}, {"stroke", mark_colour(m)}});
      doc.element("text", {{"class", "legend"}, {"x", px1(px - 0.3 * px + 8)}, {"y", px1(ly + fs * 0.35)}}, k[1]);
      ly += fs * 1.4;
    }
    doc.end_group();
  }
  if (!opt.title.empty())
    doc.element("text", {{"class", "title"}, {"x", px1(margin / 2)}, {"y", px1(px - margin * 0.3)}, {"font-family", sans},
                         {"font-size", fmt::format("{}", opt.size_px / 50)}}, opt.title);
  return doc.str();
}

void write_drum_section_svg(const std::filesystem::path& path, const DrumSection& aor, const DrumPictureOptions& opt) {
  write_file_atomically(path, drum_section_svg(aor, opt));
}

}  // namespace granum
