// Settings bound to their specs: a scenario table validated against the bound schema fills every field from its
// key (given values, defaults, an absent optional left empty), and a field bound to a spec of another type, or an
// optional bound the wrong way, is refused when the schema is built.
#include <catch2/catch.hpp>

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "granum/config/validate.hpp"
#include "granum/settings_schema.hpp"

using namespace granum;

namespace test_settings_schema_cases {

struct Settings {
  Real interval = -1;
  int count = -1;
  long long seed = -1;
  bool pictures = false;
  std::string file;
  Vec3 axis = Vec3::Zero();
  std::vector<Real> sizes;
  std::vector<std::string> names;
  std::optional<Real> limit;
  std::optional<std::string> label;
};

const SettingsSchema<Settings>& schema() {
  static const auto s =
      SettingsSchema<Settings>()
          .field(&Settings::interval, ParamSpec::real("interval", "s", "time between rows").positive().def(0.01))
          .field(&Settings::count, ParamSpec::integer("count", "how many").range(1, 1000))
          .field(&Settings::seed, ParamSpec::integer("seed", "random seed").def(7))
          .field(&Settings::pictures, ParamSpec::boolean("pictures", "write pictures").def(true))
          .field(&Settings::file, ParamSpec::string("file", "file name").def("out.csv"))
          .field(&Settings::axis, ParamSpec::vec3("axis", "", "axis").def(ParamValue(Vec3(0, 0, 1))))
          .field(&Settings::sizes, ParamSpec::real_list("sizes", "m", "sizes").def(ParamValue(std::vector<Real>{})))
          .field(&Settings::names, ParamSpec::string_list("names", "names").def(ParamValue(std::vector<std::string>{})))
          .field(&Settings::limit, ParamSpec::real("limit", "J", "stop above this").opt())
          .field(&Settings::label, ParamSpec::string("label", "a label").opt());
  return s;
}

Settings read(const std::string& toml_text) {
  const toml::table t = toml::parse(toml_text);
  Diagnostics diags;
  const ParamTable p = validate_table(t, schema().specs(), "observers.x", diags, nullptr);
  REQUIRE(diags.empty());
  return schema().read(p);
}

}  // namespace test_settings_schema_cases

using namespace test_settings_schema_cases;

TEST_CASE("settings schema: every bound field is read from its key, defaults and absent optionals included", "[params]") {
  const Settings given = read("interval = 0.5\ncount = 12\nseed = 99\npictures = false\nfile = \"a.csv\"\n"
                              "axis = [1.0, 0.0, 0.0]\nsizes = [1e-3, 2e-3]\nnames = [\"a\", \"b\"]\nlimit = 3.5\n"
                              "label = \"L\"\n");
  CHECK(given.interval == 0.5);
  CHECK(given.count == 12);
  CHECK(given.seed == 99);
  CHECK_FALSE(given.pictures);
  CHECK(given.file == "a.csv");
  CHECK(given.axis == Vec3(1, 0, 0));
  CHECK(given.sizes == std::vector<Real>{1e-3, 2e-3});
  CHECK(given.names == std::vector<std::string>{"a", "b"});
  REQUIRE(given.limit.has_value());
  CHECK(*given.limit == 3.5);
  CHECK(given.label == std::optional<std::string>("L"));

  const Settings defaults = read("count = 3\n");
  CHECK(defaults.interval == 0.01);
  CHECK(defaults.count == 3);
  CHECK(defaults.seed == 7);
  CHECK(defaults.pictures);
  CHECK(defaults.file == "out.csv");
  CHECK(defaults.axis == Vec3(0, 0, 1));
  CHECK(defaults.sizes.empty());
  CHECK_FALSE(defaults.limit.has_value());
  CHECK_FALSE(defaults.label.has_value());
  // The bound schema is an ordinary schema: it still refuses what it declares invalid.
  Diagnostics diags;
  validate_table(toml::parse("count = 0\n"), schema().specs(), "observers.x", diags, nullptr);
  CHECK_FALSE(diags.empty());
}

TEST_CASE("settings schema: a field bound to a spec it cannot hold is refused at registration", "[params]") {
  struct S {
    Real r = 0;
    std::optional<Real> o;
  };
  CHECK_THROWS_AS(SettingsSchema<S>().field(&S::r, ParamSpec::integer("r", "wrong type").def(1)), std::logic_error);
  CHECK_THROWS_WITH(SettingsSchema<S>().field(&S::r, ParamSpec::real("r", "", "optional").opt()),
                    Catch::Contains("std::optional"));
  CHECK_THROWS_WITH(SettingsSchema<S>().field(&S::o, ParamSpec::real("o", "", "has a default").def(1.0)),
                    Catch::Contains("has a default"));
  CHECK_THROWS_WITH(SettingsSchema<S>().field(&S::o, ParamSpec::real("o", "", "required")),
                    Catch::Contains("not optional"));
  CHECK_THROWS_WITH(SettingsSchema<S>()
                        .field(&S::r, ParamSpec::real("r", "", "once").def(1.0))
                        .field(&S::r, ParamSpec::real("r", "", "twice").def(2.0)),
                    Catch::Contains("bound twice"));
  CHECK_NOTHROW(SettingsSchema<S>()
                    .field(&S::r, ParamSpec::real("r", "", "fine").def(1.0))
                    .field(&S::o, ParamSpec::real("o", "", "fine").opt()));
}
