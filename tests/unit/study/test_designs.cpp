// Designs of experiments against published design matrices (Montgomery, Design and Analysis of Experiments,
// and the paper's Table 7).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>

#include "granum/io/csv_table.hpp"
#include "granum/study/design.hpp"

using namespace granum::study;

TEST_CASE("2-factor CCD with alpha = 2 and 5 centre points is the paper's Table 7 plan", "[design][ccd]") {
  CcdOptions o;
  o.alpha_kind = AlphaKind::Custom;
  o.alpha = 2.0;
  o.center_points = 5;
  const Design d = central_composite(2, o);
  REQUIRE(d.runs() == 13);
  const Eigen::MatrixXd actual = coded_to_actual(d.coded, {0.15, 0.15}, {0.45, 0.45});
  const auto t = granum::io::CsvTable::read(std::string(GRANUM_SHARE_DIR) + "/data/paper/table7_ccd_particle_particle.csv");
  REQUIRE(t.rows() == 13);
  for (std::size_t r = 0; r < 13; ++r) {
    INFO("std order " << r + 1);
    CHECK(d.std_order[r] == static_cast<int>(t.number(r, "std_order")));
    CHECK(actual(r, 0) == Approx(t.number(r, "A")).margin(1e-12));
    CHECK(actual(r, 1) == Approx(t.number(r, "B")).margin(1e-12));
  }
  CHECK(d.type[0] == PointType::Factorial);
  CHECK(d.type[4] == PointType::Axial);
  CHECK(d.type[12] == PointType::Center);
}

TEST_CASE("rotatable and face-centred CCD", "[design][ccd]") {
  CHECK(ccd_alpha(2, {}) == Approx(std::sqrt(2.0)));
  CHECK(ccd_alpha(3, {}) == Approx(1.68179).epsilon(1e-5));   // Montgomery Table 11.x: 1.682 for k = 3
  CHECK(ccd_alpha(4, {}) == Approx(2.0));
  const Design d3 = central_composite(3, {AlphaKind::Rotatable, 0, 6, {}});
  CHECK(d3.runs() == 8 + 6 + 6);  // Montgomery's 20-run CCD for k = 3
  CHECK(d3.coded(8, 0) == Approx(-1.68179).epsilon(1e-5));
  CHECK(d3.coded(13, 2) == Approx(1.68179).epsilon(1e-5));
  const Design fc = central_composite(2, {AlphaKind::FaceCentred, 0, 1, {}});
  CHECK(fc.coded.cwiseAbs().maxCoeff() == 1.0);
  // Rotatable design: the factorial part is orthogonal and balanced.
  CHECK((d3.coded.topRows(8).transpose() * d3.coded.topRows(8)).isApprox(8 * Eigen::MatrixXd::Identity(3, 3)));
}

TEST_CASE("2^3 full factorial in Yates standard order", "[design][factorial]") {
  const Design d = full_factorial_2level(3);
  Eigen::MatrixXd expect(8, 3);
  // (1), a, b, ab, c, ac, bc, abc
  expect << -1, -1, -1, 1, -1, -1, -1, 1, -1, 1, 1, -1, -1, -1, 1, 1, -1, 1, -1, 1, 1, 1, 1, 1;
  CHECK(d.coded == expect);
  CHECK(d.factors == std::vector<std::string>{"A", "B", "C"});
}

TEST_CASE("general full factorial 3 x 2", "[design][factorial]") {
  const Design d = full_factorial({3, 2});
  REQUIRE(d.runs() == 6);
  CHECK(d.coded(0, 0) == -1);
  CHECK(d.coded(1, 0) == 0);
  CHECK(d.coded(2, 0) == 1);
  CHECK(d.coded(3, 1) == 1);
  CHECK_THROWS(full_factorial({3, 1}));
}

TEST_CASE("2^(4-1) fractional factorial with D = ABC (resolution IV)", "[design][fractional]") {
  const Design d = fractional_factorial(4, {"D=ABC"});
  REQUIRE(d.runs() == 8);
  // Montgomery Table 8.3: D = ABC in every run; (1), ad, bd, ab, cd, ac, bc, abcd.
  const std::vector<std::string> labels{"(1)", "ad", "bd", "ab", "cd", "ac", "bc", "abcd"};
  for (int r = 0; r < 8; ++r) {
    CHECK(d.coded(r, 3) == d.coded(r, 0) * d.coded(r, 1) * d.coded(r, 2));
    std::string l;
    for (int j = 0; j < 4; ++j)
      if (d.coded(r, j) > 0) l += static_cast<char>('a' + j);
    CHECK((l.empty() ? "(1)" : l) == labels[r]);
  }
  // Defining relation I = ABCD: AB is aliased with CD.
  CHECK(d.coded.col(0).cwiseProduct(d.coded.col(1)) == d.coded.col(2).cwiseProduct(d.coded.col(3)));
  const Design e = fractional_factorial(5, {"D=AB", "E=-AC"});
  CHECK(e.coded.col(4) == -e.coded.col(0).cwiseProduct(e.coded.col(2)));
  CHECK_THROWS_AS(fractional_factorial(4, {"E=ABC"}), std::invalid_argument);
  CHECK_THROWS_AS(fractional_factorial(4, {"D=AX"}), std::invalid_argument);
}

TEST_CASE("Box-Behnken k = 3: 12 edge points + centres", "[design][bbd]") {
  const Design d = box_behnken(3, 3);
  REQUIRE(d.runs() == 15);
  Eigen::MatrixXd edge(12, 3);
  // Montgomery Table 11.x (Box-Behnken, 3 factors)
  edge << -1, -1, 0, 1, -1, 0, -1, 1, 0, 1, 1, 0, -1, 0, -1, 1, 0, -1, -1, 0, 1, 1, 0, 1, 0, -1, -1, 0, 1, -1, 0, -1,
      1, 0, 1, 1;
  CHECK(d.coded.topRows(12) == edge);
  CHECK(d.coded.bottomRows(3).isZero());
  CHECK(box_behnken(4, 3).runs() == 27);
  CHECK_THROWS(box_behnken(6));
}

TEST_CASE("Latin hypercube: one point per stratum, deterministic per seed", "[design][lhs]") {
  const Design a = latin_hypercube(10, 3, 42), b = latin_hypercube(10, 3, 42), c = latin_hypercube(10, 3, 43);
  CHECK(a.coded == b.coded);
  CHECK(a.coded != c.coded);
  for (int j = 0; j < 3; ++j) {
    std::set<int> strata;
    for (int r = 0; r < 10; ++r) {
      CHECK(a.coded(r, j) >= -1.0);
      CHECK(a.coded(r, j) < 1.0);
      strata.insert(static_cast<int>(std::floor((a.coded(r, j) + 1.0) / 2.0 * 10)));
    }
    CHECK(strata.size() == 10);
  }
}

TEST_CASE("randomised run order is a seeded permutation", "[design]") {
  Design d = central_composite(2, {});
  randomize_run_order(d, 7);
  std::vector<int> sorted = d.run_order;
  std::sort(sorted.begin(), sorted.end());
  CHECK(sorted == d.std_order);
  Design e = central_composite(2, {});
  randomize_run_order(e, 7);
  CHECK(e.run_order == d.run_order);
  const Eigen::MatrixXd ro = in_run_order(d);
  for (std::size_t r = 0; r < d.runs(); ++r) CHECK(ro.row(d.run_order[r] - 1) == d.coded.row(static_cast<long>(r)));
}
