// Highest-density region of two parameters on a grid, and the solution set of a condition with its thickness.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "granum/study/distributions.hpp"
#include "granum/study/iso_line.hpp"
#include "granum/uncertainty/posterior.hpp"

namespace granum::uncertainty {

double HdrGrid::at(double x, double y) const {
  const long n = xs.size(), m = ys.size();
  if (n < 2 || m < 2) return 0.0;
  const double dx = xs(1) - xs(0), dy = ys(1) - ys(0);
  // Half a cell beyond the outer nodes belongs to the grid (nodes are cell centres): clamp there.
  if (x < xs(0) - 0.5 * dx || x > xs(n - 1) + 0.5 * dx || y < ys(0) - 0.5 * dy || y > ys(m - 1) + 0.5 * dy) return 0.0;
  const double u = std::clamp((x - xs(0)) / dx, 0.0, static_cast<double>(n - 1));
  const double v = std::clamp((y - ys(0)) / dy, 0.0, static_cast<double>(m - 1));
  const long i = std::min<long>(static_cast<long>(u), n - 2), j = std::min<long>(static_cast<long>(v), m - 2);
  const double a = u - static_cast<double>(i), b = v - static_cast<double>(j);
  return (1 - a) * (1 - b) * density(i, j) + a * (1 - b) * density(i + 1, j) + (1 - a) * b * density(i, j + 1) +
         a * b * density(i + 1, j + 1);
}

namespace {

// 1-D Gaussian smoothing along the rows (axis 0) or columns (axis 1) of a grid, sigma in cells.
Eigen::MatrixXd smooth(const Eigen::MatrixXd& g, double sigma, int axis) {
  const int half = std::max(1, static_cast<int>(std::ceil(3 * sigma)));
  std::vector<double> k(static_cast<std::size_t>(2 * half + 1));
  for (int t = -half; t <= half; ++t) k[static_cast<std::size_t>(t + half)] = std::exp(-0.5 * t * t / (sigma * sigma));
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(g.rows(), g.cols());
  for (long i = 0; i < g.rows(); ++i)
    for (long j = 0; j < g.cols(); ++j) {
      double s = 0, w = 0;
      for (int t = -half; t <= half; ++t) {
        const long ii = axis == 0 ? i + t : i, jj = axis == 1 ? j + t : j;
        if (ii < 0 || jj < 0 || ii >= g.rows() || jj >= g.cols()) continue;  // no mass leaks out of the box
        s += k[static_cast<std::size_t>(t + half)] * g(ii, jj);
        w += k[static_cast<std::size_t>(t + half)];
      }
      out(i, j) = s / w;
    }
  return out;
}

}  // namespace

HdrGrid hdr_grid(const CalibrationProblem& problem, const Eigen::MatrixXd& samples, int fx, int fy, int grid,
                 double level) {
  HdrGrid h;
  h.fx = fx;
  h.fy = fy;
  h.level = level;
  const Parameter& px = problem.parameters[static_cast<std::size_t>(fx)];
  const Parameter& py = problem.parameters[static_cast<std::size_t>(fy)];
  const int n = std::max(8, grid);
  h.xs.resize(n);
  h.ys.resize(n);
  for (int i = 0; i < n; ++i) {
    h.xs(i) = px.lower + (i + 0.5) / n * (px.upper - px.lower);
    h.ys(i) = py.lower + (i + 0.5) / n * (py.upper - py.lower);
  }
  h.density = Eigen::MatrixXd::Zero(n, n);
  h.exact = problem.dims() == 2;
  if (h.exact) {
    Eigen::MatrixXd lp(n, n);
    Eigen::VectorXd t(2);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        t(fx) = h.xs(i);
        t(fy) = h.ys(j);
        lp(i, j) = problem.log_posterior(t);
      }
    const double mx = lp.maxCoeff();
    h.density = (lp.array() - mx).exp().matrix();
  } else {
    // Histogram of the samples, smoothed with Scott's bandwidth (sd n^(-1/6) in two dimensions).
    for (long r = 0; r < samples.rows(); ++r) {
      const long i = std::clamp<long>(static_cast<long>((samples(r, fx) - px.lower) / (px.upper - px.lower) * n), 0, n - 1);
      const long j = std::clamp<long>(static_cast<long>((samples(r, fy) - py.lower) / (py.upper - py.lower) * n), 0, n - 1);
      h.density(i, j) += 1.0;
    }
    const double f = std::pow(static_cast<double>(samples.rows()), -1.0 / 6.0);
    auto sd = [&](int c) {
      const double m = samples.col(c).mean();
      return std::sqrt((samples.col(c).array() - m).square().sum() / static_cast<double>(samples.rows() - 1));
    };
    const double sx = std::max(0.7, sd(fx) * f / (px.upper - px.lower) * n);
    const double sy = std::max(0.7, sd(fy) * f / (py.upper - py.lower) * n);
    h.density = smooth(smooth(h.density, sx, 0), sy, 1);
  }
  const double total = h.density.sum();
  if (total > 0) h.density /= total;
  std::vector<double> v(h.density.data(), h.density.data() + h.density.size());
  std::sort(v.begin(), v.end(), std::greater<>());
  double cum = 0;
  std::size_t k = 0;
  for (; k < v.size(); ++k) {
    cum += v[k];
    if (cum >= level) break;
  }
  h.threshold = v[std::min(k, v.size() - 1)];
  h.area_fraction = static_cast<double>(std::min(k + 1, v.size())) / static_cast<double>(v.size());
  return h;
}

