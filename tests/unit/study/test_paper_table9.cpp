// Eq. 15 and Table 9 of the paper from Table 7, and Table 10 from Table 8 (see share/data/paper/README.md).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "granum/io/csv_table.hpp"
#include "granum/study/response_surface.hpp"
#include "print_check.hpp"
#include "paper_data_dir.hpp"

using namespace granum::study;
using granum::io::CsvTable;

namespace {
using granum::test::kPaper;

// Fits the quadratic model to a CCD table; `average` selects the printed average_deg column instead of the
// unrounded mean of rep1..rep4.
ResponseSurfaceFit fit_table(const std::string& file, const std::string& f1, const std::string& f2, bool printed_average) {
  const CsvTable t = CsvTable::read(kPaper + file);
  Eigen::MatrixXd x(t.rows(), 2);
  Eigen::VectorXd y(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    x(r, 0) = t.number(r, f1);
    x(r, 1) = t.number(r, f2);
    if (printed_average) {
      y(r) = t.number(r, "average_deg");
    } else {
      y(r) = (t.number(r, "rep1_deg") + t.number(r, "rep2_deg") + t.number(r, "rep3_deg") + t.number(r, "rep4_deg")) / 4.0;
    }
  }
  return fit_response_surface(x, y, {f1, f2}, "quadratic");
}

// Compares every row of a printed ANOVA table with the fit.
void check_printed_anova(const ResponseSurfaceFit& fit, const std::string& file) {
  const CsvTable t = CsvTable::read(kPaper + file);
  REQUIRE(t.rows() == fit.anova.size());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string source = t.string(r, "source");
    INFO("source " << source);
    const AnovaRow* row = fit.anova_row(source);
    REQUIRE(row != nullptr);
    CHECK(matches_print(row->ss, t.string(r, "SS")));
    CHECK(matches_print(row->df, t.string(r, "df")));
    if (!t.string(r, "MS").empty()) CHECK(matches_print(row->ms, t.string(r, "MS")));
    if (!t.string(r, "F").empty()) CHECK(matches_print(row->f, t.string(r, "F")));
    if (!t.string(r, "p_value").empty()) CHECK(matches_print(row->p, t.string(r, "p_value")));
  }
}
}  // namespace

TEST_CASE("Eq. 15 and Table 9 reproduce from the unrounded replicate means of Table 7", "[paper][table9]") {
  const auto fit = fit_table("table7_ccd_particle_particle.csv", "A", "B", false);
  // Coding detected from the 5-level CCD: ±1 at 0.15 / 0.45.
  CHECK(fit.model.coding[0].low == Approx(0.15));
  CHECK(fit.model.coding[0].high == Approx(0.45));
  // README values (independent calculation), and Eq. 15 as printed to 2-3 digits.
  CHECK(fit.coefficient("Intercept") == Approx(47.5541).margin(5e-5));
  CHECK(fit.coefficient("A") == Approx(10.2010).margin(5e-5));
  CHECK(fit.coefficient("B") == Approx(3.2831).margin(5e-5));
  CHECK(fit.coefficient("AB") == Approx(1.3781).margin(5e-5));
  CHECK(fit.coefficient("A2") == Approx(-1.7247).margin(5e-5));
  CHECK(fit.coefficient("B2") == Approx(-1.5788).margin(5e-5));
  CHECK(matches_print(fit.coefficient("Intercept"), "47.55"));
  CHECK(matches_print(fit.coefficient("A"), "10.2"));
  CHECK(matches_print(fit.coefficient("B"), "3.28"));
  CHECK(matches_print(fit.coefficient("AB"), "1.38"));
  CHECK(matches_print(fit.coefficient("A2"), "-1.72"));
  CHECK(matches_print(fit.coefficient("B2"), "-1.58"));
  CHECK(fit.ss_model == Approx(1483.40).margin(0.005));
  CHECK(fit.anova_row("Lack of Fit")->f == Approx(63.25).margin(0.005));
  CHECK(fit.adeq_precision == Approx(66.77).margin(0.005));
  CHECK(fit.aliased_terms.empty());
  check_printed_anova(fit, "table9_anova_printed.csv");
}

namespace {
// Row `table` of fit_statistics_printed.csv.
std::size_t stats_row(const CsvTable& t, const std::string& table) {
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.string(r, "table") == table) return r;
  FAIL("no row for table " << table);
  return 0;
}
}  // namespace

