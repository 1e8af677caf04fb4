// The analysis of a finished campaign: one response surface per response over the done points, then the optimum
// of each target goal from that fit (the same optimiser as `granum study optimize`).
#include "granum/campaign/campaign_analysis.hpp"

#include <fmt/format.h>

#include <ostream>

#include "granum/io/json_file.hpp"
#include "granum/study/fit_json.hpp"
#include "granum/study/model_terms.hpp"
#include "granum/study/optimize_workflow.hpp"
#include "granum/study/response_surface.hpp"

namespace granum::campaign {

namespace fs = std::filesystem;

namespace {

// The optimum of each target goal on the response of `fit` (its JSON, as written to `fit_json`): the optimiser's
// report on `out`, optimum_NAME.json.
void optimise_targets(const StudySpec& spec, const std::string& response, const nlohmann::json& fit,
                      const fs::path& fit_json, const fs::path& output, std::ostream& out, std::ostream& err,
                      CampaignAnalysis& a) {
  for (const auto& g : spec.goals) {
    if (g.response != response || g.goal != "target") continue;
    study::OptimizeRequest rq;
    rq.fits = {study::fit_file_from_json(fit, fit_json.string())};
    rq.goals = {study::OptimizeGoal{study::GoalKind::Target, g.target, std::nullopt, std::nullopt}};
    rq.json = (output / ("optimum_" + g.response + ".json")).string();
    try {
      study::run_optimize(rq, out, err);
      a.optima.push_back(rq.json);
    } catch (const std::exception& e) {
      a.errors.push_back(fmt::format("cannot optimise response {}: {}", g.response, e.what()));
    }
  }
}

}  // namespace

CampaignAnalysis analyse_campaign(const StudySpec& spec, const CampaignResult& result, const fs::path& output,
                                  bool drop_failed, std::ostream& out, std::ostream& err) {
  CampaignAnalysis a;
  std::vector<const PointResult*> rows;
  for (const auto& p : result.points) {
    if (p.status == "done") rows.push_back(&p);
    else a.failed_points.push_back(fmt::format("p{:03d}_r{} ({})", p.point, p.replicate, p.error));
  }
  if (!a.failed_points.empty() && !drop_failed) {
    a.refused = true;
    err << fmt::format("error: {} point(s) failed; refusing to fit on an incomplete design (re-run with --resume, or "
                       "analyse without them with --drop-failed):\n", a.failed_points.size());
    for (const auto& f : a.failed_points) err << "  " << f << "\n";
    return a;
  }
  if (!a.failed_points.empty()) {
    err << fmt::format("warning: fitting without {} failed point(s):\n", a.failed_points.size());
    for (const auto& f : a.failed_points) err << "  " << f << "\n";
  }
  std::vector<std::string> names;
  std::vector<study::FactorCoding> coding;
  for (const auto& f : spec.factors) {
    names.push_back(f.name);
    coding.push_back({f.name, f.low, f.high});
  }
  const long n = static_cast<long>(rows.size()), k = static_cast<long>(spec.factors.size());
  Eigen::MatrixXd x(n, k);
  for (long i = 0; i < n; ++i)
    for (long j = 0; j < k; ++j) x(i, j) = rows[static_cast<std::size_t>(i)]->factors[static_cast<std::size_t>(j)];
  const auto terms = study::parse_model(spec.model, names);  // a bad model is bad input, not a failed fit
  for (std::size_t r = 0; r < spec.responses.size(); ++r) {
    const std::string& name = spec.responses[r].name;
    Eigen::VectorXd y(n);
    for (long i = 0; i < n; ++i) y(i) = rows[static_cast<std::size_t>(i)]->responses[r];
    try {
      auto fit = study::fit_response_surface(x, y, names, coding, terms);
      fit.model.response = name;
      const fs::path fj = output / ("fit_" + name + ".json");
      const nlohmann::json fit_json = study::fit_to_json(fit);
      io::write_json(fj, fit_json);
      a.fits.push_back(fj);
      out << fmt::format("response {}: R2 = {:.4f}, adj R2 = {:.4f}, pred R2 = {:.4f}; fit written to {}\n", name,
                         fit.r2, fit.adj_r2, fit.pred_r2, fj.string());
      optimise_targets(spec, name, fit_json, fj, output, out, err, a);
    } catch (const std::exception& e) {
      a.errors.push_back(fmt::format("cannot fit response {}: {}", name, e.what()));
    }
  }
  for (const auto& e : a.errors) err << "error: " << e << "\n";
  return a;
}

}  // namespace granum::campaign
