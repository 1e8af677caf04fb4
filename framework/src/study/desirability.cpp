// Desirability functions (Derringer & Suich 1980, J. Quality Technology 12:214) and a derivative-free bounded
// maximiser. Compass search is used because D has kinks (at a target) and flat zero regions; ties in D are
// broken by the shortfall so a start far from feasible still walks towards the goal.
#include "granum/study/desirability.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace granum::study {

double desirability(const Goal& g, double y) {
  if (std::isnan(y)) return 0.0;
  switch (g.kind) {
    case GoalKind::None: return 1.0;
    case GoalKind::InRange: return y >= g.lower && y <= g.upper ? 1.0 : 0.0;
    case GoalKind::Maximize:
      if (y <= g.lower) return 0.0;
      if (y >= g.upper) return 1.0;
      return std::pow((y - g.lower) / (g.upper - g.lower), g.weight_lower);
    case GoalKind::Minimize:
      if (y <= g.lower) return 1.0;
      if (y >= g.upper) return 0.0;
      return std::pow((g.upper - y) / (g.upper - g.lower), g.weight_lower);
    case GoalKind::Target:
      if (y < g.lower || y > g.upper) return 0.0;
      if (y == g.target) return 1.0;
      if (y < g.target) return g.target > g.lower ? std::pow((y - g.lower) / (g.target - g.lower), g.weight_lower) : 0.0;
      return g.upper > g.target ? std::pow((g.upper - y) / (g.upper - g.target), g.weight_upper) : 0.0;
  }
  return 0.0;
}

double goal_shortfall(const Goal& g, double y) {
  const double span = std::max(std::abs(g.upper - g.lower), 1e-300);
  switch (g.kind) {
    case GoalKind::None: return 0.0;
    case GoalKind::InRange: return (std::max(0.0, g.lower - y) + std::max(0.0, y - g.upper)) / span;
    case GoalKind::Maximize: return std::max(0.0, g.upper - y) / span;
    case GoalKind::Minimize: return std::max(0.0, y - g.lower) / span;
    case GoalKind::Target: return std::abs(y - g.target) / span;
  }
  return 0.0;
}

bool Box::contains(const Eigen::VectorXd& x, double tol) const {
  for (long j = 0; j < x.size(); ++j) {
    const double s = tol * std::max(1.0, upper(j) - lower(j));
    if (x(j) < lower(j) - s || x(j) > upper(j) + s) return false;
  }
  return true;
}

Eigen::VectorXd Box::clamp(const Eigen::VectorXd& x) const { return x.cwiseMax(lower).cwiseMin(upper); }

DesirabilitySolution evaluate_desirability(const std::vector<ResponseGoal>& goals, const Eigen::VectorXd& x) {
  DesirabilitySolution s;
  s.x = x;
  double log_sum = 0, weight = 0;
  bool zero = false;
  for (const auto& g : goals) {
    const double y = g.predict(x);
    const double d = desirability(g.goal, y);
    s.responses.push_back(y);
    s.individual.push_back(d);
    s.shortfall += goal_shortfall(g.goal, y);
    if (g.goal.kind == GoalKind::None) continue;
    weight += g.goal.importance;
    if (d <= 0) zero = true;
    else log_sum += g.goal.importance * std::log(d);
  }
  s.desirability = zero || weight == 0 ? (weight == 0 ? 1.0 : 0.0) : std::exp(log_sum / weight);
  return s;
}

std::vector<Eigen::VectorXd> start_points(const Box& box, int n) {
  static const int primes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};
  const int k = box.dims();
  if (k > 16) throw std::invalid_argument("start_points: more than 16 dimensions");
  std::vector<Eigen::VectorXd> pts;
  pts.push_back(0.5 * (box.lower + box.upper));
  if (k <= 6)
    for (int c = 0; c < (1 << k); ++c) {
      Eigen::VectorXd p(k);
      for (int j = 0; j < k; ++j) p(j) = (c >> j) & 1 ? box.upper(j) : box.lower(j);
      pts.push_back(p);
    }
  for (int i = 1; i <= n; ++i) {
    Eigen::VectorXd p(k);
    for (int j = 0; j < k; ++j) {
      double f = 1, r = 0;
      for (int m = i; m > 0; m /= primes[j]) {
        f /= primes[j];
        r += f * (m % primes[j]);
      }
      p(j) = box.lower(j) + r * (box.upper(j) - box.lower(j));
    }
    pts.push_back(p);
  }
  return pts;
}

namespace {

// Compass search maximising `score` (a lexicographic pair) inside the box.
template <class Eval, class Better>
auto compass_search(Eval eval, Better better, const Box& box, Eigen::VectorXd x, const OptimizeOptions& o) {
  auto best = eval(x);
  Eigen::VectorXd step = 0.125 * (box.upper - box.lower);
  const Eigen::VectorXd min_step = o.tolerance * (box.upper - box.lower).cwiseMax(1e-300);
  for (int it = 0; it < o.max_iterations; ++it) {
    bool improved = false;
    for (int j = 0; j < box.dims() && !improved; ++j)
      for (int s : {1, -1}) {
        Eigen::VectorXd y = x;
        y(j) = std::clamp(y(j) + s * step(j), box.lower(j), box.upper(j));
        if (y(j) == x(j)) continue;
        auto cand = eval(y);
        if (better(cand, best)) {
          best = cand;
          x = y;
          improved = true;
          break;
        }
      }
    if (!improved) {
      step *= 0.5;
      if ((step.array() < min_step.array()).all()) break;
    }
  }
  return std::make_pair(x, best);
}

}  // namespace

std::vector<DesirabilitySolution> maximize_desirability(const std::vector<ResponseGoal>& goals, const Box& box,
                                                        const OptimizeOptions& o) {
  if (goals.empty()) throw std::invalid_argument("maximize_desirability: no goals");
  auto eval = [&](const Eigen::VectorXd& x) { return evaluate_desirability(goals, x); };
  auto better = [](const DesirabilitySolution& a, const DesirabilitySolution& b) {
    if (a.desirability > b.desirability + 1e-13) return true;
    if (a.desirability < b.desirability - 1e-13) return false;
    return a.shortfall < b.shortfall - 1e-15;
  };
  std::vector<DesirabilitySolution> found;
  const Eigen::VectorXd size = (box.upper - box.lower).cwiseMax(1e-300);
  for (const auto& x0 : start_points(box, o.starts)) {
    auto [x, s] = compass_search(eval, better, box, x0, o);
    bool dup = false;
    for (auto& f : found)
      if (((f.x - x).array() / size.array()).abs().maxCoeff() < o.distinct) {
        if (better(s, f)) f = s;
        dup = true;
        break;
      }
    if (!dup) found.push_back(s);
  }
  std::stable_sort(found.begin(), found.end(), better);
  return found;
}

Extremes function_extremes(const std::function<double(const Eigen::VectorXd&)>& f, const Box& box,
                           const OptimizeOptions& o) {
  Extremes e;
  e.min = INFINITY;
  e.max = -INFINITY;
  auto hi = [](double a, double b) { return a > b; };
  auto lo = [](double a, double b) { return a < b; };
  for (const auto& x0 : start_points(box, o.starts)) {
    auto [xa, va] = compass_search(f, hi, box, x0, o);
    if (va > e.max) { e.max = va; e.argmax = xa; }
    auto [xb, vb] = compass_search(f, lo, box, x0, o);
    if (vb < e.min) { e.min = vb; e.argmin = xb; }
  }
  return e;
}

}  // namespace granum::study
