#pragma once
// A response surface fitted to a CSV table, as `granum study fit` does it: the table read into observations
// (replicate columns, run ids, design-point means), the coding, the fit with its summary, canonical analysis,
// point predictions and pseudo-replication check, then the report and the JSON/CSV/SVG outputs.
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "granum/study/canonical.hpp"
#include "granum/study/fit_summary.hpp"
#include "granum/study/nested_anova.hpp"
#include "granum/study/prediction.hpp"
#include "granum/study/response_surface.hpp"

namespace granum::study {

// Several response columns of one row: their mean is one observation, or every value is one.
enum class ReplicateColumns { Mean, All };

struct FitRequest {
  std::string data;                    // CSV table
  std::vector<std::string> factors;    // factor columns, in model order
  std::vector<std::string> responses;  // one response column, or several replicate columns
  ReplicateColumns replicates = ReplicateColumns::Mean;
  std::string average_by;              // run id column: the rows of one run are averaged ("" for none)
  bool average = false;                // fit the mean of the rows of each distinct design point
  // factor -> actual values at coded -1 and +1; a factor not named here has its coding detected (CCD rule)
  std::map<std::string, std::pair<double, double>> coded;
  std::string model = "quadratic";     // model spec (parse_model)
  std::string name;                    // response name in the outputs; "" names it after the columns
  std::vector<Eigen::VectorXd> predict_at;  // prediction points, actual units, one value per factor
  int confirm_runs = 1;                // confirmation runs of the predictions' last interval
  std::string json, csv, plot_dir;     // outputs, "" for none
};

struct FitOutcome {
  Eigen::MatrixXd x;  // the fitted observations, actual units
  Eigen::VectorXd y;
  ResponseSurfaceFit fit;
  FitSummary summary;
  CanonicalAnalysis canonical;
  std::vector<PointPrediction> predictions;
  std::optional<PseudoReplicationCheck> pseudo_replication;  // checked where the layout has sub-samples
};

const char* to_string(ReplicateColumns r);

// Reads, fits and checks. Bad data throw io::CsvError (at the cell) or std::invalid_argument; the
// pseudo-replication warning goes to `warnings`.
FitOutcome fit_table(const FitRequest& request, std::ostream& warnings);
// The readable report: fit, fit summary, canonical analysis, predictions.
void write_fit_report(const FitRequest& request, const FitOutcome& outcome, std::ostream& out);
// fit_to_json plus the summary, canonical analysis, predictions, pseudo-replication check and the request's
// model, source and replicate mode.
nlohmann::json fit_outcome_to_json(const FitRequest& request, const FitOutcome& outcome);
// The JSON, the ANOVA CSV and the plots the request names, each announced on `out`.
void write_fit_files(const FitRequest& request, const FitOutcome& outcome, std::ostream& out);
// fit_table, write_fit_report, write_fit_files.
void run_fit(const FitRequest& request, std::ostream& out, std::ostream& warnings);

}  // namespace granum::study
