// `granum study fit` as a library workflow: the table read into observations, the coding, the fit and its
// checks. The outputs are in fit_outputs.cpp.
#include "granum/study/fit_workflow.hpp"

#include <algorithm>
#include <map>
#include <ostream>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/io/csv_table.hpp"
#include "granum/study/model_terms.hpp"
#include "study/workflow_files.hpp"

namespace granum::study {

namespace {

// The observations of a table and, for the pseudo-replication check, what the fit averages away: the replicate
// cells of each row of a wide table (each row one run, its cells sub-samples of it), or each run id's values.
struct FitObservations {
  Eigen::MatrixXd x;
  Eigen::VectorXd y;
  bool wide = false, by_run = false;
  Eigen::MatrixXd row_x, row_cells;
  std::vector<Eigen::VectorXd> run_obs_x;
  std::vector<int> run_obs_id;
  std::vector<double> run_obs_y;
};

// The values one row contributes: the mean of its response cells, or each of them.
std::vector<double> row_values(const io::CsvTable& t, std::size_t r, const std::vector<std::size_t>& rcol,
                               ReplicateColumns mode) {
  std::vector<double> vals;
  if (mode == ReplicateColumns::Mean) {
    double s = 0;
    for (auto c : rcol) s += detail::finite_cell(t, r, c);
    vals.push_back(s / static_cast<double>(rcol.size()));
  } else {
    for (auto c : rcol) vals.push_back(detail::finite_cell(t, r, c));
  }
  return vals;
}

FitObservations read_observations(const FitRequest& rq) {
  const io::CsvTable t = io::CsvTable::read(rq.data);
  const std::size_t nf = rq.factors.size();
  std::vector<std::size_t> fcol, rcol;
  for (const auto& f : rq.factors) fcol.push_back(t.column_index(f));
  for (const auto& r : rq.responses) rcol.push_back(t.column_index(r));
  std::optional<std::size_t> run_col;
  if (!rq.average_by.empty()) run_col = t.column_index(rq.average_by);

  FitObservations o;
  o.by_run = run_col.has_value();
  o.wide = rcol.size() >= 2 && !run_col;
  o.row_x.resize(o.wide ? static_cast<long>(t.rows()) : 0, static_cast<long>(nf));
  o.row_cells.resize(o.wide ? static_cast<long>(t.rows()) : 0, static_cast<long>(rcol.size()));
  std::vector<Eigen::VectorXd> xs;
  std::vector<double> ys, counts;
  std::map<std::string, std::size_t> run_index;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    Eigen::VectorXd x(static_cast<long>(nf));
    for (std::size_t f = 0; f < nf; ++f) x(static_cast<long>(f)) = detail::finite_cell(t, r, fcol[f]);
    if (o.wide) {
      o.row_x.row(static_cast<long>(r)) = x.transpose();
      for (std::size_t c = 0; c < rcol.size(); ++c)
        o.row_cells(static_cast<long>(r), static_cast<long>(c)) = detail::finite_cell(t, r, rcol[c]);
    }
    const std::vector<double> vals = row_values(t, r, rcol, rq.replicates);
    if (!run_col) {
      for (double v : vals) { xs.push_back(x); ys.push_back(v); }
      continue;
    }
    // Rows sharing a run id are replicate measurements of one run: summed here, divided below.
    const std::string id = t.cell(r, *run_col);
    auto it = run_index.find(id);
    if (it == run_index.end()) {
      it = run_index.emplace(id, xs.size()).first;
      xs.push_back(x);
      ys.push_back(0.0);
      counts.push_back(0.0);
    } else if ((xs[it->second] - x).cwiseAbs().maxCoeff() > 1e-12 * (1.0 + x.cwiseAbs().maxCoeff())) {
      throw t.error_at(r, fcol[0], fmt::format("run '{}' has different factor values in different rows", id));
    }
    for (double v : vals) {
      ys[it->second] += v;
      counts[it->second] += 1;
      o.run_obs_x.push_back(x);
      o.run_obs_id.push_back(static_cast<int>(it->second));
      o.run_obs_y.push_back(v);
    }
  }
  if (run_col)
    for (std::size_t i = 0; i < ys.size(); ++i) ys[i] /= counts[i];
  o.x.resize(static_cast<long>(xs.size()), static_cast<long>(nf));
  for (std::size_t i = 0; i < xs.size(); ++i) o.x.row(static_cast<long>(i)) = xs[i].transpose();
  o.y = Eigen::Map<Eigen::VectorXd>(ys.data(), static_cast<long>(ys.size()));
  return o;
}

// A constant response has nothing to fit: its "significant" statistics would be rounding noise.
void require_varying_response(const Eigen::VectorXd& y) {
  if (y.size() > 0 && y.maxCoeff() - y.minCoeff() <= 1e-9 * std::max(1.0, y.cwiseAbs().maxCoeff()))
    throw std::invalid_argument(fmt::format("the response is constant ({} values, all {:.12g} to rounding): nothing to fit",
                                            y.size(), y(0)));
}

// Mean per distinct design point (replicated centre runs collapse into one point: no pure error left).
void average_design_points(Eigen::MatrixXd& x, Eigen::VectorXd& y) {
  const auto g = replicate_groups(x);
  const int ng = *std::max_element(g.begin(), g.end()) + 1;
  Eigen::MatrixXd xa = Eigen::MatrixXd::Zero(ng, x.cols());
  Eigen::VectorXd ya = Eigen::VectorXd::Zero(ng), cnt = Eigen::VectorXd::Zero(ng);
  for (long i = 0; i < x.rows(); ++i) { xa.row(g[i]) = x.row(i); ya(g[i]) += y(i); cnt(g[i]) += 1; }
  x = xa;
  y = ya.cwiseQuotient(cnt);
}

// Explicit per factor, otherwise detected from the design (CCD rule).
std::vector<FactorCoding> resolve_coding(const FitRequest& rq, const Eigen::MatrixXd& x) {
  std::vector<FactorCoding> coding;
  for (std::size_t f = 0; f < rq.factors.size(); ++f) {
    const std::string& name = rq.factors[f];
    if (const auto it = rq.coded.find(name); it != rq.coded.end()) {
      if (it->second.first == it->second.second)
        throw std::invalid_argument(fmt::format("factor '{}': coded low equals coded high", name));
      coding.push_back(FactorCoding{name, it->second.first, it->second.second});
    } else {
      const auto col = x.col(static_cast<long>(f));
      coding.push_back(detect_coding(name, std::vector<double>(col.data(), col.data() + x.rows())));
    }
  }
  return coding;
}

std::string default_response_name(const FitRequest& rq) {
  if (rq.responses.size() == 1) return rq.responses[0];
  std::string joined;
  for (const auto& r : rq.responses) joined += (joined.empty() ? "" : ",") + r;
  return rq.replicates == ReplicateColumns::Mean ? "mean(" + joined + ")" : joined;
}

// Sub-samples fitted as if independent inflate the pure-error df and shrink MS_PE: the lack-of-fit test then
// rejects almost any model. Only --replicates all on wide columns does that; the other layouts fit run means.
std::optional<PseudoReplicationCheck> check_replication(const FitRequest& rq, const FitObservations& o,
                                                        ResponseSurfaceFit& fit, std::ostream& warnings) {
  std::optional<PseudoReplicationCheck> pseudo;
  if (o.wide) {
    pseudo = check_subsample_replication(o.row_x, o.row_cells);
  } else if (o.by_run) {
    Eigen::MatrixXd ox(static_cast<long>(o.run_obs_x.size()), static_cast<long>(rq.factors.size()));
    for (std::size_t i = 0; i < o.run_obs_x.size(); ++i) ox.row(static_cast<long>(i)) = o.run_obs_x[i].transpose();
    pseudo = check_run_replication(ox, o.run_obs_id, Eigen::Map<const Eigen::VectorXd>(o.run_obs_y.data(), ox.rows()));
  }
  if (!pseudo || !pseudo->detected) return pseudo;
  if (o.wide && rq.replicates == ReplicateColumns::All) {
    pseudo->message += "; --replicates all fits every value, so the pure error and lack of fit treat sub-samples as "
                       "independent observations: use --replicates mean (row means) or --average-by";
    fit.warnings.push_back("pseudo-replication: " + pseudo->message);
    warnings << "warning: pseudo-replication: " << pseudo->message << "\n";
  } else {
    pseudo->message += o.wide ? "; --replicates mean fits the row means (one observation per run), as it should"
                              : "; --average-by fits the run means (one observation per run), as it should";
  }
  return pseudo;
}

}  // namespace

