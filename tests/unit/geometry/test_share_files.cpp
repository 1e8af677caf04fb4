// share/materials/*.toml must hold the paper's Table 5 exactly (reference: share/data/paper/table5_materials.csv).
#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>
#include <string>
#include <toml++/toml.h>

TEST_CASE("material files reproduce Table 5", "[share]") {
  std::ifstream csv(std::string(GRANUM_SHARE_DIR) + "/data/paper/table5_materials.csv");
  REQUIRE(csv);
  std::string line;
  std::getline(csv, line);  // header: material,shear_modulus_Pa,ref,poisson_ratio,ref,density_kg_m3,ref
  int rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty()) continue;
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) f.push_back(cell);
    REQUIRE(f.size() >= 6);
    std::string name = f[0];
    for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    INFO(name);
    const auto tbl = toml::parse_file(std::string(GRANUM_SOURCE_DIR) + "/share/materials/" + name + ".toml");
    CHECK(tbl["name"].value_exact<std::string>().value_or("") == name);
    CHECK(tbl["shear_modulus"].value_exact<double>().value_or(-1) == Approx(std::stod(f[1])));
    CHECK(tbl["poisson_ratio"].value_exact<double>().value_or(-1) == Approx(std::stod(f[3])));
    CHECK(tbl["density"].value_exact<double>().value_or(-1) == Approx(std::stod(f[5])));
    ++rows;
  }
  CHECK(rows == 5);
}
