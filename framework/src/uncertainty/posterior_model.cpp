// Likelihood and prior of a surrogate-backed calibration (see posterior_model.hpp for the formulas).
#include "granum/uncertainty/posterior_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "granum/study/fit_json.hpp"

namespace granum::uncertainty {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// (X'X)^-1 over the estimated terms from the design points (actual units) of a fit.
void set_design(Surrogate& s, const Eigen::MatrixXd& x_actual) {
  s.estimated.clear();
  for (std::size_t t = 0; t < s.model.terms.size(); ++t)
    if (!s.model.aliased[t]) s.estimated.push_back(static_cast<int>(t));
  Eigen::MatrixXd coded(x_actual.rows(), x_actual.cols());
  for (long i = 0; i < x_actual.rows(); ++i) coded.row(i) = s.model.to_coded(x_actual.row(i).transpose()).transpose();
  const Eigen::MatrixXd full = study::model_matrix(s.model.terms, coded);
  Eigen::MatrixXd x(full.rows(), static_cast<long>(s.estimated.size()));
  for (std::size_t c = 0; c < s.estimated.size(); ++c) x.col(static_cast<long>(c)) = full.col(s.estimated[c]);
  // Pseudo-inverse through a complete orthogonal decomposition: the estimated columns are full rank by
  // construction of the fit, but a JSON edited by hand should not produce garbage silently.
  const Eigen::MatrixXd xtx = x.transpose() * x;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(xtx);
  if (cod.rank() < xtx.rows()) throw std::invalid_argument("surrogate: the design does not support the model (X'X singular)");
  s.xtx_inv = cod.pseudoInverse();
}

// Welch-Satterthwaite: df of a sum of two independently estimated variances (the measurement's a, the
// surrogate's v).
void combine_noise(const Observation& data, double a, double v, double dv, double& scale, double& df) {
  scale = std::sqrt(a + v);
  const double da = data.df();
  const double denom = (std::isfinite(da) ? a * a / da : 0.0) + (std::isfinite(dv) ? v * v / dv : 0.0);
  df = denom > 0 ? (a + v) * (a + v) / denom : kInf;
}

// Scratch vectors of LikelihoodTerm::log_likelihood, the inner loop of the samplers and the profile likelihoods:
// one set per thread (chains may run in parallel), resized only when the sizes change, so that an evaluation
// allocates nothing. It performs the same operations as factors(), Surrogate::predict() and variance().
struct LikelihoodScratch {
  Eigen::VectorXd x, coded, x0, ax0;
  Eigen::RowVectorXd row;
};
LikelihoodScratch& likelihood_scratch() {
  thread_local LikelihoodScratch s;
  return s;
}
}  // namespace

double Surrogate::variance(const Eigen::VectorXd& actual) const {
  if (xtx_inv.size() == 0 || s2 == 0.0) return 0.0;
  const Eigen::RowVectorXd row = study::model_row(model.terms, model.to_coded(actual));
  Eigen::VectorXd x0(static_cast<long>(estimated.size()));
  for (std::size_t c = 0; c < estimated.size(); ++c) x0(static_cast<long>(c)) = row(estimated[c]);
  return s2 * x0.dot(xtx_inv * x0);
}

Surrogate surrogate_from_fit(const study::ResponseSurfaceFit& fit) {
  Surrogate s;
  s.model = fit.model;
  s.name = fit.model.response;
  set_design(s, fit.x_actual);
  s.s2 = std::isfinite(fit.std_dev) ? fit.std_dev * fit.std_dev : 0.0;
  s.df = fit.df_residual > 0 ? fit.df_residual : kInf;
  if (!(fit.df_residual > 0)) s.s2 = 0.0;
  return s;
}

