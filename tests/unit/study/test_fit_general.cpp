// Model terms, coding and rank-deficient fits.
#include <catch2/catch.hpp>

#include "granum/study/design.hpp"
#include "granum/study/response_surface.hpp"

using namespace granum::study;

namespace {
std::vector<std::string> names(const std::vector<Term>& t, const std::vector<std::string>& f) {
  std::vector<std::string> n;
  for (const auto& x : t) n.push_back(term_name(x, f));
  return n;
}
}  // namespace

TEST_CASE("model keywords and explicit term lists", "[terms]") {
  const std::vector<std::string> ab{"A", "B"}, de{"D", "E"}, abc{"A", "B", "C"};
  CHECK(names(parse_model("linear", ab), ab) == std::vector<std::string>{"Intercept", "A", "B"});
  CHECK(names(parse_model("2fi", abc), abc) == std::vector<std::string>{"Intercept", "A", "B", "C", "AB", "AC", "BC"});
  CHECK(names(parse_model("quadratic", de), de) == std::vector<std::string>{"Intercept", "D", "E", "DE", "D2", "E2"});
  CHECK(names(parse_model("cubic", ab), ab) ==
        std::vector<std::string>{"Intercept", "A", "B", "AB", "A2", "B2", "A2B", "AB2", "A3", "B3"});
  const auto c3 = names(parse_model("cubic", abc), abc);
  CHECK(c3.size() == 20);
  CHECK(std::find(c3.begin(), c3.end(), "ABC") != c3.end());
  CHECK(names(parse_model("A B AB A2 B2 A3", ab), ab) ==
        std::vector<std::string>{"Intercept", "A", "B", "AB", "A2", "B2", "A3"});
  CHECK(names(parse_model("quadratic -AB -B2", ab), ab) == std::vector<std::string>{"Intercept", "A", "B", "A2"});
  CHECK(names(parse_model("A^2*B A2B2", ab), ab) == std::vector<std::string>{"Intercept", "A2B", "A2B2"});
  CHECK_THROWS_WITH(parse_model("A X", ab), Catch::Contains("'X' is not a factor"));
  CHECK_THROWS_AS(parse_model("", ab), std::invalid_argument);
  // Multi-character factor names.
  const std::vector<std::string> long_names{"mu_s", "mu_r"};
  CHECK(names(parse_model("quadratic", long_names), long_names) ==
        std::vector<std::string>{"Intercept", "mu_s", "mu_r", "mu_s*mu_r", "mu_s^2", "mu_r^2"});
  CHECK(term_name(parse_term("mu_s^2*mu_r", long_names), long_names) == "mu_s^2*mu_r");
  CHECK(is_hierarchical(parse_model("quadratic", ab)));
  CHECK_FALSE(is_hierarchical(parse_model("A2", ab)));
}

TEST_CASE("CCD coding detection", "[coding]") {
  const auto c = detect_coding("A", {0, 0.15, 0.3, 0.45, 0.6, 0.3, 0.3});
  CHECK(c.low == Approx(0.15));
  CHECK(c.high == Approx(0.45));
  CHECK(c.code(0.0) == Approx(-2.0));
  CHECK(c.decode(2.0) == Approx(0.6));
  const auto f = detect_coding("B", {10, 20, 30});
  CHECK(f.low == 10);
  CHECK(f.high == 30);
  CHECK_THROWS_AS(detect_coding("C", {1, 1, 1}), std::invalid_argument);
}

TEST_CASE("rank-deficient fits are reported, not crashed on", "[fit][rank]") {
  // Cubic model (10 terms) on the 9 distinct points of a 2-factor CCD: at least one term is aliased.
  Design d = central_composite(2, {AlphaKind::Custom, 2.0, 5, {}});
  Eigen::VectorXd y(d.runs());
  for (long i = 0; i < y.size(); ++i) y(i) = 3 + d.coded(i, 0) - 0.5 * d.coded(i, 1) * d.coded(i, 1) + 0.01 * (i % 3);
  std::vector<FactorCoding> coding{{"A", -1, 1}, {"B", -1, 1}};
  const auto fit = fit_response_surface(d.coded, y, {"A", "B"}, coding, parse_model("cubic", {"A", "B"}));
  // As in Design-Expert ("the cubic model is aliased"): A3 and B3 cannot be separated from A, B, A2B, AB2.
  CHECK(fit.rank == 8);
  CHECK(fit.aliased_terms == std::vector<std::string>{"A3", "B3"});
  CHECK(fit.warnings.size() >= 1);
  INFO("rank " << fit.rank << ", first aliased " << fit.aliased_terms.front());
  CHECK(fit.df_lack_of_fit == 9 - fit.rank);  // 9 distinct points
  CHECK(fit.anova_row("Pure Error") != nullptr);
  CHECK(std::isfinite(fit.r2));

  // Exact collinearity between two factors: the second linear term is aliased with the first.
  Eigen::MatrixXd x(6, 2);
  x << 0, 0, 1, 2, 2, 4, 3, 6, 4, 8, 5, 10;
  Eigen::VectorXd z(6);
  z << 1, 3, 5.2, 6.9, 9.1, 11;
  const auto f2 = fit_response_surface(x, z, {"A", "C"}, {{"A", 0, 5}, {"C", 0, 10}}, parse_model("linear", {"A", "C"}));
  REQUIRE(f2.aliased_terms == std::vector<std::string>{"C"});
  CHECK(f2.rank == 2);
  CHECK(f2.anova_row("C") == nullptr);
  CHECK(f2.r2 > 0.99);
  // More terms than observations.
  Eigen::MatrixXd x3(3, 1);
  x3 << 0, 1, 2;
  const auto f3 = fit_response_surface(x3, Eigen::Vector3d(1, 2, 5), {"A"}, {{"A", 0, 2}}, parse_model("cubic", {"A"}));
  CHECK(f3.rank == 3);
  CHECK(f3.df_residual == 0);
  CHECK(std::isnan(f3.std_dev));
}

TEST_CASE("bad fit input throws invalid_argument", "[fit]") {
  Eigen::MatrixXd x(3, 1);
  x << 0, 1, 2;
  CHECK_THROWS_AS(fit_response_surface(x, Eigen::Vector2d(1, 2), {"A"}, {{"A", 0, 2}}, parse_model("linear", {"A"})),
                  std::invalid_argument);
  CHECK_THROWS_AS(fit_response_surface(x, Eigen::Vector3d(1, 2, 3), {"A"}, {{"A", 1, 1}}, parse_model("linear", {"A"})),
                  std::invalid_argument);
}
