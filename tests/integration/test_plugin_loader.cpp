// The loader refuses what it must (wrong ABI stamp, no entry point, duplicate names, a plugin registering nothing)
// with an error naming the file, and keeps libraries alive as long as objects made from them live.
#include <catch2/catch.hpp>

#include "granum/registry/plugin_loader.hpp"
#include "granum/scenario/runtime.hpp"

using namespace granum;
namespace fs = std::filesystem;

static fs::path test_plugin(const std::string& name) {
  return fs::path(GRANUM_TEST_PLUGIN_DIR) / (name == "granum_test_good.so" ? "good" : "bad") / name;
}

TEST_CASE("a valid plugin registers its factories with their schema and origin", "[loader]") {
  Registry reg;
  PluginLoader loader(reg);
  loader.load(test_plugin("granum_test_good.so"));
  const auto* e = reg.find(Kind::observer, "test_counter");
  REQUIRE(e != nullptr);
  CHECK(e->origin.find("granum_test_good.so") != std::string::npos);
  REQUIRE(e->params.size() == 1);
  CHECK(e->params[0].name == "every");
  // Loading the same file twice through one loader is a no-op, not a duplicate.
  CHECK_NOTHROW(loader.load(test_plugin("granum_test_good.so")));
  CHECK(reg.size() == 1);
}

TEST_CASE("a plugin with a mismatched ABI stamp is refused before it registers", "[loader]") {
  Registry reg;
  PluginLoader loader(reg);
  REQUIRE_THROWS_AS(loader.load(test_plugin("granum_test_bad_abi.so")), PluginError);
  REQUIRE_THROWS_WITH(loader.load(test_plugin("granum_test_bad_abi.so")),
                      Catch::Contains("granum_test_bad_abi.so") && Catch::Contains("another Granum ABI") &&
                          Catch::Contains("abi: plugin has 'abi=999'"));
  CHECK(reg.size() == 0);
}

TEST_CASE("a library without the entry point is refused as not a Granum plugin", "[loader]") {
  Registry reg;
  PluginLoader loader(reg);
  REQUIRE_THROWS_WITH(loader.load(test_plugin("granum_test_no_entry.so")),
                      Catch::Contains("granum_test_no_entry.so") && Catch::Contains("not a Granum plugin"));
}

TEST_CASE("a missing file and a plugin that registers nothing are refused", "[loader]") {
  Registry reg;
  PluginLoader loader(reg);
  REQUIRE_THROWS_WITH(loader.load(test_plugin("granum_test_does_not_exist.so")), Catch::Contains("not found"));
  REQUIRE_THROWS_WITH(loader.load(test_plugin("granum_test_empty.so")), Catch::Contains("registered nothing"));
}

TEST_CASE("a duplicate (kind, name) is refused naming both libraries", "[loader]") {
  Registry reg;
  PluginLoader loader(reg);
  loader.load(test_plugin("granum_test_good.so"));
  REQUIRE_THROWS_WITH(loader.load(test_plugin("granum_test_duplicate.so")),
                      Catch::Contains("duplicate observer 'test_counter'") &&
                          Catch::Contains("granum_test_good.so") && Catch::Contains("granum_test_duplicate.so"));
}

TEST_CASE("objects keep their library: destroy the runtime first, then the object", "[loader][lifetime]") {
  Owned<Observer> obs;
  {
    Runtime rt({fs::path(GRANUM_TEST_PLUGIN_DIR) / "good"});
    REQUIRE(rt.loader().ensure(Kind::observer, "test_counter"));
    ParamTable p;
    p.set("every", 3LL, {});
    obs = rt.registry().make<Observer>(Kind::observer, "test_counter", p, BuildContext{});
    REQUIRE(obs);
    CHECK(obs.get_deleter().library != nullptr);
  }  // registry and loader gone; the object still holds its library
  CHECK(obs->every(1e-5) == 3);
  SimView v;
  obs->on_step(v);
  CHECK(obs->results().at("calls") == 1.0);
  obs.reset();  // the destructor runs inside the library, which is still mapped
}

TEST_CASE("lazy loading scans the search path, skipping broken libraries and reporting them", "[loader]") {
  Registry reg;
  PluginLoader loader(reg);
  loader.add_search_dir(fs::path(GRANUM_TEST_PLUGIN_DIR) / "bad");
  loader.add_search_dir(fs::path(GRANUM_TEST_PLUGIN_DIR) / "good");
  // test_counter lives in granum_test_good.so, not in granum_observer_test_counter.so: found by scanning. The
  // broken libraries met on the way do not stop the search; they are kept for the error report.
  CHECK_FALSE(loader.ensure(Kind::observer, "no_such_observer"));
  CHECK(loader.scan_errors().size() >= 3);  // bad_abi, no_entry, empty
  Registry reg2;
  PluginLoader loader2(reg2);
  loader2.add_search_dir(fs::path(GRANUM_TEST_PLUGIN_DIR) / "good");
  CHECK(loader2.ensure(Kind::observer, "test_counter"));
  CHECK(loader2.libraries().size() == 1);
}
