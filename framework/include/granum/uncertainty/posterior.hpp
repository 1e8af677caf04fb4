#pragma once
// Posterior of a calibration problem: MCMC samples with convergence diagnostics, marginal summaries and
// intervals, correlations, the 95 % highest-density region on a grid, and the solution set (target iso-line)
// with its thickness. Method and conventions: docs/uncertainty.md.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "granum/uncertainty/posterior_mcmc.hpp"
#include "granum/uncertainty/posterior_model.hpp"

namespace granum::uncertainty {

struct PosteriorOptions {
  McmcOptions mcmc;
  int grid = 121;            // highest-density grid nodes per axis
  int fx = 0, fy = 1;        // parameters on the HDR / plot axes
  double level = 0.95;       // credible level of intervals and the HDR
  int start_candidates = 40; // prior draws per chain; the best becomes the chain's start
  bool hdr = true;
};

struct ParameterSummary {
  std::string name;
  double mean = 0, sd = 0, median = 0, low = 0, high = 0;  // low/high: equal-tailed interval at `level`
  double prior_sd = 0, sd_ratio = 0;                       // posterior sd / prior sd
  double map = 0;
  double rhat = 0, ess = 0;
};

// Posterior density of two parameters on a grid: exact (quadrature of the unnormalised posterior) when the
// problem has two parameters, otherwise a smoothed 2-D histogram of the samples.
struct HdrGrid {
  int fx = 0, fy = 1;
  Eigen::VectorXd xs, ys;    // node coordinates
  Eigen::MatrixXd density;   // density(i, j) at (xs(i), ys(j)), normalised to sum 1 over the nodes
  double threshold = 0;      // density level whose superlevel set holds `level` of the mass
  double level = 0.95;
  bool exact = false;
  double area_fraction = 0;  // fraction of the plotted box inside the region
  // Bilinear interpolation of the density (0 outside the grid).
  double at(double x, double y) const;
};

struct PosteriorResult {
  std::vector<std::string> names;
  McmcResult mcmc;
  Eigen::MatrixXd samples;       // pooled kept draws
  Eigen::VectorXd log_posterior; // of each draw
  std::vector<ParameterSummary> parameters;
  Eigen::MatrixXd correlation;
  Eigen::MatrixXd covariance;
  Eigen::VectorXd map;
  double map_log_posterior = 0;
  double level = 0.95;
  std::optional<HdrGrid> hdr;
  std::vector<std::string> warnings;  // convergence (R-hat > 1.01, ESS < 400)
};

PosteriorResult sample_posterior(const CalibrationProblem& problem, const PosteriorOptions& options);

HdrGrid hdr_grid(const CalibrationProblem& problem, const Eigen::MatrixXd& samples, int fx, int fy, int grid,
                 double level);

// Equal-tailed quantile of a column (linear interpolation between order statistics).
double sample_quantile(std::vector<double> v, double q);
// The same of a column sorted in ascending order already (several quantiles of one column: sort it once).
double sorted_quantile(const std::vector<double>& sorted, double q);

// The solution set of one measured condition over two parameters (others held at `base`): the iso-line
// f(theta) = measured mean and, at each point, the width of the band |ybar - f| <= z * scale(theta) measured
// across the line (2 z scale / |grad f|), z = the two-sided `level` quantile of the term's t.
struct SolutionBand {
  std::string term;
  int fx = 0, fy = 1;
  double target = 0;
  std::vector<Eigen::Vector2d> points;
  std::vector<double> thickness;  // per point, in parameter units (across the line)
  Eigen::Vector2d range_min = Eigen::Vector2d::Zero(), range_max = Eigen::Vector2d::Zero();
  double length = 0;
  double thickness_min = 0, thickness_median = 0, thickness_max = 0;
  std::vector<std::vector<Eigen::Vector2d>> polylines;
  bool empty() const { return points.empty(); }
};
SolutionBand solution_band(const CalibrationProblem& problem, const LikelihoodTerm& term, const Eigen::VectorXd& base,
                           int fx, int fy, double level = 0.95);

// Bounded maximisation by compass search from a start point; coordinates with free(j) == false stay fixed.
Eigen::VectorXd maximize_in_box(const std::function<double(const Eigen::VectorXd&)>& f, Eigen::VectorXd x,
                                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                                const std::vector<bool>& free, double tolerance = 1e-7);

}  // namespace granum::uncertainty
