// `[materials.NAME] from = "steel"`: a scenario takes a shipped material's values (share/materials, the paper's
// Table 5) by name; keys written beside `from` win; a wrong name is refused at its key with a suggestion.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "cli_run.hpp"
#include "granum/diagnostics.hpp"
#include "granum/scenario/scenario.hpp"

namespace fs = std::filesystem;

// Everything of this file in its own namespace: the unity build merges the test files of a target, whose
// helpers may share names.
namespace test_material_library_cases {
namespace {

// The demo drum with its wheat and steel taken from the library instead of its own numbers.
fs::path write_scenario(const fs::path& dir, const std::string& materials) {
  const fs::path f = dir / "s.toml";
  std::ofstream(f) << "extends = \"" << std::string(GRANUM_SOURCE_DIR) << "/examples/wheat_drum/demo.toml\"\n"
                   << materials;
  return f;
}

granum::Scenario load(const fs::path& f) {
  granum::Runtime rt(std::vector<fs::path>{GRANUM_BUILD_PLUGIN_DIR});
  rt.share_dir = fs::path(GRANUM_SOURCE_DIR) / "share";
  return granum::load_scenario(f, {}, rt);
}

}  // namespace

TEST_CASE("a material taken from the library by name has the library's values and the scenario's own overrides",
          "[scenario][materials]") {
  const fs::path d = granum::test::fresh_temp_dir("granum_test_materials");
  // new names beside the demo's own materials (a key written in the scenario would win over the library's)
  const fs::path f = write_scenario(d, "[materials.steel2]\nfrom = \"steel\"\n[materials.steel3]\nfrom = \"steel\"\n"
                                       "density = 7000.0\n");
  const granum::Scenario sc = load(f);
  const auto& m = sc.materials;
  const auto s2 = m.id("steel2"), s3 = m.id("steel3");
  REQUIRE(s2 >= 0);
  REQUIRE(s3 >= 0);
  CHECK(m[s2].shear_modulus == 8.23e10);  // share/materials/steel.toml (Table 5)
  CHECK(m[s2].poisson_ratio == 0.30);
  CHECK(m[s2].density == 7850.0);
  CHECK(m[s3].density == 7000.0);  // the scenario's own key wins
  CHECK(m[s3].shear_modulus == 8.23e10);
  // the resolved scenario holds the values, not the reference
  const std::string resolved = sc.resolved_toml();
  CHECK(resolved.find("\nfrom = ") == std::string::npos);
  fs::remove_all(d);
}

TEST_CASE("a library material that does not exist is refused at its from key with a suggestion", "[scenario][materials]") {
  const fs::path d = granum::test::fresh_temp_dir("granum_test_materials_bad");
  const fs::path f = write_scenario(d, "[materials.steel2]\nfrom = \"steal\"\n");
  try {
    (void)load(f);
    FAIL("accepted an unknown library material");
  } catch (const granum::ConfigError& e) {
    const std::string text = e.what();
    INFO(text);
    CHECK(text.find("s.toml:3:") != std::string::npos);
    CHECK(text.find("materials.steel2.from") != std::string::npos);
    CHECK(text.find("did you mean \"steel\"") != std::string::npos);
  }
  fs::remove_all(d);
}

}  // namespace test_material_library_cases
