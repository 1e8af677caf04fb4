#pragma once
// Drum cross-section picture (SVG), what the paper's Figs 3–4 show: the slab's particles projected onto the
// cross-section (view from the cover, x right, y up — see analysis/angle_of_repose.hpp), the drum outline, the
// extracted free-surface profile (used points filled, discarded ones hollow) and the fitted line, with the AOR.
//
// The input is a plain struct so that `output` does not depend on `analysis` (module graph: output → geometry, io).
// From an AorResult `a`:  slab → particles {d.x, d.y, d.r}; profile → {p.x, p.y, p.used, drop reason};
// has_fit = a.fitted, valid = a.ok; slope/intercept/fit_x_min/fit_x_max/angle_deg/r_squared copied;
// message = a.message. The picture carries a millimetre scale bar, the angle's arc and a legend of the point kinds.
#include <filesystem>
#include <string>
#include <vector>

#include "granum/core/types.hpp"

namespace granum {

struct DrumSection {
  struct Disc {
    Real x = 0, y = 0, r = 0;  // m, cross-section coordinates (origin on the drum axis)
  };
  struct Mark {
    Real x = 0, y = 0;
    bool used = false;
    std::string drop;  // why not used: "sparse", "shell_band", "trimmed", "outlier" (empty when used)
  };
  std::vector<Disc> particles;
  std::vector<Mark> profile;
  bool has_fit = false;
  bool valid = true;     // a fitted line that is not a valid measurement is drawn dashed, with `message`
  Real shell_band_radius = 0;  // m, inner edge of the shell band (0: none drawn)
  Real slope = 0, intercept = 0, fit_x_min = 0, fit_x_max = 0;
  Real angle_deg = 0, r_squared = 0;
  std::string message;  // shown when !has_fit
};

struct DrumPictureOptions {
  Real drum_radius = 0;   // m; ≤ 0: fitted around the particles
  int size_px = 800;      // width = height
  std::string title;      // e.g. "steel, alpha = 45 deg, t = 12.0 s"
};

// Elements carry classes so that tools and tests can find them: circle.drum (one), circle.particle (one per
// particle), circle.profile-used / circle.profile-dropped (data-drop = the reason), line.fit, path.scale,
// path.angle-arc, g.legend, text.aor, text.title.
std::string drum_section_svg(const DrumSection& section, const DrumPictureOptions& options = {});
void write_drum_section_svg(const std::filesystem::path& path, const DrumSection& section,
                            const DrumPictureOptions& options = {});

}  // namespace granum
