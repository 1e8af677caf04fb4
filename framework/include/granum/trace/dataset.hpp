#pragma once
// Measured data of a trace in long form: one observation per row, its factor values, the response, and the
// optional columns a candidate may need (run order, lurking covariates). Observations with equal factor values
// form one condition (design point): conditions are the unit of the residual table, of pure error and of
// leave-one-out.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace granum::trace {

struct TraceData {
  std::string source = "<data>";     // file name, for messages
  std::string response = "y";        // response label
  std::vector<std::string> factors;
  Eigen::MatrixXd x;                 // n × k factor values (actual units)
  Eigen::VectorXd y;                 // n responses
  std::vector<int> condition;        // per observation: its condition (0-based, in order of first appearance)
  Eigen::MatrixXd conditions;        // G × k factor values of each condition
  std::optional<Eigen::VectorXd> run_order;            // per observation
  std::map<std::string, Eigen::VectorXd> covariates;   // per observation
  std::vector<int> source_row;       // per observation: 1-based data row in the file it came from (0 if none)
  // per observation: the independent run it came from (a seed or run-id column); empty when not declared.
  // Observations sharing a run are sub-samples of one run, not replicates (pseudo-replication).
  std::vector<long> run_id;

  int n() const { return static_cast<int>(y.size()); }
  int groups() const { return static_cast<int>(conditions.rows()); }
  std::vector<int> rows_of(int group) const;
  std::vector<int> rows_without(int group) const;
};

// Builds the conditions from x (rows with equal factor values, relative tolerance 1e-9, as the study module's
// replicate_groups). Throws std::invalid_argument on size mismatch or non-finite values.
TraceData make_trace_data(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, std::vector<std::string> factors,
                          std::string response = "y");

// The observations listed in `rows` (conditions regrouped, run order, covariates, source rows and run ids kept).
TraceData select_rows(const TraceData& d, const std::vector<int>& rows);

// How wide replicate columns (several response columns) become observations.
enum class ReplicateMode {
  All,   // long form: every cell is one observation (the right choice when the columns are independent runs)
  Mean,  // one observation per row, the mean of its columns (right when the columns are sub-samples of one run)
};

struct DataSpec {
  std::filesystem::path path;
  std::vector<std::string> factors;
  std::vector<std::string> responses;  // one column (long form) or several wide replicate columns
  ReplicateMode replicates = ReplicateMode::All;
  std::string run_order;               // column name or empty
  std::vector<std::string> covariates;
  std::string run_id;                  // column naming the independent run (a seed or run id), or empty
};

// Reads a CSV. Every bad cell or missing column throws granum::io::CsvError ("file:line:column: error: ...").
TraceData read_trace_data(const DataSpec& spec);

}  // namespace granum::trace
