#pragma once
// The solution set of a calibration: all factor settings whose predicted response equals the target.
// For two factors it is an iso-line (contour) of the response surface, traced by marching squares on a fine
// grid with every crossing refined by bisection onto the line; for more factors a cloud of points projected
// onto the iso-surface.
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "granum/study/desirability.hpp"

namespace granum::study {

struct IsoLineOptions {
  int grid = 241;          // grid nodes per axis (marching squares)
  double spacing = 0.0;    // spacing of the returned points along the line; 0 = box diagonal / 60
};

struct IsoLine {
  double target = 0;
  std::vector<std::vector<Eigen::Vector2d>> polylines;  // dense, every vertex on the line (bisection-refined)
  std::vector<Eigen::Vector2d> points;                  // resampled along the polylines, end points included
  Eigen::Vector2d range_min = Eigen::Vector2d::Zero();  // min of each factor along the line
  Eigen::Vector2d range_max = Eigen::Vector2d::Zero();
  bool empty() const { return polylines.empty(); }
  double length() const;
};

using Function2 = std::function<double(const Eigen::Vector2d&)>;

IsoLine trace_iso_line(const Function2& f, const Box& box, double target, const IsoLineOptions& options = {});

// Point of the iso-line nearest to p (Euclidean in actual units); returns false when the line is empty.
bool nearest_on_iso_line(const IsoLine& line, const Eigen::Vector2d& p, Eigen::Vector2d& nearest, double& distance);

// k > 2: points on f(x) = target inside the box, from `starts` deterministic start points projected by
// Gauss-Newton (minimum-norm step) and kept when they converge inside the box.
std::vector<Eigen::VectorXd> iso_surface_points(const std::function<double(const Eigen::VectorXd&)>& f,
                                                const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& grad,
                                                const Box& box, double target, int starts = 200);

}  // namespace granum::study
