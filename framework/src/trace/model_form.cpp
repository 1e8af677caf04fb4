// Building and fitting the declared model with or without one candidate, and its signature.
#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include "trace/trace_internal.hpp"

namespace granum::trace::detail {

ModelForm declared_form(const SurrogateModel& m, const TraceData& d) {
  ModelForm f;
  f.x = declared_matrix(m, d.x);
  f.nonfactor = Eigen::MatrixXd(d.n(), 0);
  return f;
}

ModelForm candidate_form(const SurrogateModel& m, const TraceData& d, const Candidate& c) {
  ModelForm f = declared_form(m, d);
  if (c.kind == CandidateKind::Transform) {
    f.transform = c.transform;
    f.profile = !std::isfinite(c.named_value);
    f.strength = f.profile ? c.off_value() : c.named_value;
    return f;
  }
  const Eigen::VectorXd col = candidate_column(m, d, c);
  f.x.conservativeResize(Eigen::NoChange, f.x.cols() + 1);
  f.x.col(f.x.cols() - 1) = col;
  f.column = static_cast<int>(f.x.cols() - 1);
  if (c.kind != CandidateKind::Term) {
    f.nonfactor = col;
  }
  return f;
}

VariantFit fit_form(const ModelForm& f, const Eigen::VectorXd& y, const std::vector<int>& rows, bool reprofile,
                    Transform* used) {
  Transform t{f.transform, f.strength};
  if (f.transform != TransformKind::Identity && f.profile && reprofile) {
    const TransformProfile p = profile_transform(f.x, y, f.transform, rows, 0.95, false);
    if (p.valid) t.strength = p.strength;
  }
  if (used) *used = t;
  return fit_variant(Variant{f.x, t, {}}, y, rows);
}

Eigen::VectorXd condition_means(const TraceData& d, const Eigen::VectorXd& v) {
  Eigen::VectorXd s = Eigen::VectorXd::Zero(d.groups()), n = Eigen::VectorXd::Zero(d.groups());
  for (int i = 0; i < d.n(); ++i) {
    s(d.condition[static_cast<std::size_t>(i)]) += v(i);
    n(d.condition[static_cast<std::size_t>(i)]) += 1;
  }
  return s.cwiseQuotient(n);
}

Eigen::VectorXd loo_condition_predictions(const ModelForm& f, const TraceData& d, bool& estimable) {
  estimable = true;
  const int full_rank = fit_linear(f.x, Eigen::VectorXd::Zero(d.n())).rank;
  Eigen::VectorXd pred = Eigen::VectorXd::Constant(d.n(), std::numeric_limits<double>::quiet_NaN());
  for (int g = 0; g < d.groups(); ++g) {
    const auto train = d.rows_without(g);
    Transform t;
    const VariantFit fit = fit_form(f, d.y, train, true, &t);
    // A fold that loses rank cannot predict the left-out condition uniquely: the model is not identified without
    // it, so it has no honest out-of-sample prediction there.
    if (!fit.valid || fit.lin.rank < full_rank) { estimable = false; continue; }
    const Eigen::VectorXd p = t.inverse(f.x * fit.lin.beta);
    for (int r : d.rows_of(g)) pred(r) = p(r);
  }
  return pred;
}

std::vector<bool> interpolated_conditions(const TraceData& d) {
  const long g = d.conditions.rows();
  std::vector<bool> inside(static_cast<std::size_t>(g), true);
  for (long c = 0; c < g; ++c)
    for (long f = 0; f < d.conditions.cols() && inside[static_cast<std::size_t>(c)]; ++f) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (long k = 0; k < g; ++k)
        if (k != c) { lo = std::min(lo, d.conditions(k, f)); hi = std::max(hi, d.conditions(k, f)); }
      const double v = d.conditions(c, f), tol = 1e-12 * std::max(1.0, std::abs(v));
      inside[static_cast<std::size_t>(c)] = v >= lo - tol && v <= hi + tol;
    }
  return inside;
}

double rmse_over(const TraceData& d, const Eigen::VectorXd& residual, const std::vector<bool>& conditions) {
  const bool any = std::find(conditions.begin(), conditions.end(), true) != conditions.end();
  double ss = 0;
  int n = 0;
  for (int i = 0; i < d.n(); ++i)
    if (!any || conditions[static_cast<std::size_t>(d.condition[static_cast<std::size_t>(i)])]) {
      ss += residual(i) * residual(i);
      ++n;
    }
  return n > 0 ? std::sqrt(ss / n) : std::numeric_limits<double>::quiet_NaN();
}

double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::VectorXd ca = a.array() - a.mean(), cb = b.array() - b.mean();
  const double den = ca.norm() * cb.norm();
  return den > 0 ? ca.dot(cb) / den : 0.0;
}

void signature(const SurrogateModel& m, const TraceData& d, const Candidate& c, const Eigen::MatrixXd& x_new,
               Eigen::VectorXd& at_obs, Eigen::VectorXd& at_new) {
  const Eigen::MatrixXd x0 = declared_matrix(m, d.x);
  const Eigen::MatrixXd x0_new = declared_matrix(m, x_new);
  const auto rows = all_rows(d.n());
  auto predict = [&](double strength, Eigen::VectorXd& obs, Eigen::VectorXd& nw) {
    if (c.kind == CandidateKind::Transform) {
      const Transform t{c.transform, strength};
      const VariantFit f = fit_variant(Variant{x0, t, {}}, d.y, rows);
      obs = f.predicted;
      nw = predict_variant(f, t, x0_new);
    } else {
      // The candidate at a fixed strength is an offset; the declared coefficients absorb what they can of it.
      const Eigen::VectorXd off = strength * candidate_column(m, d, c);
      const Eigen::VectorXd off_new = strength * candidate_column_at(m, c, x_new);
      const VariantFit f = fit_variant(Variant{x0, Transform{}, off}, d.y, rows);
      obs = f.predicted;
      nw = predict_variant(f, Transform{}, x0_new, off_new);
    }
  };
  // Linear candidates move predictions exactly linearly, so any step works; transforms need a small one.
  const double h = c.kind == CandidateKind::Transform ? 1e-4 : 1.0;
  const double s0 = c.off_value();
  Eigen::VectorXd op, on, np, nn;
  predict(s0 + h, op, np);
  predict(s0 - h, on, nn);
  at_obs = (op - on) / (2 * h);
  at_new = (np - nn) / (2 * h);
}

Eigen::MatrixXd level_grid(const TraceData& d, int max_points) {
  std::vector<std::vector<double>> levels;
  for (long f = 0; f < d.conditions.cols(); ++f) {
    std::set<double> s;
    for (long g = 0; g < d.conditions.rows(); ++g) s.insert(d.conditions(g, f));
    levels.emplace_back(s.begin(), s.end());
  }
  long total = 1;
  for (const auto& l : levels) total *= static_cast<long>(l.size());
  if (total > max_points) return d.conditions;  // too many combinations: only the design points themselves
  Eigen::MatrixXd grid(total, static_cast<long>(levels.size()));
  for (long i = 0; i < total; ++i) {
    long rem = i;
    for (std::size_t f = levels.size(); f-- > 0;) {
      const long nl = static_cast<long>(levels[f].size());
      grid(i, static_cast<long>(f)) = levels[f][static_cast<std::size_t>(rem % nl)];
      rem /= nl;
    }
  }
  return grid;
}

}  // namespace granum::trace::detail