Surrogate surrogate_from_json(const nlohmann::json& j) {
  Surrogate s;
  s.model = study::model_from_json(j);
  s.name = s.model.response;
  if (!j.contains("diagnostics") || !j["diagnostics"].is_array() || j["diagnostics"].empty())
    throw std::invalid_argument("fit JSON has no 'diagnostics' (the design points are needed for the prediction variance)");
  const auto& d = j["diagnostics"];
  Eigen::MatrixXd x(static_cast<long>(d.size()), s.model.k());
  for (std::size_t i = 0; i < d.size(); ++i)
    for (int f = 0; f < s.model.k(); ++f) {
      const auto& name = s.model.factors[static_cast<std::size_t>(f)];
      if (!d[i].contains(name) || !d[i][name].is_number())
        throw std::invalid_argument(fmt::format("fit JSON: diagnostics row {} has no factor '{}'", i + 1, name));
      x(static_cast<long>(i), f) = d[i][name].get<double>();
    }
  set_design(s, x);
  const int n = j.value("n", static_cast<int>(d.size()));
  const int rank = j.value("rank", static_cast<int>(s.estimated.size()));
  const bool has_sd = j.contains("std_dev") && j["std_dev"].is_number();
  if (n - rank > 0 && has_sd) {
    const double sd = j["std_dev"].get<double>();
    s.s2 = sd * sd;
    s.df = n - rank;
  } else {
    s.s2 = 0.0;  // no residual df: the fit interpolates, its prediction error cannot be estimated
  }
  return s;
}

Surrogate exact_surrogate(const study::ResponseModel& model) {
  Surrogate s;
  s.model = model;
  s.name = model.response;
  return s;
}

Observation observation_from_values(const std::vector<double>& y) {
  if (y.size() < 2) throw std::invalid_argument(fmt::format("{} measured value(s): at least 2 replicates are needed to estimate the spread", y.size()));
  Observation o;
  o.n = static_cast<int>(y.size());
  double m = 0;
  for (double v : y) {
    if (!std::isfinite(v)) throw std::invalid_argument("non-finite measured value");
    m += v;
  }
  m /= o.n;
  double ss = 0;
  for (double v : y) ss += (v - m) * (v - m);
  o.mean = m;
  o.sd = std::sqrt(ss / (o.n - 1));
  if (!(o.sd > 0)) throw std::invalid_argument("the measured replicates are all equal: their spread is zero");
  return o;
}

double Parameter::prior_sd() const {
  if (prior == PriorKind::Uniform) return (upper - lower) / std::sqrt(12.0);
  // Truncated normal: var = s^2 [1 + (a phi(a) - b phi(b))/Z - ((phi(a) - phi(b))/Z)^2].
  const double a = (lower - mean) / sd, b = (upper - mean) / sd;
  auto phi = [](double z) { return std::exp(-0.5 * z * z) / std::sqrt(2 * std::numbers::pi); };
  auto Phi = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  const double z = Phi(b) - Phi(a);
  if (!(z > 0)) return (upper - lower) / std::sqrt(12.0);
  const double r = (phi(a) - phi(b)) / z;
  return sd * std::sqrt(std::max(0.0, 1 + (a * phi(a) - b * phi(b)) / z - r * r));
}

double Parameter::log_prior(double x) const {
  if (!(x >= lower && x <= upper)) return -kInf;
  if (prior == PriorKind::Uniform) return 0.0;
  const double z = (x - mean) / sd;
  return -0.5 * z * z;
}

double log_student_t(double x, double scale, double df) {
  const double z = x / scale;
  if (!(df < 1e7)) return -0.5 * z * z - std::log(scale) - 0.5 * std::log(2 * std::numbers::pi);
  return std::lgamma(0.5 * (df + 1)) - std::lgamma(0.5 * df) - 0.5 * std::log(df * std::numbers::pi) -
         std::log(scale) - 0.5 * (df + 1) * std::log1p(z * z / df);
}

Eigen::VectorXd LikelihoodTerm::factors(const Eigen::VectorXd& theta) const {
  Eigen::VectorXd x(static_cast<long>(parameter.size()));
  for (std::size_t f = 0; f < parameter.size(); ++f)
    x(static_cast<long>(f)) = parameter[f] >= 0 ? theta(parameter[f]) : fixed[f];
  return x;
}

void LikelihoodTerm::noise(const Eigen::VectorXd& theta, double& scale, double& df) const {
  combine_noise(data, data.var_of_mean(), surrogate->variance(factors(theta)), surrogate->df, scale, df);
}

