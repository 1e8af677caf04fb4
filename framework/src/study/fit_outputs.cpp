// The outputs of a fit request: the readable report, the JSON, the ANOVA CSV and the plots.
#include <cmath>
#include <filesystem>
#include <ostream>

#include <fmt/format.h>

#include "granum/study/fit_json.hpp"
#include "granum/study/fit_workflow.hpp"
#include "granum/study/plots.hpp"
#include "granum/study/report.hpp"
#include "study/workflow_files.hpp"

namespace granum::study {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string anova_csv(const ResponseSurfaceFit& fit) {
  std::string s = "source,ss,df,ms,f,p\n";
  auto c = [](double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : std::string(); };
  for (const auto& r : fit.anova) s += fmt::format("{},{},{},{},{},{}\n", r.source, c(r.ss), c(r.df), c(r.ms), c(r.f), c(r.p));
  return s;
}

void write_fit_plots(const fs::path& dir, const FitRequest& rq, const FitOutcome& o) {
  if (rq.factors.size() >= 2) {
    ContourOptions co;
    co.points = o.x;
    Box box{o.x.colwise().minCoeff().transpose(), o.x.colwise().maxCoeff().transpose()};
    granum::write_output_file(dir / "contour.svg", contour_svg(o.fit.model, box, co));
  }
  granum::write_output_file(dir / "predicted_vs_actual.svg", predicted_vs_actual_svg(o.fit));
  granum::write_output_file(dir / "effects.svg", effects_bar_svg(o.fit));
  granum::write_output_file(dir / "residuals_vs_run.svg", residuals_vs_run_svg(o.fit));
}

}  // namespace

void write_fit_report(const FitRequest& rq, const FitOutcome& o, std::ostream& out) {
  out << fmt::format("Response surface fit of {} ({} rows from {}, model: {})\n\n", o.fit.model.response, o.fit.n,
                     rq.data, rq.model);
  out << format_fit_report(o.fit);
  out << "\n" << format_fit_summary(o.summary) << "\n" << format_canonical(o.canonical, o.fit.model);
  if (!o.predictions.empty()) out << "\n" << format_predictions(o.predictions, o.fit.model);
}

json fit_outcome_to_json(const FitRequest& rq, const FitOutcome& o) {
  json j = fit_to_json(o.fit);
  j["fit_summary"] = fit_summary_to_json(o.summary);
  j["canonical"] = canonical_to_json(o.canonical, o.fit.model);
  if (!o.predictions.empty()) {
    j["predictions"] = json::array();
    for (const auto& p : o.predictions) j["predictions"].push_back(prediction_to_json(p, o.fit.model));
  }
  if (o.pseudo_replication) j["pseudo_replication"] = pseudo_replication_to_json(*o.pseudo_replication);
  j["model_spec"] = rq.model;
  j["source"] = rq.data;
  j["replicates"] = to_string(rq.replicates);
  return j;
}

void write_fit_files(const FitRequest& rq, const FitOutcome& o, std::ostream& out) {
  if (!rq.json.empty()) {
    granum::write_output_file(rq.json, fit_outcome_to_json(rq, o).dump(2) + "\n");
    out << "\nwrote " << rq.json << "\n";
  }
  if (!rq.csv.empty()) {
    granum::write_output_file(rq.csv, anova_csv(o.fit));
    out << "wrote " << rq.csv << "\n";
  }
  if (!rq.plot_dir.empty()) {
    write_fit_plots(rq.plot_dir, rq, o);
    out << "wrote plots to " << fs::path(rq.plot_dir).string() << "\n";
  }
}

}  // namespace granum::study
