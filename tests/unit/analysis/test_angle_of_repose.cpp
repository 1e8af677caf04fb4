// AOR extraction on synthetic beds with a known surface slope (vertical, tilted, rotated and reflected drum frames).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "bed_fixture.hpp"
#include "granum/analysis/angle_of_repose.hpp"
#include "granum/analysis/line_fit.hpp"

using namespace granum;
using granum::test::make_bed;

namespace {
const Real R = 0.075, L = 0.05, r = 1.5e-3;
const Vec3 g(0, 0, -9.81);

// World position of drum-local (x, y, s) for a frame: base + x ex + y ey + s a.
auto mapper(const DrumFrame& f) {
  const CrossSectionAxes ax = cross_section_axes(f);
  return [=](const Vec3& l) { return Vec3(f.base_centre + l.x() * ax.x + l.y() * ax.y + l.z() * ax.a); };
}
}  // namespace

TEST_CASE("cross-section axes of the paper's drum orientations", "[aor]") {
  const DrumFrame v = drum_frame_from_plate_angle(90, R, L, Vec3::Zero(), g, Vec3(1, 0, 0));
  CHECK((v.axis - Vec3(1, 0, 0)).norm() < 1e-12);
  const CrossSectionAxes a = cross_section_axes(v);
  CHECK((a.y - Vec3(0, 0, 1)).norm() < 1e-12);      // up
  CHECK(std::abs(a.x.dot(g)) < 1e-12);               // horizontal
  CHECK(a.x.cross(a.y).dot(a.a) == Approx(1.0));     // right-handed (x, y, a)
  const DrumFrame t = drum_frame_from_plate_angle(45, R, L, Vec3::Zero(), g, Vec3(1, 0, 0));
  CHECK(t.axis.z() == Approx(std::sqrt(0.5)));        // axis raised 45°, base below the cover
  const CrossSectionAxes b = cross_section_axes(t);
  CHECK(std::abs(b.x.dot(g)) < 1e-12);
  CHECK(std::abs(b.x.dot(t.axis)) < 1e-12);
  CHECK(b.y.z() == Approx(std::sqrt(0.5)));           // steepest ascent within the tilted plane
  DrumFrame vertical_axis;
  vertical_axis.axis = Vec3::UnitZ();
  vertical_axis.gravity = g;
  CHECK_THROWS_AS(cross_section_axes(vertical_axis), std::invalid_argument);
}

TEST_CASE("AOR recovered from lattice beds within 0.5 degrees", "[aor]") {
  const Real alpha = GENERATE(90.0, 45.0);
  const Real angle = GENERATE(20.0, 36.0, 50.0);
  const DrumFrame f = drum_frame_from_plate_angle(alpha, R, L, Vec3(0.01, -0.2, 0.3), g, Vec3(0.3, 1, 0));
  const auto bed = make_bed(angle, R, L, r, 0.0, 0.012, mapper(f));
  const AorResult res = measure_angle_of_repose(bed.centres, bed.radii, f);
  INFO("alpha " << alpha << ", true " << angle << ", measured " << res.angle_deg << ", R2 " << res.r_squared
                << ", points " << res.points_used << ", slab " << res.particles_in_slab << ": " << res.message);
  REQUIRE(res.ok);
  CHECK(std::abs(res.angle_deg - angle) < 0.5);
  CHECK(res.r_squared > 0.99);
  CHECK(res.points_used > 20);
  CHECK(res.slope > 0);
  // Trimming: the fitted x-range is the middle of the profile.
  CHECK(res.fit_x_min > res.profile.front().x);
  CHECK(res.fit_x_max < res.profile.back().x);
  // The slab at the cover sees the flat far layers instead: slab selection really picks the chosen wall.
  AorOptions cover;
  cover.slab_start = L - 4 * r * 1.05;
  const AorResult far = measure_angle_of_repose(bed.centres, bed.radii, f, cover);
  REQUIRE(far.ok);
  CHECK(far.angle_deg < 0.5);
}

