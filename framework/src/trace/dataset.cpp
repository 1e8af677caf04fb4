// Measured data: CSV -> long-form observations grouped into conditions.
#include "granum/trace/dataset.hpp"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/io/csv_table.hpp"
#include "granum/study/response_surface.hpp"

namespace granum::trace {

std::vector<int> TraceData::rows_of(int group) const {
  std::vector<int> r;
  for (std::size_t i = 0; i < condition.size(); ++i)
    if (condition[i] == group) r.push_back(static_cast<int>(i));
  return r;
}

std::vector<int> TraceData::rows_without(int group) const {
  std::vector<int> r;
  for (std::size_t i = 0; i < condition.size(); ++i)
    if (condition[i] != group) r.push_back(static_cast<int>(i));
  return r;
}

TraceData make_trace_data(const Eigen::MatrixXd& x, const Eigen::VectorXd& y, std::vector<std::string> factors,
                          std::string response) {
  if (x.rows() != y.size()) throw std::invalid_argument("trace data: as many responses as factor rows are needed");
  if (x.cols() != static_cast<long>(factors.size()))
    throw std::invalid_argument("trace data: one factor name per column is needed");
  if (!x.allFinite() || !y.allFinite()) throw std::invalid_argument("trace data: values must be finite");
  TraceData d;
  d.factors = std::move(factors);
  d.response = std::move(response);
  d.x = x;
  d.y = y;
  d.condition = study::replicate_groups(x);
  int g = 0;
  for (int c : d.condition) g = std::max(g, c + 1);
  d.conditions.resize(g, x.cols());
  for (std::size_t i = d.condition.size(); i-- > 0;) d.conditions.row(d.condition[i]) = x.row(static_cast<long>(i));
  d.source_row.assign(static_cast<std::size_t>(x.rows()), 0);
  return d;
}

TraceData select_rows(const TraceData& d, const std::vector<int>& rows) {
  const long n = static_cast<long>(rows.size());
  Eigen::MatrixXd x(n, d.x.cols());
  Eigen::VectorXd y(n);
  for (long i = 0; i < n; ++i) {
    x.row(i) = d.x.row(rows[static_cast<std::size_t>(i)]);
    y(i) = d.y(rows[static_cast<std::size_t>(i)]);
  }
  TraceData s = make_trace_data(x, y, d.factors, d.response);
  s.source = d.source;
  auto pick = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd o(n);
    for (long i = 0; i < n; ++i) o(i) = v(rows[static_cast<std::size_t>(i)]);
    return o;
  };
  if (d.run_order) s.run_order = pick(*d.run_order);
  for (const auto& [k, v] : d.covariates) s.covariates[k] = pick(v);
  for (long i = 0; i < n; ++i) {
    const auto r = static_cast<std::size_t>(rows[static_cast<std::size_t>(i)]);
    s.source_row[static_cast<std::size_t>(i)] = d.source_row[r];
    if (!d.run_id.empty()) s.run_id.push_back(d.run_id[r]);
  }
  return s;
}

TraceData read_trace_data(const DataSpec& spec) {
  const auto t = io::CsvTable::read(spec.path);
  if (spec.factors.empty()) throw io::CsvError(t.source(), 1, 1, "no factor columns named");
  if (spec.responses.empty()) throw io::CsvError(t.source(), 1, 1, "no response column named");
  std::vector<std::size_t> fcol, rcol, ccol;
  for (const auto& f : spec.factors) fcol.push_back(t.column_index(f));
  for (const auto& r : spec.responses) rcol.push_back(t.column_index(r));
  for (const auto& c : spec.covariates) ccol.push_back(t.column_index(c));
  const bool has_order = !spec.run_order.empty();
  const std::size_t ocol = has_order ? t.column_index(spec.run_order) : 0;
  const bool has_run = !spec.run_id.empty();
  const std::size_t idcol = has_run ? t.column_index(spec.run_id) : 0;
  if (t.rows() == 0) throw io::CsvError(t.source(), 2, 1, "no data rows");

  const bool wide_all = spec.replicates == ReplicateMode::All;
  const std::size_t per_row = wide_all ? rcol.size() : 1;
  const long n = static_cast<long>(t.rows() * per_row);
  Eigen::MatrixXd x(n, static_cast<long>(fcol.size()));
  Eigen::VectorXd y(n), order(n);
  std::vector<Eigen::VectorXd> cov(ccol.size(), Eigen::VectorXd(n));
  std::vector<int> src(static_cast<std::size_t>(n));
  std::vector<long> runs;
  long i = 0;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    auto finite = [&](std::size_t c) {
      const double v = t.number(r, c);
      if (!std::isfinite(v)) throw t.error_at(r, c, "value is not finite");
      return v;
    };
    std::vector<double> xs;
    for (auto c : fcol) xs.push_back(finite(c));
    std::vector<double> ys;
    for (auto c : rcol) ys.push_back(finite(c));
    const double o = has_order ? finite(ocol) : 0.0;
    const double run = has_run ? finite(idcol) : 0.0;
    if (run != std::round(run)) throw t.error_at(r, idcol, "a run id (seed) must be an integer");
    std::vector<double> cs;
    for (auto c : ccol) cs.push_back(finite(c));
    if (!wide_all) {
      double m = 0;
      for (double v : ys) m += v;
      ys = {m / static_cast<double>(ys.size())};  // unrounded mean of the row's columns
    }
    for (double v : ys) {
      for (std::size_t f = 0; f < xs.size(); ++f) x(i, static_cast<long>(f)) = xs[f];
      y(i) = v;
      order(i) = o;
      for (std::size_t c = 0; c < cs.size(); ++c) cov[c](i) = cs[c];
      src[static_cast<std::size_t>(i)] = static_cast<int>(t.line_of(r));
      if (has_run) runs.push_back(static_cast<long>(run));
      ++i;
    }
  }
  std::string label = spec.responses.size() == 1 ? spec.responses.front()
                      : fmt::format("{} ({} of {} columns)", spec.responses.front() + "..",
                                    wide_all ? "all values" : "row means", spec.responses.size());
  TraceData d = make_trace_data(x, y, spec.factors, label);
  d.source = t.source();
  d.source_row = src;
  if (has_order) d.run_order = order;
  d.run_id = runs;
  for (std::size_t c = 0; c < ccol.size(); ++c) d.covariates[spec.covariates[c]] = cov[c];
  return d;
}

}  // namespace granum::trace
