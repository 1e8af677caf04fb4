#pragma once
// The surrogate model of a trace (declared polynomial terms over the coded factors, fitted by least squares)
// and the candidate effects it may lack. Every candidate is a named change with one strength parameter and an
// "off" value at which the declared model is recovered, so "declared" vs "declared + candidate" is a nested
// comparison with one extra parameter.
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "granum/study/coding.hpp"
#include "granum/study/model_terms.hpp"
#include "granum/trace/dataset.hpp"
#include "granum/trace/transform.hpp"

namespace granum::trace {

struct SurrogateModel {
  std::string spec = "quadratic";          // as given ("quadratic", "A B AB A2 B2")
  std::vector<std::string> factors;
  std::vector<study::FactorCoding> coding;  // detected from the data (study::detect_coding)
  std::vector<study::Term> terms;           // intercept first
  std::vector<std::string> term_names() const;
};

// Parses the declared model and detects the coding of each factor from the data.
// Throws std::invalid_argument (bad term, constant factor).
SurrogateModel make_surrogate(const TraceData& data, const std::string& model_spec);

enum class CandidateKind {
  Term,       // an extra polynomial term; strength = its coefficient (coded units), off = 0
  Transform,  // a response transform family; strength = its parameter (transform.hpp), off = identity
  Drift,      // linear in run order; strength = change per unit of run order, off = 0
  Covariate,  // linear in a lurking column; strength = change per unit of the column, off = 0
};

struct Candidate {
  std::string name;                 // as the user wrote it: "A3", "tan_deg", "log", "drift", "covariate:T"
  CandidateKind kind = CandidateKind::Term;
  study::Term term;                 // Term
  TransformKind transform = TransformKind::Identity;  // Transform
  double named_value = 0.0;         // Transform: the strength the name stands for (tan_deg 1, log 0, sqrt 0.5);
                                    // NaN for boxcox (no particular value)
  std::string column;               // Covariate: column name
  double off_value() const;
  bool is_linear() const { return kind != CandidateKind::Transform; }  // adds one column to the design matrix
};

// "A3", "A2B", "A^3", "tan_deg", "log", "sqrt", "boxcox", "drift", "covariate:NAME".
// Throws std::invalid_argument naming the bad candidate.
Candidate parse_candidate(std::string_view text, const std::vector<std::string>& factors);
std::vector<Candidate> parse_candidates(const std::vector<std::string>& names, const std::vector<std::string>& factors);

// Declared model matrix of the observations (n × terms, coded units).
Eigen::MatrixXd declared_matrix(const SurrogateModel& m, const Eigen::MatrixXd& x_actual);
// The candidate's extra column for the observations (centred for drift/covariate, so that a new point "at the
// average run order" has value 0). Throws std::invalid_argument when the data lack the needed column.
Eigen::VectorXd candidate_column(const SurrogateModel& m, const TraceData& d, const Candidate& c);
// The same column at new points (actual units); drift and covariates are set to their mean (0 after centring).
Eigen::VectorXd candidate_column_at(const SurrogateModel& m, const Candidate& c, const Eigen::MatrixXd& x_actual);

}  // namespace granum::trace