TEST_CASE("AOR is invariant under rotation and reflection of the world", "[aor]") {
  const Real angle = 36.0;
  const Mat3 rot = Eigen::AngleAxis<Real>(1.1, Vec3(0.2, -0.7, 0.4).normalized()).toRotationMatrix();
  const Mat3 reflect = Vec3(1, -1, 1).asDiagonal();
  for (const Mat3& q : {Mat3(rot), Mat3(rot * reflect)}) {
    const DrumFrame base = drum_frame_from_plate_angle(45, R, L, Vec3::Zero(), g, Vec3(1, 0, 0));
    const auto bed0 = make_bed(angle, R, L, r, 0.0, 0.012, mapper(base));
    DrumFrame f = base;
    f.axis = q * base.axis;
    f.gravity = q * base.gravity;
    f.base_centre = q * base.base_centre + Vec3(1, 2, 3);
    std::vector<Vec3> moved;
    for (const Vec3& c : bed0.centres) moved.push_back(q * c + Vec3(1, 2, 3));
    const AorResult a = measure_angle_of_repose(bed0.centres, bed0.radii, base);
    const AorResult b = measure_angle_of_repose(moved, bed0.radii, f);
    REQUIRE(b.ok);
    INFO("det " << q.determinant() << ": " << a.angle_deg << " vs " << b.angle_deg);
    CHECK(std::abs(b.angle_deg - angle) < 0.5);
    // A rotation leaves the projected picture unchanged; a reflection mirrors it, so the bins sample other x.
    CHECK(b.angle_deg == Approx(a.angle_deg).margin(q.determinant() > 0 ? 1e-6 : 0.2));
    // A reflection mirrors the picture: the slope's sign flips, the angle does not.
    CHECK((b.slope > 0) == (q.determinant() > 0));
  }
}

TEST_CASE("AOR is robust to positional noise, size spread and stray particles", "[aor]") {
  const Real angle = GENERATE(20.0, 36.0, 50.0);
  const DrumFrame f = drum_frame_from_plate_angle(90, R, L, Vec3::Zero(), g, Vec3(0, 1, 0));
  auto to_world = mapper(f);
  auto bed = make_bed(angle, R, L, r, 0.4 * r, 0.012, to_world, 7);
  // Three saltating particles well above the bed, in the slab, in the fitted middle region.
  for (Real x : {-0.01, 0.0, 0.012}) {
    bed.centres.push_back(to_world(Vec3(x, std::tan(angle / kDegPerRad) * x + 6 * r, 2 * r)));
    bed.radii.push_back(r);
  }
  const AorResult res = measure_angle_of_repose(bed.centres, bed.radii, f);
  INFO("true " << angle << ", measured " << res.angle_deg << ", R2 " << res.r_squared);
  REQUIRE(res.ok);
  CHECK(std::abs(res.angle_deg - angle) < 0.5);
  // The stray particles' envelope points exist and were rejected as outliers.
  std::size_t high = 0, high_used = 0;
  for (const ProfilePoint& p : res.profile)
    if (p.y > res.slope * p.x + res.intercept + 3 * r) {
      ++high;
      high_used += p.used ? 1 : 0;
    }
  CHECK(high >= 3);
  CHECK(high_used == 0);
}

TEST_CASE("AOR reports failures instead of throwing", "[aor]") {
  DrumFrame f;
  f.gravity = Vec3(0, -9.81, 0);
  const std::vector<Vec3> none;
  const std::vector<Real> no_r;
  CHECK_FALSE(measure_angle_of_repose(none, no_r, f).ok);
  const std::vector<Vec3> far{Vec3(0, 0, 1), Vec3(0.01, 0, 1), Vec3(0.02, 0, 1)};
  const std::vector<Real> rr{1e-3, 1e-3, 1e-3};
  const AorResult res = measure_angle_of_repose(far, rr, f);
  CHECK_FALSE(res.ok);
  CHECK_THAT(res.message, Catch::Contains("slab"));
}

TEST_CASE("line fit against exact data", "[aor]") {
  const std::vector<Real> x{0, 1, 2, 3, 4}, y{1, 3, 5, 7, 9};
  const LineFit f = fit_line(x, y);
  CHECK(f.slope == Approx(2.0));
  CHECK(f.intercept == Approx(1.0));
  CHECK(f.r_squared == Approx(1.0));
  const std::vector<Real> yn{1.1, 2.9, 5.2, 6.8, 9.0};
  const LineFit g2 = fit_line(x, yn);
  CHECK(g2.slope == Approx(1.97).margin(1e-12));  // Σdx dy / Σdx² = 19.7 / 10
  CHECK(g2.r_squared < 1.0);
  const auto c = fit_legendre3(x, y);
  CHECK(c[2] == Approx(0.0).margin(1e-12));
  CHECK(c[3] == Approx(0.0).margin(1e-12));
  const std::vector<Real> one{1};
  CHECK_THROWS_AS(fit_line(one, one), std::invalid_argument);
}

