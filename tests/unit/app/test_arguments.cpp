// The one argv parser of the `granum` executable (framework/app/arguments.hpp): every form of option it reads,
// and every refusal naming the option.
#include <catch2/catch.hpp>

#include "arguments.hpp"

using granum::cli::ArgumentError;
using granum::cli::Arguments;
using granum::cli::OptionSpec;

namespace {
OptionSpec spec() {
  OptionSpec s;
  s.valued = {"output", "alpha", "jobs"};
  s.repeatable = {"set"};
  s.flags = {"force"};
  s.short_names = {{"-o", "output"}};
  s.max_positionals = 1;
  return s;
}
Arguments parse(const std::vector<std::string>& items) { return Arguments::parse(items, spec(), "demo"); }
std::string refusal(const std::vector<std::string>& items) {
  try {
    parse(items);
  } catch (const ArgumentError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("arguments: values, flags, repeatable keys, positionals, short names", "[app][arguments]") {
  const Arguments a = parse({"in.csv", "--output", "dir", "--alpha=0.1", "--set", "a=1", "--set=b=2", "--force", "--jobs", "-3"});
  CHECK(a.positionals() == std::vector<std::string>{"in.csv"});
  CHECK(a.value("output") == "dir");
  CHECK(*a.number("alpha") == Approx(0.1));
  CHECK(a.values("set") == std::vector<std::string>{"a=1", "b=2"});
  CHECK(a.has("force"));
  CHECK(*a.integer("jobs") == -3);  // a value that looks like a negative number is a value
  CHECK_FALSE(a.has("missing"));
  CHECK(a.value("missing").empty());
  CHECK(a.values("missing").empty());
  CHECK_FALSE(a.number("missing"));
  CHECK(parse({"-o", "x"}).value("output") == "x");
  CHECK(parse({"--output="}).has("output"));  // an empty value is a value
}

TEST_CASE("arguments: bad input is refused with the option named", "[app][arguments]") {
  CHECK(refusal({"--bogus", "1"}) == "unknown option '--bogus' for 'demo'");
  CHECK(refusal({"-x"}) == "unknown option '-x' for 'demo'");
  CHECK(refusal({"--output"}) == "option '--output' needs a value");
  CHECK(refusal({"--output", "a", "--output", "b"}) == "option '--output' given twice");
  CHECK(refusal({"--force=yes"}) == "option '--force' takes no value");
  CHECK(refusal({"a.csv", "b.csv"}) == "unexpected argument 'b.csv'");
  CHECK_THROWS_WITH(parse({"--alpha", "0.1x"}).number("alpha"), "--alpha: '0.1x' is not a number");
  CHECK_THROWS_WITH(parse({"--alpha", "inf"}).number("alpha"), "--alpha: 'inf' is not a number");
  CHECK_THROWS_WITH(parse({"--jobs", "2.5"}).integer("jobs"), "--jobs: '2.5' is not a whole number");
  CHECK_THROWS_WITH(parse({}).need("output"), "'demo' needs --output");
  CHECK_THROWS_WITH(parse({"--output="}).need("output"), "'demo' needs --output");
}

TEST_CASE("arguments: lists and NAME=VALUE items", "[app][arguments]") {
  CHECK(granum::cli::split_list(" a, b ,c") == std::vector<std::string>{"a", "b", "c"});
  CHECK(granum::cli::split_list("a,,b") == std::vector<std::string>{"a", "", "b"});
  CHECK(granum::cli::split_list("a,,b", ',', true) == std::vector<std::string>{"a", "b"});
  const auto kv = granum::cli::key_values("A=0.1, B=2", "point");
  CHECK(kv.at("A") == "0.1");
  CHECK(kv.at("B") == "2");
  CHECK_THROWS_WITH(granum::cli::key_values("A0.1", "point"), "--point: 'A0.1' is not NAME=VALUE");
}
