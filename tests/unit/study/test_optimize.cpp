// Desirability and the solution set (target iso-line) on the paper's models (Tables 7, 8, 11).
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "granum/io/csv_table.hpp"
#include "granum/study/desirability.hpp"
#include "granum/study/iso_line.hpp"
#include "granum/study/response_surface.hpp"
#include "paper_data_dir.hpp"

using namespace granum::study;
using granum::io::CsvTable;

namespace {
using granum::test::kPaper;

ResponseModel paper_model(const std::string& file, const std::string& f1, const std::string& f2, bool printed_average) {
  const CsvTable t = CsvTable::read(kPaper + file);
  Eigen::MatrixXd x(t.rows(), 2);
  Eigen::VectorXd y(t.rows());
  for (std::size_t r = 0; r < t.rows(); ++r) {
    x(r, 0) = t.number(r, f1);
    x(r, 1) = t.number(r, f2);
    y(r) = printed_average ? t.number(r, "average_deg")
                           : (t.number(r, "rep1_deg") + t.number(r, "rep2_deg") + t.number(r, "rep3_deg") +
                              t.number(r, "rep4_deg")) / 4.0;
  }
  return fit_response_surface(x, y, {f1, f2}, "quadratic").model;
}

const Box kBox{Eigen::Vector2d(0, 0), Eigen::Vector2d(0.6, 0.6)};

IsoLine iso(const ResponseModel& m, double target) {
  return trace_iso_line([&](const Eigen::Vector2d& p) { return m.predict(Eigen::VectorXd(p)); }, kBox, target);
}
}  // namespace

TEST_CASE("Derringer-Suich desirability functions", "[desirability]") {
  Goal t{GoalKind::Target, 10, 20, 14};
  CHECK(desirability(t, 14) == 1.0);
  CHECK(desirability(t, 12) == Approx(0.5));
  CHECK(desirability(t, 17) == Approx(0.5));
  CHECK(desirability(t, 9) == 0.0);
  t.weight_lower = 2;
  CHECK(desirability(t, 12) == Approx(0.25));
  Goal mx{GoalKind::Maximize, 0, 10};
  CHECK(desirability(mx, 5) == Approx(0.5));
  CHECK(desirability(mx, 11) == 1.0);
  Goal mn{GoalKind::Minimize, 0, 10};
  CHECK(desirability(mn, 2.5) == Approx(0.75));
  Goal rg{GoalKind::InRange, 1, 2};
  CHECK(desirability(rg, 1.5) == 1.0);
  CHECK(desirability(rg, 2.5) == 0.0);
  // Overall D is the importance-weighted geometric mean.
  std::vector<ResponseGoal> goals{
      {"a", [](const Eigen::VectorXd& x) { return x(0); }, Goal{GoalKind::Maximize, 0, 1, 0, 1, 1, 1}},
      {"b", [](const Eigen::VectorXd& x) { return x(0); }, Goal{GoalKind::Minimize, 0, 1, 0, 1, 1, 3}}};
  const auto s = evaluate_desirability(goals, Eigen::VectorXd::Constant(1, 0.5));
  CHECK(s.desirability == Approx(0.5));
  // max of x^1 (1-x)^3 at x = 1/4
  const auto best = maximize_desirability(goals, Box{Eigen::VectorXd::Zero(1), Eigen::VectorXd::Ones(1)});
  CHECK(best.front().x(0) == Approx(0.25).margin(1e-6));
}