SolutionBand solution_band(const CalibrationProblem& problem, const LikelihoodTerm& term, const Eigen::VectorXd& base,
                           int fx, int fy, double level) {
  SolutionBand b;
  b.term = term.name;
  b.fx = fx;
  b.fy = fy;
  b.target = term.data.mean;
  const Parameter& px = problem.parameters[static_cast<std::size_t>(fx)];
  const Parameter& py = problem.parameters[static_cast<std::size_t>(fy)];
  auto theta = [&](const Eigen::Vector2d& p) {
    Eigen::VectorXd t = base;
    t(fx) = p(0);
    t(fy) = p(1);
    return t;
  };
  const study::Box box{Eigen::Vector2d(px.lower, py.lower), Eigen::Vector2d(px.upper, py.upper)};
  const study::IsoLine line = study::trace_iso_line([&](const Eigen::Vector2d& p) { return term.predict(theta(p)); }, box, b.target);
  if (line.empty()) return b;
  b.polylines = line.polylines;
  b.points = line.points;
  b.range_min = line.range_min;
  b.range_max = line.range_max;
  b.length = line.length();
  const double hx = 1e-6 * (px.upper - px.lower), hy = 1e-6 * (py.upper - py.lower);
  for (const auto& p : b.points) {
    const Eigen::Vector2d gx(hx, 0), gy(0, hy);
    const double dfx = (term.predict(theta(p + gx)) - term.predict(theta(p - gx))) / (2 * hx);
    const double dfy = (term.predict(theta(p + gy)) - term.predict(theta(p - gy))) / (2 * hy);
    double scale = 0, df = 0;
    term.noise(theta(p), scale, df);
    const double z = study::t_critical_two_sided(1 - level, std::min(df, 1e7));
    const double g = std::hypot(dfx, dfy);
    b.thickness.push_back(g > 0 ? 2 * z * scale / g : std::numeric_limits<double>::infinity());
  }
  std::vector<double> t = b.thickness;
  b.thickness_min = *std::min_element(t.begin(), t.end());
  b.thickness_max = *std::max_element(t.begin(), t.end());
  b.thickness_median = sample_quantile(t, 0.5);
  return b;
}

}  // namespace granum::uncertainty
