// Declared surrogate model and candidate effects: parsing and model-matrix columns.
#include "granum/trace/candidate.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/study/response_model.hpp"

namespace granum::trace {

std::vector<std::string> SurrogateModel::term_names() const {
  std::vector<std::string> out;
  for (const auto& t : terms) out.push_back(study::term_name(t, factors));
  return out;
}

SurrogateModel make_surrogate(const TraceData& data, const std::string& model_spec) {
  SurrogateModel m;
  m.spec = model_spec;
  m.factors = data.factors;
  for (std::size_t f = 0; f < data.factors.size(); ++f) {
    std::vector<double> v(data.x.col(static_cast<long>(f)).data(),
                          data.x.col(static_cast<long>(f)).data() + data.x.rows());
    m.coding.push_back(study::detect_coding(data.factors[f], v));
  }
  m.terms = study::parse_model(model_spec, data.factors);
  return m;
}

double Candidate::off_value() const {
  if (kind == CandidateKind::Transform) return Transform{transform, 0.0}.off_value();
  return 0.0;
}

Candidate parse_candidate(std::string_view text, const std::vector<std::string>& factors) {
  Candidate c;
  c.name = std::string(text);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (text == "tan_deg") {
    c.kind = CandidateKind::Transform; c.transform = TransformKind::TanDeg; c.named_value = 1.0;
  } else if (text == "log") {
    c.kind = CandidateKind::Transform; c.transform = TransformKind::BoxCox; c.named_value = 0.0;
  } else if (text == "sqrt") {
    c.kind = CandidateKind::Transform; c.transform = TransformKind::BoxCox; c.named_value = 0.5;
  } else if (text == "boxcox") {
    c.kind = CandidateKind::Transform; c.transform = TransformKind::BoxCox; c.named_value = nan;
  } else if (text == "drift") {
    c.kind = CandidateKind::Drift;
  } else if (text.rfind("covariate:", 0) == 0) {
    c.kind = CandidateKind::Covariate;
    c.column = std::string(text.substr(10));
    if (c.column.empty()) throw std::invalid_argument("candidate 'covariate:' needs a column name");
  } else {
    c.kind = CandidateKind::Term;
    try {
      c.term = study::parse_term(text, factors);
    } catch (const std::exception& e) {
      throw std::invalid_argument(fmt::format(
          "unknown candidate '{}' (expected a term such as A3 or A2B, tan_deg, log, sqrt, boxcox, drift or "
          "covariate:NAME): {}", text, e.what()));
    }
    if (c.term.is_intercept()) throw std::invalid_argument("the intercept cannot be a candidate");
  }
  return c;
}

std::vector<Candidate> parse_candidates(const std::vector<std::string>& names, const std::vector<std::string>& factors) {
  std::vector<Candidate> out;
  for (const auto& n : names) {
    if (n.empty()) continue;
    for (const auto& o : out)
      if (o.name == n) throw std::invalid_argument(fmt::format("candidate '{}' given twice", n));
    out.push_back(parse_candidate(n, factors));
  }
  return out;
}

Eigen::MatrixXd declared_matrix(const SurrogateModel& m, const Eigen::MatrixXd& x_actual) {
  Eigen::MatrixXd coded(x_actual.rows(), x_actual.cols());
  for (long f = 0; f < x_actual.cols(); ++f)
    for (long i = 0; i < x_actual.rows(); ++i) coded(i, f) = m.coding[static_cast<std::size_t>(f)].code(x_actual(i, f));
  return study::model_matrix(m.terms, coded);
}

namespace {
Eigen::VectorXd term_column(const SurrogateModel& m, const study::Term& t, const Eigen::MatrixXd& x_actual) {
  SurrogateModel one = m;
  one.terms = {t};
  return declared_matrix(one, x_actual).col(0);
}
Eigen::VectorXd centred(const Eigen::VectorXd& v) { return v.array() - v.mean(); }
}  // namespace

Eigen::VectorXd candidate_column(const SurrogateModel& m, const TraceData& d, const Candidate& c) {
  switch (c.kind) {
    case CandidateKind::Term:
      for (const auto& t : m.terms)
        if (t == c.term)
          throw std::invalid_argument(fmt::format("candidate '{}' is already a term of the declared model", c.name));
      return term_column(m, c.term, d.x);
    case CandidateKind::Drift:
      if (!d.run_order) throw std::invalid_argument("candidate 'drift' needs a run-order column (--run-order)");
      return centred(*d.run_order);
    case CandidateKind::Covariate: {
      auto it = d.covariates.find(c.column);
      if (it == d.covariates.end())
        throw std::invalid_argument(
            fmt::format("candidate '{}' needs the covariate column '{}' (--covariates)", c.name, c.column));
      return centred(it->second);
    }
    case CandidateKind::Transform: break;
  }
  throw std::invalid_argument(fmt::format("candidate '{}' is a transform, not a column", c.name));
}

Eigen::VectorXd candidate_column_at(const SurrogateModel& m, const Candidate& c, const Eigen::MatrixXd& x_actual) {
  if (c.kind == CandidateKind::Term) return term_column(m, c.term, x_actual);
  return Eigen::VectorXd::Zero(x_actual.rows());
}

}  // namespace granum::trace
