// observer/wall_load through `granum run` on the small test drum (300 spheres). References are conservation laws:
// a bed at rest in a drum that does not turn weighs on it with its weight (the walls' total force is M g); in a
// turning drum the drive's mean torque balances the mean moment of the bed's weight about the axis (the bed's angular
// momentum does not grow), and the drive's power is positive (it makes up for what the contacts dissipate).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include <sstream>

#include "cli_run.hpp"
#include "reduced_size.hpp"
#include "granum/core/types.hpp"
#include "unit/output/xml_check.hpp"

namespace fs = std::filesystem;
using granum::kPi;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_wall_load_cases {
namespace {

struct Run {
  fs::path dir;
  nlohmann::json results;
};

Run run_drum(const std::string& name, double rpm, double duration) {
  const fs::path d = granum::test::fresh_temp_dir("granum_wall_load_" + name);
  const fs::path drum = fs::path(GRANUM_TEST_DATA_DIR) / "scenarios" / "small_drum.toml";
  std::ofstream(d / "drum.toml") << "extends = \"" << drum.string() << "\"\n[simulation]\nduration = " << duration
                                 << "\nthreads = 1\n[walls.drum]\nrpm = " << rpm
                                 << "\n[observers.load]\ntype = \"wall_load\"\ninterval = 0.005\naverage_from = "
                                 << duration / 2 << "\n[observers.frames]\ntype = \"vtk\"\ninterval = 1.0\ncontacts = true\n";
  const int rc = granum::test::run_granum_cli("run \"" + (d / "drum.toml").string() + "\" --output \"" + (d / "run").string() + "\"",
                                              d / "log.txt");
  INFO(granum::test::slurp_file(d / "log.txt"));
  REQUIRE(rc == 0);
  REQUIRE(fs::exists(d / "run" / "wall_load.csv"));
  return {d / "run", nlohmann::json::parse(granum::test::slurp_file(d / "run" / "results.json"))["results"]};
}

// 300 spheres of 3.5 mm at 1370 kg/m^3 (small_drum.toml).
const double kBedWeight = 300 * 1370.0 * 4.0 / 3.0 * kPi * 0.00175 * 0.00175 * 0.00175 * 9.81;

}  // namespace

TEST_CASE("wall_load: a bed at rest weighs on the drum with its weight", "[integration][wall_load]") {
  const Run run = run_drum("rest", 0.0, 0.3);
  const auto& r = run.results;
  INFO("force on the drum " << r["load.drum.force_mean_z_N"] << " N, bed weight " << kBedWeight << " N");
  CHECK(r["load.drum.samples"].get<double>() >= 20);
  CHECK(-r["load.drum.force_mean_z_N"].get<double>() == Approx(kBedWeight).epsilon(0.01));  // pushed down: -z
  CHECK(std::abs(r["load.drum.force_mean_x_N"].get<double>()) < 0.01 * kBedWeight);
  CHECK(std::abs(r["load.drum.drive_power_mean_W"].get<double>()) == 0.0);  // a drum that does not turn does no work

  // The last VTK frame's per-sphere contact forces: the particle-particle forces cancel in pairs, so their sum is
  // what the walls push on the bed, minus what wall_load's last row says the bed pushes on the walls; about the weight.
  const auto pvd = granum::test::parse_xml(granum::test::slurp_file(run.dir / "simulation.pvd"));
  std::string last_particles, last_contacts;
  for (const auto* f : pvd.find_all("DataSet")) {
    if (f->attrs.at("part") == "0") last_particles = f->attrs.at("file");
    if (f->attrs.at("part") == "2") last_contacts = f->attrs.at("file");
  }
  const auto vtu = granum::test::parse_xml(granum::test::slurp_file(run.dir / last_particles));
  std::vector<double> f;
  for (const auto* a : vtu.find_all("DataArray"))
    if (a->attrs.count("Name") && a->attrs.at("Name") == "force") {
      std::istringstream is(a->text);
      for (double x; is >> x;) f.push_back(x);
    }
  REQUIRE(f.size() == 3 * 300);
  double fz = 0;
  for (std::size_t k = 2; k < f.size(); k += 3) fz += f[k];
  std::ifstream csv(run.dir / "wall_load.csv");
  std::string line, last;
  while (std::getline(csv, line)) last = line;
  std::vector<std::string> cells;
  std::istringstream ls(last);
  for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
  REQUIRE(cells.size() == 15);
  CHECK(fz == Approx(-std::stod(cells[6])).epsilon(1e-6));
  CHECK(fz == Approx(kBedWeight).epsilon(0.05));
  // The contact network of that frame opens as PolyData with one line per contact.
  const auto vtp = granum::test::parse_xml(granum::test::slurp_file(run.dir / last_contacts));
  CHECK(std::stoi(vtp.find_all("Piece").at(0)->attrs.at("NumberOfLines")) > 300);
}

TEST_CASE("wall_load: the drive torque of a turning drum balances the moment of the bed's weight", "[integration][wall_load]") {
  // Under the sanitizers (GRANUM_TEST_REDUCED=1) a shorter run walks the same code; the balance is asserted at full
  // length in the Release suite.
  const bool reduced = granum::test::reduced_size();
  const auto r = run_drum("turning", 20.0, reduced ? 0.5 : 1.2).results;
  const double drive = r["load.drum.drive_torque_mean_Nm"].get<double>();
  const double weight = r["load.drum.weight_torque_mean_Nm"].get<double>();
  INFO("drive torque " << drive << " N m, moment of the weight " << weight << " N m, power "
                       << r["load.drum.drive_power_mean_W"] << " W");
  // The bed leans to one side (its moment is of the order of its weight times a few millimetres) ...
  CHECK(std::abs(weight) > 0.002 * kBedWeight * 0.075);
  // ... and the drive holds it there: the two balance to 2 % (the rest is the change of the bed's angular
  // momentum over the averaging window and the sampling of a fluctuating torque).
  if (!reduced) CHECK(-drive == Approx(weight).epsilon(0.02));
  CHECK(r["load.drum.drive_power_mean_W"].get<double>() > 0);
}

}  // namespace test_wall_load_cases
