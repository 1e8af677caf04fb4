#pragma once
// Study plots as SVG strings: contour of a fitted surface with the target iso-line and a labelled colour bar
// (paper Figs. 8-9), predicted vs actual, residuals vs run order, and bar charts with a value axis (Pareto chart
// of the coefficients' t values, group means of a one-way ANOVA).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granum/study/desirability.hpp"
#include "granum/study/oneway_anova.hpp"
#include "granum/study/response_model.hpp"
#include "granum/study/response_surface.hpp"

namespace granum::study {

// A chosen point (e.g. `study optimize --point`, a published optimum) drawn as a ringed dot with a label.
struct LabelledPoint {
  Eigen::Vector2d xy;  // actual units of the two axis factors
  std::string label;   // empty: "A = 0.15, B = 0.36" from the axis factors' names
};

struct ContourOptions {
  int fx = 0, fy = 1;                 // factor indices on the axes
  Eigen::VectorXd fixed;              // values of all factors (others are held there); empty = coding centres
  std::vector<double> targets;        // iso-lines drawn thick in red (and marked on the colour bar)
  int levels = 10;                    // number of thin contour levels (also the colour bar's ticks)
  Eigen::MatrixXd points;             // design points (n × k, actual units) drawn as dots; may be empty
  std::vector<Eigen::Vector2d> marks; // points drawn as crosses (e.g. the optimum)
  std::string marks_label;            // what the crosses are, for the legend; empty = no legend entry
  std::vector<LabelledPoint> reference;  // points drawn as a ringed dot with their label
  std::string unit;                   // unit of the response on the colour bar; empty: from a "_deg"-style name suffix
};

std::string contour_svg(const ResponseModel& model, const Box& box, const ContourOptions& options);
std::string predicted_vs_actual_svg(const ResponseSurfaceFit& fit);
std::string residuals_vs_run_svg(const ResponseSurfaceFit& fit);

// Unit at the end of a response name ("aor_deg" -> "deg", "mean(rep1_deg,rep2_deg)" -> "deg"); empty when the
// last "_word" is not a unit Granum writes in its column names.
std::string unit_from_name(const std::string& name);

// Vertical bars from zero with a value axis (ticks from a nice value at or below the smallest bar to one at or
// above the largest, and a label) and one label per bar.
struct BarChart {
  std::string title;
  std::string value_label;              // the value axis: what and in which unit
  std::vector<std::string> categories;  // one per bar
  std::vector<double> values;           // one per bar
  std::vector<double> errors;           // ± half-widths drawn as error bars; empty = none
  std::vector<std::string> colours;     // one per bar; empty = all steel blue
  double reference = 0;                 // a dashed red line across the chart, e.g. a critical value ...
  bool has_reference = false;           // ... drawn only when set
  std::string reference_label;
  std::string note;                     // one line under the chart (e.g. what the colours mean)
};

std::string bar_chart_svg(const BarChart& chart);
// Pareto chart of the fit's terms: |t| of each coded coefficient, largest first (orange: positive, blue:
// negative), with the two-sided t critical value at alpha on the residual degrees of freedom.
std::string effects_bar_svg(const ResponseSurfaceFit& fit, double alpha = 0.05);
// Group means of a one-way ANOVA with their confidence intervals from the pooled within-group variance.
std::string group_means_svg(const OneWayAnova& anova, const std::string& response, const std::string& title = "",
                            double level = 0.95);

}  // namespace granum::study
