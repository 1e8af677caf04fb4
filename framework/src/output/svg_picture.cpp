// SVG drum cross-section with particles, profile, fitted line and the AOR value.
#include "granum/output/svg_picture.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "granum/core/atomic_file.hpp"
#include "granum/output/xml.hpp"

namespace granum {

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
  for (const DrumSection::Mark& p : aor.profile)
    fmt::format_to(out, "  <circle class=\"{}\" cx=\"{:.2f}\" cy=\"{:.2f}\" r=\"2\" fill=\"{}\" stroke=\"blue\"/>\n",
                   p.used ? "profile-used" : "profile-dropped", X(p.x), Y(p.y), p.used ? "blue" : "none");
  if (aor.has_fit) {
    // The fit over its own x-range, extended by 10 % at each end so the line is visible beyond the points.
    const Real ext = 0.1 * (aor.fit_x_max - aor.fit_x_min);
    const Real x0 = aor.fit_x_min - ext, x1 = aor.fit_x_max + ext;
    fmt::format_to(out, "  <line class=\"fit\" x1=\"{:.2f}\" y1=\"{:.2f}\" x2=\"{:.2f}\" y2=\"{:.2f}\" stroke=\"red\" "
                   "stroke-width=\"2\"/>\n", X(x0), Y(aor.slope * x0 + aor.intercept), X(x1),
                   Y(aor.slope * x1 + aor.intercept));
  }
  const std::string label = aor.has_fit ? fmt::format("AOR = {:.2f}\u00b0 (R\u00b2 = {:.3f}, {} points)", aor.angle_deg,
                                                 aor.r_squared, std::count_if(aor.profile.begin(), aor.profile.end(), [](const DrumSection::Mark& m) { return m.used; }))
                                   : "AOR not measured: " + aor.message;
  fmt::format_to(out, "  <text class=\"aor\" x=\"{:.1f}\" y=\"{:.1f}\" font-family=\"sans-serif\" font-size=\"{}\">{}</text>\n",
                 margin / 2, margin * 0.6, opt.size_px / 40, xml_escape(label));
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