TEST_CASE("fit statistics under Table 9 (CV printed 2.20 % is inconsistent: data give 2.02 %)", "[paper][table9]") {
  const auto fit = fit_table("table7_ccd_particle_particle.csv", "A", "B", false);
  const CsvTable s = CsvTable::read(kPaper + "fit_statistics_printed.csv");
  const std::size_t r = stats_row(s, "9");
  CHECK(matches_print(fit.r2, s.string(r, "R2")));
  CHECK(matches_print(fit.adj_r2, s.string(r, "adj_R2")));
  CHECK(matches_print(fit.pred_r2, s.string(r, "pred_R2")));
  CHECK(matches_print(fit.adeq_precision, s.string(r, "adeq_precision")));
  // Documented discrepancy (README): the data give CV = 2.02 %, the paper prints 2.20 % (swapped digits?).
  CHECK(fit.cv_percent == Approx(2.02).margin(0.005));
  CHECK_FALSE(matches_print(fit.cv_percent, s.string(r, "CV_percent")));
  CHECK(s.string(r, "CV_percent") == "2.20");
}

TEST_CASE("Table 9 needs the unrounded replicate means: the 2-decimal average gives lack-of-fit F 63.55",
          "[paper][table9]") {
  const auto fit = fit_table("table7_ccd_particle_particle.csv", "A", "B", true);
  CHECK(fit.anova_row("Lack of Fit")->f == Approx(63.55).margin(0.005));
  CHECK_FALSE(matches_print(fit.anova_row("Lack of Fit")->f, "63.25"));
}

TEST_CASE("Table 10 and its fit statistics reproduce from Table 8's printed averages", "[paper][table10]") {
  const auto fit = fit_table("table8_ccd_particle_material.csv", "D", "E", true);
  CHECK(fit.anova_row("Lack of Fit")->f == Approx(13.67).margin(0.005));
  CHECK(fit.pred_r2 == Approx(0.739).margin(0.0005));
  CHECK(fit.adeq_precision == Approx(24.65).margin(0.005));
  CHECK(fit.cv_percent == Approx(5.80).margin(0.005));
  check_printed_anova(fit, "table10_anova_printed.csv");
  const CsvTable s = CsvTable::read(kPaper + "fit_statistics_printed.csv");
  const std::size_t r = stats_row(s, "10");
  CHECK(matches_print(fit.r2, s.string(r, "R2")));
  CHECK(matches_print(fit.adj_r2, s.string(r, "adj_R2")));
  CHECK(matches_print(fit.pred_r2, s.string(r, "pred_R2")));
  CHECK(matches_print(fit.adeq_precision, s.string(r, "adeq_precision")));  // 24.648...: printed truncated 24.64
  CHECK(matches_print(fit.cv_percent, s.string(r, "CV_percent")));
}

TEST_CASE("equation in actual factors is the coded equation expanded", "[paper][equation]") {
  const auto fit = fit_table("table7_ccd_particle_particle.csv", "A", "B", false);
  const auto eq = fit.model.actual_equation();
  // Evaluate both forms at a few points: they must agree to rounding.
  for (double a : {0.0, 0.17, 0.45, 0.6})
    for (double b : {0.0, 0.3, 0.52}) {
      double v = 0;
      for (const auto& [t, c] : eq) v += c * std::pow(a, t.powers[0]) * std::pow(b, t.powers[1]);
      CHECK(v == Approx(fit.model.predict(Eigen::Vector2d(a, b))).epsilon(1e-12));
    }
  // docs/physics.md §1.6: A = 0.15, B = 0.36 gives 36.14 with Eq. 15.
  CHECK(fit.model.predict(Eigen::Vector2d(0.15, 0.36)) == Approx(36.14).margin(0.005));
}

TEST_CASE("residual diagnostics are consistent", "[fit][diagnostics]") {
  const auto fit = fit_table("table7_ccd_particle_particle.csv", "A", "B", false);
  const auto& d = fit.diagnostics;
  CHECK(d.leverage.sum() == Approx(6.0));  // trace(H) = p
  for (int i = 0; i < fit.n; ++i) {
    const double r = d.studentized_internal(i), h = d.leverage(i);
    CHECK(r == Approx(d.residual(i) / (fit.std_dev * std::sqrt(1 - h))));
    // R-student from the internal one: t = r sqrt((n-p-1)/(n-p-r^2))
    CHECK(d.studentized_external(i) == Approx(r * std::sqrt((13.0 - 6 - 1) / (13.0 - 6 - r * r))));
    CHECK(d.cooks_distance(i) == Approx(r * r * h / (6 * (1 - h))));
  }
  // PRESS from the deleted residuals.
  double press = 0;
  for (int i = 0; i < fit.n; ++i) press += std::pow(d.residual(i) / (1 - d.leverage(i)), 2);
  CHECK(fit.press == Approx(press));
}
