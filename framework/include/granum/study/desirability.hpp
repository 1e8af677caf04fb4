#pragma once
// Derringer & Suich (1980) desirability functions and a bounded, deterministic multi-start maximiser of the
// overall desirability D = (prod d_i^r_i)^(1 / sum r_i) (r_i = importance, Design-Expert's 1..5 "+").
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace granum::study {

enum class GoalKind { Maximize, Minimize, Target, InRange, None };

struct Goal {
  GoalKind kind = GoalKind::Target;
  double lower = 0, upper = 0;  // limits: d = 0 outside (target, in range) or below/above them (max/min)
  double target = 0;
  double weight_lower = 1, weight_upper = 1;  // shape exponents s, t (maximize uses weight_lower)
  double importance = 3;
};

// Individual desirability in [0, 1].
double desirability(const Goal& goal, double y);
// How far y is from the set where d = 1, in units of (upper - lower); 0 there. Lets the optimiser move out of
// regions where d = 0 (flat) towards the goal instead of stalling.
double goal_shortfall(const Goal& goal, double y);

struct ResponseGoal {
  std::string name;
  std::function<double(const Eigen::VectorXd&)> predict;  // model in actual units
  Goal goal;
};

struct Box {
  Eigen::VectorXd lower, upper;
  int dims() const { return static_cast<int>(lower.size()); }
  bool contains(const Eigen::VectorXd& x, double tol = 1e-12) const;
  Eigen::VectorXd clamp(const Eigen::VectorXd& x) const;
};

struct DesirabilitySolution {
  Eigen::VectorXd x;
  std::vector<double> responses;
  std::vector<double> individual;  // d_i
  double desirability = 0;
  double shortfall = 0;            // sum of goal_shortfall (0 when every goal is fully met)
};

struct OptimizeOptions {
  int starts = 50;          // Halton start points (deterministic) plus the box centre and corners
  int max_iterations = 4000;
  double tolerance = 1e-10; // final pattern-search step, relative to the box size
  double distinct = 0.02;   // solutions closer than this (relative to the box) are merged
};

// Maximises D over the box from many deterministic starts by compass (pattern) search on (D, -shortfall), and
// returns the distinct solutions, best first.
std::vector<DesirabilitySolution> maximize_desirability(const std::vector<ResponseGoal>& goals, const Box& box,
                                                        const OptimizeOptions& options = {});

// Overall desirability of a point.
DesirabilitySolution evaluate_desirability(const std::vector<ResponseGoal>& goals, const Eigen::VectorXd& x);

// Global minimum and maximum of a function over a box (multi-start pattern search): used to tell a user that a
// target is out of reach and what the closest achievable value is.
struct Extremes {
  double min = 0, max = 0;
  Eigen::VectorXd argmin, argmax;
};
Extremes function_extremes(const std::function<double(const Eigen::VectorXd&)>& f, const Box& box,
                           const OptimizeOptions& options = {});

// Deterministic, low-discrepancy start points in the box (Halton sequence, bases 2, 3, 5, ...), plus centre and
// corners (corners only for up to 6 dimensions).
std::vector<Eigen::VectorXd> start_points(const Box& box, int n);

}  // namespace granum::study