double LikelihoodTerm::log_likelihood(const Eigen::VectorXd& theta) const {
  // noise() and predict() in one pass over one model row, without allocating (likelihood_scratch()).
  LikelihoodScratch& s = likelihood_scratch();
  const Surrogate& sur = *surrogate;
  s.x.resize(static_cast<long>(parameter.size()));
  for (std::size_t f = 0; f < parameter.size(); ++f)
    s.x(static_cast<long>(f)) = parameter[f] >= 0 ? theta(parameter[f]) : fixed[f];
  sur.model.to_coded_into(s.x, s.coded);
  study::model_row_into(sur.model.terms, s.coded, s.row);
  double v = 0.0;
  if (sur.xtx_inv.size() != 0 && sur.s2 != 0.0) {
    s.x0.resize(static_cast<long>(sur.estimated.size()));
    for (std::size_t c = 0; c < sur.estimated.size(); ++c) s.x0(static_cast<long>(c)) = s.row(sur.estimated[c]);
    s.ax0.resize(sur.xtx_inv.rows());
    s.ax0.noalias() = sur.xtx_inv * s.x0;
    v = sur.s2 * s.x0.dot(s.ax0);
  }
  double scale = 0, df = 0;
  combine_noise(data, data.var_of_mean(), v, sur.df, scale, df);
  return log_student_t(data.mean - s.row.dot(sur.model.coefficients), scale, df);
}

std::vector<std::string> CalibrationProblem::names() const {
  std::vector<std::string> n;
  for (const auto& p : parameters) n.push_back(p.name);
  return n;
}

int CalibrationProblem::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < parameters.size(); ++i)
    if (parameters[i].name == name) return static_cast<int>(i);
  return -1;
}

bool CalibrationProblem::in_box(const Eigen::VectorXd& theta) const {
  for (int i = 0; i < dims(); ++i)
    if (!(theta(i) >= parameters[i].lower && theta(i) <= parameters[i].upper)) return false;
  return true;
}

double CalibrationProblem::log_prior(const Eigen::VectorXd& theta) const {
  double lp = 0;
  for (int i = 0; i < dims(); ++i) lp += parameters[i].log_prior(theta(i));
  return lp;
}

double CalibrationProblem::log_likelihood(const Eigen::VectorXd& theta) const {
  double ll = 0;
  for (const auto& t : terms) ll += t.log_likelihood(theta);
  return ll;
}

double CalibrationProblem::log_posterior(const Eigen::VectorXd& theta) const {
  const double lp = log_prior(theta);
  if (!std::isfinite(lp)) return -kInf;
  return lp + log_likelihood(theta);
}

Eigen::VectorXd CalibrationProblem::lower() const {
  Eigen::VectorXd v(dims());
  for (int i = 0; i < dims(); ++i) v(i) = parameters[i].lower;
  return v;
}

Eigen::VectorXd CalibrationProblem::upper() const {
  Eigen::VectorXd v(dims());
  for (int i = 0; i < dims(); ++i) v(i) = parameters[i].upper;
  return v;
}

Eigen::VectorXd CalibrationProblem::prior_sds() const {
  Eigen::VectorXd v(dims());
  for (int i = 0; i < dims(); ++i) v(i) = parameters[i].prior_sd();
  return v;
}

LikelihoodTerm CalibrationProblem::make_term(const std::string& name, std::shared_ptr<const Surrogate> s,
                                             const Observation& data,
                                             const std::vector<std::pair<std::string, std::string>>& factor_to_parameter,
                                             const std::vector<std::pair<std::string, double>>& fixed_by_name) const {
  LikelihoodTerm t;
  t.name = name;
  t.data = data;
  const auto& factors = s->model.factors;
  bool any = false;
  for (std::size_t f = 0; f < factors.size(); ++f) {
    std::string pname = factors[f];
    bool mapped = false;
    for (const auto& [fac, par] : factor_to_parameter)
      if (fac == factors[f]) { pname = par; mapped = true; }
    int idx = index_of(pname);
    if (mapped && idx < 0)
      throw std::invalid_argument(fmt::format("{}: factor '{}' maps to '{}', which is not a parameter", name, factors[f], pname));
    double fixed = s->model.coding[f].center();
    for (const auto& [fac, v] : fixed_by_name)
      if (fac == factors[f]) { fixed = v; idx = mapped ? idx : -1; }
    t.parameter.push_back(idx);
    t.fixed.push_back(fixed);
    any = any || idx >= 0;
  }
  if (!any) throw std::invalid_argument(fmt::format("{}: none of the surrogate's factors is a calibrated parameter", name));
  t.surrogate = std::move(s);
  return t;
}

}  // namespace granum::uncertainty