namespace {
// A bed under y = tan(angle)·x whose upper end climbs the shell: a ridge `ridge` thick along the shell from where the
// line meets it up to the top (90°) (what a turning base at high wall friction does next to itself in the tilted drum).
granum::test::Bed climbing_bed(Real angle_deg, Real ridge, const DrumFrame& f) {
  granum::test::Bed bed;
  auto to_world = mapper(f);
  const Real m = std::tan(angle_deg / kDegPerRad), spacing = 2 * r, row = spacing * std::sqrt(3.0) / 2;
  int layer = 0;
  for (Real s = r; s <= L - r; s += spacing, ++layer) {
    int irow = 0;
    for (Real y = -R; y <= R; y += row, ++irow)
      for (Real x = -R + (irow % 2) * r + (layer % 2) * r * 0.5; x <= R; x += spacing) {
        const Real rho = std::hypot(x, y), phi = std::atan2(y, x) * kDegPerRad;
        if (rho > R - r) continue;
        const bool under_line = y <= m * x - r;
        const bool on_ridge = rho >= R - ridge && phi >= angle_deg && phi <= 90;
        if (!under_line && !on_ridge) continue;
        bed.centres.push_back(to_world(Vec3(x, y, s)));
        bed.radii.push_back(r);
      }
  }
  return bed;
}
}  // namespace

TEST_CASE("AOR of a bed that climbs the shell: the shell band is dropped, not fitted", "[aor]") {
  const Real angle = GENERATE(30.0, 40.0);
  const DrumFrame f = drum_frame_from_plate_angle(45, R, L, Vec3(0.01, -0.2, 0.3), g, Vec3(0.3, 1, 0));
  const auto bed = climbing_bed(angle, 6 * r, f);
  const AorResult res = measure_angle_of_repose(bed.centres, bed.radii, f);
  INFO("true " << angle << ", measured " << res.angle_deg << ", R2 " << res.r_squared << ", shell share "
               << res.shell_share << ", chord fraction " << res.chord_fraction << ": " << res.message);
  REQUIRE(res.ok);
  CHECK(std::abs(res.angle_deg - angle) < 1.0);
  // The envelope over the ridge follows the shell: those points are in the band, reported, and never fitted.
  CHECK(res.shell_share > 0.25);
  std::size_t band = 0;
  for (const ProfilePoint& p : res.profile)
    if (p.drop == ProfilePoint::Drop::shell_band) {
      ++band;
      CHECK_FALSE(p.used);
      CHECK(std::hypot(p.x, p.y) > R - 2 * r * 1.0001);
    }
  CHECK(band > 10);
  for (const ProfilePoint& p : res.profile)
    if (p.used) CHECK(std::hypot(p.x, p.y) <= R - 2 * r);
  // The ridge hides the line wherever it runs above it (all x > 0), so the fit spans the middle 60 % of the line's
  // left half: 0.6 · R cos θ · (1 / cos θ) / 2R = 0.3 of the chord, minus the band at the lower end.
  CHECK(res.chord_fraction > 0.25);
  CHECK(res.chord_fraction < 0.35);
  // Without the band (radius unknown) the same profile is the old measurement: the shell arc drags the fit off.
  DrumFrame blind = f;
  blind.radius = 0;
  const AorResult old = measure_angle_of_repose(bed.centres, bed.radii, blind);
  INFO("without the band: " << old.angle_deg);
  CHECK(std::abs(old.angle_deg - angle) > 5.0);
}

TEST_CASE("AOR sample whose fit spans too little of the chord is invalid, with the reason", "[aor]") {
  // A pile riding a ridge 0.6 R thick on the shell: off the band only a stub of the slope is left to fit.
  const DrumFrame f = drum_frame_from_plate_angle(90, R, L, Vec3::Zero(), g, Vec3(1, 0, 0));
  const auto bed = climbing_bed(30.0, 0.6 * R, f);
  AorOptions o;
  o.min_chord_fraction = 0.5;
  const AorResult res = measure_angle_of_repose(bed.centres, bed.radii, f, o);
  INFO("chord fraction " << res.chord_fraction << ", angle " << res.angle_deg << ": " << res.message);
  CHECK(res.fitted);
  CHECK_FALSE(res.ok);
  CHECK(res.chord_fraction < 0.5);
  CHECK_THAT(res.message, Catch::Contains("chord"));
  o.min_chord_fraction = 0;  // the check off: the same fit counts
  CHECK(measure_angle_of_repose(bed.centres, bed.radii, f, o).ok);
}