const char* to_string(ReplicateColumns r) { return r == ReplicateColumns::Mean ? "mean" : "all"; }

FitOutcome fit_table(const FitRequest& rq, std::ostream& warnings) {
  FitObservations obs = read_observations(rq);
  require_varying_response(obs.y);
  FitOutcome out;
  out.x = obs.x;
  out.y = obs.y;
  if (rq.average) average_design_points(out.x, out.y);
  const std::vector<FactorCoding> coding = resolve_coding(rq, out.x);
  out.fit = fit_response_surface(out.x, out.y, rq.factors, coding, parse_model(rq.model, rq.factors));
  out.fit.model.response = rq.name.empty() ? default_response_name(rq) : rq.name;
  out.pseudo_replication = check_replication(rq, obs, out.fit, warnings);
  out.summary = fit_summary(out.x, out.y, rq.factors, coding);
  out.canonical = canonical_analysis(out.fit);
  for (const auto& x : rq.predict_at) out.predictions.push_back(predict_point(out.fit, x, rq.confirm_runs));
  return out;
}

void run_fit(const FitRequest& request, std::ostream& out, std::ostream& warnings) {
  const FitOutcome outcome = fit_table(request, warnings);
  write_fit_report(request, outcome, out);
  write_fit_files(request, outcome, out);
}

}  // namespace granum::study
