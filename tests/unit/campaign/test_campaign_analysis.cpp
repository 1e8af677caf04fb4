// The analysis of a finished campaign, on a campaign result made of a known response surface plus seeded noise:
// the fit it writes predicts the generating surface away from the design points, the optimum it writes meets the
// target, and failed points refuse the fit unless they are dropped.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>

#include "../../temp_dir.hpp"
#include "granum/campaign/campaign_analysis.hpp"
#include "granum/io/json_file.hpp"

using namespace granum::campaign;

namespace test_campaign_analysis_cases {

double surface(double a, double b) { return 12 + 95 * a + 45 * b + 60 * a * b - 75 * a * a - 70 * b * b; }

StudySpec two_factor_study() {
  StudySpec s;
  s.factors = {{"A", "interactions.\"g-g\".static_friction", 0.15, 0.45},
               {"B", "interactions.\"g-g\".rolling_friction", 0.15, 0.45}};
  s.responses = {{"aor", "aor.aor_mean_deg"}};
  s.goals = {Goal{"aor", "target", 36.17, 0, 0, 3}};
  s.model = "quadratic";
  return s;
}

// A 3 x 3 grid over the coded box with the centre five times: 13 runs, as the paper's CCD has.
CampaignResult grid_result(double noise_sd, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_sd);
  CampaignResult r;
  int point = 0;
  for (double a : {0.15, 0.30, 0.45})
    for (double b : {0.15, 0.30, 0.45}) {
      const int copies = (a == 0.30 && b == 0.30) ? 5 : 1;
      for (int c = 0; c < copies; ++c) {
        PointResult p;
        p.point = ++point;
        p.factors = {a, b};
        p.responses = {surface(a, b) + noise(rng)};
        p.status = "done";
        r.points.push_back(p);
      }
    }
  r.done = static_cast<int>(r.points.size());
  return r;
}

double predict_actual(const nlohmann::json& fit, double a, double b) {
  const auto& c = fit.at("coefficients_actual");
  return c.at("Intercept").get<double>() + c.at("A").get<double>() * a + c.at("B").get<double>() * b +
         c.at("AB").get<double>() * a * b + c.at("A2").get<double>() * a * a + c.at("B2").get<double>() * b * b;
}

}  // namespace test_campaign_analysis_cases

using namespace test_campaign_analysis_cases;

TEST_CASE("campaign analysis fits each response and meets its target", "[campaign]") {
  granum::test::TempDir dir("campaign_analysis");
  std::ostringstream out, err;
  const CampaignAnalysis a = analyse_campaign(two_factor_study(), grid_result(0.05, 7), dir.path(), false, out, err);
  REQUIRE(a.ok());
  REQUIRE(a.fits.size() == 1);
  REQUIRE(a.optima.size() == 1);
  const nlohmann::json fit = granum::io::read_json(a.fits.front());
  CHECK(fit.at("n").get<int>() == 13);
  // Away from the design points the fitted surface is the generating one within a few noise sd.
  for (const auto& [x, y] : {std::pair{0.2, 0.4}, std::pair{0.4, 0.2}, std::pair{0.25, 0.35}})
    CHECK(std::abs(predict_actual(fit, x, y) - surface(x, y)) < 0.15);
  const nlohmann::json opt = granum::io::read_json(a.optima.front());
  CHECK(opt.at("reachable").get<bool>());
  CHECK(std::abs(opt.at("best").at("predicted").get<double>() - 36.17) < 0.01);
  CHECK(out.str().find("response aor: R2 = ") != std::string::npos);
}

TEST_CASE("campaign analysis refuses an incomplete design unless failed points are dropped", "[campaign]") {
  CampaignResult r = grid_result(0.05, 8);
  r.points[2].status = "failed";
  r.points[2].error = "exit 3";
  r.points[2].responses = {std::nan("")};
  {
    granum::test::TempDir dir("campaign_analysis");
    std::ostringstream out, err;
    const CampaignAnalysis a = analyse_campaign(two_factor_study(), r, dir.path(), false, out, err);
    CHECK(a.refused);
    CHECK_FALSE(a.ok());
    CHECK(a.fits.empty());
    CHECK_FALSE(std::filesystem::exists(dir.path() / "fit_aor.json"));
    CHECK(err.str().find("p003_r1 (exit 3)") != std::string::npos);
  }
  granum::test::TempDir dir("campaign_analysis");
  std::ostringstream out, err;
  const CampaignAnalysis a = analyse_campaign(two_factor_study(), r, dir.path(), true, out, err);
  REQUIRE(a.ok());
  CHECK(granum::io::read_json(a.fits.front()).at("n").get<int>() == 12);
  CHECK(err.str().find("fitting without 1 failed point") != std::string::npos);
}
