#pragma once
// Study plots as SVG strings: contour of a fitted surface with the target iso-line (paper Figs. 8-9),
// predicted vs actual, and residuals vs run order.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granum/study/desirability.hpp"
#include "granum/study/response_model.hpp"
#include "granum/study/response_surface.hpp"

namespace granum::study {

struct ContourOptions {
  int fx = 0, fy = 1;                 // factor indices on the axes
  Eigen::VectorXd fixed;              // values of all factors (others are held there); empty = coding centres
  std::vector<double> targets;        // iso-lines drawn thick in red
  int levels = 10;                    // number of thin contour levels
  Eigen::MatrixXd points;             // design points (n × k, actual units) drawn as dots; may be empty
  std::vector<Eigen::Vector2d> marks; // points drawn as crosses (e.g. the optimum)
};

std::string contour_svg(const ResponseModel& model, const Box& box, const ContourOptions& options);
std::string predicted_vs_actual_svg(const ResponseSurfaceFit& fit);
std::string residuals_vs_run_svg(const ResponseSurfaceFit& fit);

}  // namespace granum::study