TEST_CASE("36.17 on the Table 7 model: the solution set is a long iso-line through (0.15, 0.36)", "[paper][optimize]") {
  const ResponseModel m = paper_model("table7_ccd_particle_particle.csv", "A", "B", false);
  const IsoLine line = iso(m, 36.17);
  REQUIRE_FALSE(line.empty());
  for (const auto& p : line.points) CHECK(m.predict(Eigen::VectorXd(p)) == Approx(36.17).margin(1e-6));
  Eigen::Vector2d q;
  double d = 0;
  REQUIRE(nearest_on_iso_line(line, Eigen::Vector2d(0.15, 0.36), q, d));
  CHECK(d < 0.01);
  // Some returned (evenly spaced) solution point is also within 0.01 of the paper's optimum... or the nearest
  // line point is: the spacing is diag/60 = 0.014, so check the line, and the spacing of the points.
  for (std::size_t i = 1; i < line.points.size(); ++i) CHECK((line.points[i] - line.points[i - 1]).norm() < 0.016);
  // README: along the iso-line A spans 0.150-0.332 and B the whole range 0-0.60.
  CHECK(line.range_min(0) == Approx(0.150).margin(0.0015));
  CHECK(line.range_max(0) == Approx(0.332).margin(0.0015));
  CHECK(line.range_min(1) == Approx(0.0).margin(1e-9));
  CHECK(line.range_max(1) == Approx(0.6).margin(1e-9));
  // With a target goal the desirability is 1 on the whole iso-line: the printed optimum is one point of many.
  std::vector<ResponseGoal> g{{"AOR", [&](const Eigen::VectorXd& x) { return m.predict(x); },
                               Goal{GoalKind::Target, 12.88, 66.83, 36.17}}};
  const auto sols = maximize_desirability(g, kBox);
  CHECK(sols.front().desirability == Approx(1.0).margin(1e-9));
  int on_line = 0;
  for (const auto& s : sols) on_line += s.desirability > 1 - 1e-9;
  CHECK(on_line > 3);  // many distinct optima, all with D = 1
}

TEST_CASE("Table 11 targets on the Table 8 model", "[paper][optimize][table11]") {
  const ResponseModel m = paper_model("table8_ccd_particle_material.csv", "D", "E", true);
  const CsvTable t = CsvTable::read(kPaper + "table11_calibrated_printed.csv");
  auto f = [&](const Eigen::VectorXd& x) { return m.predict(x); };
  const Extremes ext = function_extremes(f, kBox);
  CHECK(ext.max == Approx(55.99).margin(0.005));  // README
  for (std::size_t r = 0; r < t.rows(); ++r) {
    const std::string mat = t.string(r, "material");
    const double target = t.number(r, "target_aor_deg_45");
    const Eigen::Vector2d printed(t.number(r, "D_static_friction"), t.number(r, "E_rolling_friction"));
    INFO(mat << " target " << target);
    const IsoLine line = iso(m, target);
    if (mat == "Soil") {
      // Unreachable: the target exceeds the model's maximum over the box; the printed (0.51, 0.38) gives 51.55.
      CHECK(target > ext.max);
      CHECK(line.empty());
      CHECK(m.predict(Eigen::VectorXd(printed)) == Approx(51.55).margin(0.005));
      continue;
    }
    REQUIRE_FALSE(line.empty());
    Eigen::Vector2d q;
    double d = 0;
    REQUIRE(nearest_on_iso_line(line, printed, q, d));
    // E spans the whole range for every reachable target: one AOR does not identify rolling friction.
    CHECK(line.range_min(1) == Approx(0.0).margin(1e-9));
    CHECK(line.range_max(1) == Approx(0.6).margin(1e-9));
    if (mat == "Steel") {
      // Documented: (0.40, 0.33) predicts 45.85, not 46.30; the nearest iso-line point is (0.408, 0.331),
      // 0.008 away (within 0.01 in distance, but the printed value misses the target by 0.45 deg).
      CHECK(m.predict(Eigen::VectorXd(printed)) == Approx(45.85).margin(0.005));
      CHECK(q(0) == Approx(0.408).margin(0.001));
      CHECK(q(1) == Approx(0.331).margin(0.001));
      CHECK(d == Approx(0.0082).margin(0.0005));
    } else {
      CHECK(d < 0.01);  // PLA and acrylic lie on their iso-lines (to the printed 2 decimals)
    }
  }
}

TEST_CASE("iso-surface points for three factors", "[optimize]") {
  auto f = [](const Eigen::VectorXd& x) { return x.squaredNorm(); };
  auto g = [](const Eigen::VectorXd& x) { Eigen::VectorXd v = 2 * x; return v; };
  const Box b{Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)};
  const auto pts = iso_surface_points(f, g, b, 0.5);
  CHECK(pts.size() > 20);
  for (const auto& p : pts) CHECK(p.squaredNorm() == Approx(0.5).margin(1e-8));
}
