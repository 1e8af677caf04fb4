// shape/clump and shape/ellipsoid_clump through a scenario. References: the union volume of two overlapping equal
// spheres (two spheres minus their lens, pi (4r + d)(2r - d)^2 / 12), a sphere (an ellipsoid clump of L = W = T),
// and the construction's promise that the clump is exactly L long, W wide and T thick; the paddy example's grain
// against the published measurements of that grain (share/data/seeds/paddy_alikazemi.csv).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.hpp"
#include "granum/io/csv_table.hpp"
#include "granum/scenario/builder.hpp"
#include "granum/scenario/scenario.hpp"

using namespace granum;
namespace fs = std::filesystem;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_clump_shapes_cases {
namespace {

std::vector<ShapeLibraryEntry> shapes_of(const std::string& shape_tables, const fs::path& dir) {
  const fs::path f = dir / "scenario.toml";
  std::ofstream(f) << "[simulation]\nduration = 0.01\n\n[materials.grain]\nshear_modulus = 1.0e7\npoisson_ratio = 0.25\n"
                      "density = 1200.0\n\n[contact]\ntype = \"hertz_mindlin\"\n\n[integrator]\ntype = \"euler\"\n\n"
                   << shape_tables;
  Runtime rt({fs::path(GRANUM_BUILD_PLUGIN_DIR)});
  rt.share_dir = fs::path(GRANUM_SOURCE_DIR) / "share";
  Scenario sc = load_scenario(f, {}, rt);
  return build_scenario(sc, rt, nullptr).shapes;
}

std::string error_of(const std::string& shape_tables, const fs::path& dir) {
  try {
    shapes_of(shape_tables, dir);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

// Length, width and thickness of a clump in its body frame (x: smallest moment, the long axis).
Vec3 extents(const ShapeLibraryEntry& e) {
  Vec3 m = Vec3::Zero();
  for (std::size_t k = 0; k < e.shape.radii.size(); ++k)
    for (int d = 0; d < 3; ++d) m[d] = std::max(m[d], std::abs(e.shape.offsets[k][d]) + e.shape.radii[k]);
  return 2 * m;
}

}  // namespace

TEST_CASE("shape/clump: listed spheres get the mass of their union, from tables or a CSV file", "[integration][shape]") {
  const fs::path d = test::fresh_temp_dir("granum_clump");
  const Real r = 1e-3, dist = 1e-3;
  const auto tables = shapes_of(R"([shapes.pair]
type = "clump"
material = "grain"
label = "two spheres"
[[shapes.pair.spheres]]
centre = [0.0, 0.0, 0.0]
diameter = 2.0e-3
[[shapes.pair.spheres]]
centre = [0.0, 1.0e-3, 0.0]
diameter = 2.0e-3
)", d);
  REQUIRE(tables.size() == 1);
  const ShapeLibraryEntry& e = tables[0];
  const Real lens = kPi * (4 * r + dist) * (2 * r - dist) * (2 * r - dist) / 12;
  const Real volume = 2 * 4.0 / 3.0 * kPi * r * r * r - lens;
  CHECK(e.label == "two spheres");
  CHECK(e.volume == Approx(volume).epsilon(1e-3));
  CHECK(e.mass == Approx(1200.0 * volume).epsilon(1e-3));
  // Recentred on the centre of mass, the line of centres on the body x axis (the smallest moment).
  CHECK(std::abs(e.shape.offsets[0].x()) == Approx(dist / 2).epsilon(1e-9));
  CHECK(std::abs(e.shape.offsets[0].y()) < 1e-12);
  CHECK(extents(e).x() == Approx(2 * r + dist).epsilon(1e-9));

  std::ofstream(d / "pair.csv") << "x,y,z,diameter\n0,0,0,2.0e-3\n0,1.0e-3,0,2.0e-3\n";
  const auto csv = shapes_of("[shapes.pair]\ntype = \"clump\"\nmaterial = \"grain\"\nfile = \"pair.csv\"\n", d);
  CHECK(csv.at(0).mass == e.mass);
  CHECK(csv.at(0).inertia == e.inertia);

  std::ofstream(d / "bad.csv") << "x,y,z,diameter\n0,0,0,-1\n";
  CHECK_THAT(error_of("[shapes.pair]\ntype = \"clump\"\nmaterial = \"grain\"\nfile = \"bad.csv\"\n", d),
             Catch::Contains("bad.csv:2:7"));
}

TEST_CASE("shape/ellipsoid_clump: a seed exactly L long, W wide and T thick, and a sphere when L = W = T",
          "[integration][shape]") {
  const fs::path d = test::fresh_temp_dir("granum_ellipsoid_clump");
  const auto round = shapes_of("[shapes.s]\ntype = \"ellipsoid_clump\"\nmaterial = \"grain\"\nlength = 4.0e-3\n"
                               "width = 4.0e-3\nthickness = 4.0e-3\n", d);
  REQUIRE(round.size() == 1);
  CHECK(round[0].volume == Approx(4.0 / 3.0 * kPi * 8e-9).epsilon(1e-9));  // every sphere is the one sphere
  const auto rice = shapes_of(R"([shapes.rice]
type = "ellipsoid_clump"
material = "grain"
sizes = [{ length = 7.0e-3, width = 2.2e-3, thickness = 1.7e-3, fraction = 3.0 },
         { length = 6.0e-3, width = 2.0e-3, thickness = 1.6e-3, fraction = 1.0 }]
)", d);
  REQUIRE(rice.size() == 2);
  CHECK(rice[0].fraction == Approx(0.75));
  CHECK(rice[0].shape.radii.size() == 21);  // 3 rows (W > 1.1 T) of 7
  const Vec3 ext = extents(rice[0]);
  CHECK(ext.x() == Approx(7.0e-3).epsilon(1e-9));
  CHECK(ext.y() == Approx(2.2e-3).epsilon(1e-9));
  CHECK(ext.z() == Approx(1.7e-3).epsilon(1e-9));
  // Inside the ellipsoid but filling most of it.
  const Real ellipsoid = 4.0 / 3.0 * kPi * 3.5e-3 * 1.1e-3 * 0.85e-3;
  INFO("union volume / ellipsoid volume " << rice[0].volume / ellipsoid);
  CHECK(rice[0].volume < ellipsoid);
  CHECK(rice[0].volume > 0.85 * ellipsoid);  // 0.92 for these sizes

  CHECK_THAT(error_of("[shapes.s]\ntype = \"ellipsoid_clump\"\nmaterial = \"grain\"\nlength = 2.0e-3\nwidth = 3.0e-3\n"
                      "thickness = 1.0e-3\n", d),
             Catch::Contains("needs length >= width >= thickness"));
  CHECK_THAT(error_of("[shapes.s]\ntype = \"ellipsoid_clump\"\nmaterial = \"grain\"\nlength = 4.0e-3\nwidth = 3.0e-3\n"
                      "thickness = 1.0e-3\nper_row = 4\n", d),
             Catch::Contains("must be odd"));
}

TEST_CASE("examples/other_seeds/paddy_alikazemi.toml: the grain has the measured size and mass", "[integration][shape]") {
  const fs::path src(GRANUM_SOURCE_DIR);
  const io::CsvTable m = io::CsvTable::read(src / "share" / "data" / "seeds" / "paddy_alikazemi.csv");
  std::size_t row = 0;
  while (m.number(row, "moisture_db_percent") != 8.0) ++row;  // the example is the 8 % d.b. grain
  Runtime rt({fs::path(GRANUM_BUILD_PLUGIN_DIR)});
  rt.share_dir = src / "share";
  Scenario sc = load_scenario(src / "examples" / "other_seeds" / "paddy_alikazemi.toml", {}, rt);
  const auto shapes = build_scenario(sc, rt, nullptr).shapes;
  REQUIRE(shapes.size() == 1);
  const Vec3 lwt = extents(shapes[0]);
  CHECK(lwt.x() == Approx(m.number(row, "length_mm") * 1e-3).epsilon(1e-6));
  CHECK(lwt.y() == Approx(m.number(row, "width_mm") * 1e-3).epsilon(1e-6));
  CHECK(lwt.z() == Approx(m.number(row, "thickness_mm") * 1e-3).epsilon(1e-6));
  // One grain weighs the thousandth part of the thousand-grain mass (the density is chosen for it: within 0.5 %).
  CHECK(shapes[0].mass == Approx(m.number(row, "thousand_grain_mass_g") * 1e-6).epsilon(5e-3));
  // The clump's union is the grain's volume less what spheres cannot fill: 85-100 % of the measured volume.
  const double fill = shapes[0].volume / (m.number(row, "volume_mm3") * 1e-9);
  CHECK(fill > 0.85);
  CHECK(fill < 1.0);
}

}  // namespace test_clump_shapes_cases
