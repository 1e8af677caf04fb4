// Standard designs of experiments. Rows are generated in the standard order used by Montgomery's tables and by
// Design-Expert, so that "std_order" in a results table means the same thing as in the textbook.
#include "granum/study/design.hpp"

#include <cmath>
#include <numeric>
#include <stdexcept>

#include <fmt/format.h>

#include "granum/study/random.hpp"

namespace granum::study {

std::vector<std::string> default_factor_names(int k) {
  std::vector<std::string> names;
  char c = 'A';
  while (static_cast<int>(names.size()) < k) {
    if (c == 'I') { ++c; continue; }
    if (c > 'Z') throw std::invalid_argument("more than 25 factors need explicit names");
    names.emplace_back(1, c++);
  }
  return names;
}

namespace {

void number_rows(Design& d) {
  d.std_order.resize(d.runs());
  std::iota(d.std_order.begin(), d.std_order.end(), 1);
  d.run_order = d.std_order;
}

// Yates order: row r, factor j is -1 when bit j of r is 0 (A = bit 0 changes fastest).
Eigen::MatrixXd yates(int k) {
  const int n = 1 << k;
  Eigen::MatrixXd m(n, k);
  for (int r = 0; r < n; ++r)
    for (int j = 0; j < k; ++j) m(r, j) = (r >> j) & 1 ? 1.0 : -1.0;
  return m;
}

}  // namespace

Design full_factorial_2level(int k) {
  if (k < 1 || k > 20) throw std::invalid_argument("full_factorial_2level: k must be in 1..20");
  Design d;
  d.factors = default_factor_names(k);
  d.coded = yates(k);
  d.type.assign(d.runs(), PointType::Factorial);
  number_rows(d);
  return d;
}

Design full_factorial(const std::vector<int>& levels) {
  const int k = static_cast<int>(levels.size());
  if (k < 1) throw std::invalid_argument("full_factorial: no factors");
  long n = 1;
  for (int l : levels) {
    if (l < 2) throw std::invalid_argument("full_factorial: every factor needs at least 2 levels");
    n *= l;
    if (n > 10'000'000) throw std::invalid_argument("full_factorial: too many runs");
  }
  Design d;
  d.factors = default_factor_names(k);
  d.coded.resize(n, k);
  for (long r = 0; r < n; ++r) {
    long rest = r;
    for (int j = 0; j < k; ++j) {
      const int idx = static_cast<int>(rest % levels[j]);
      rest /= levels[j];
      d.coded(r, j) = -1.0 + 2.0 * idx / (levels[j] - 1);
    }
  }
  d.type.assign(d.runs(), PointType::Factorial);
  number_rows(d);
  return d;
}

Design fractional_factorial(int k, const std::vector<std::string>& generators) {
  const int p = static_cast<int>(generators.size());
  const int base = k - p;
  if (base < 1) throw std::invalid_argument("fractional_factorial: k - p must be at least 1");
  Design d = full_factorial_2level(base);
  d.factors = default_factor_names(k);
  Eigen::MatrixXd m(d.runs(), k);
  m.leftCols(base) = d.coded;
  for (int g = 0; g < p; ++g) {
    // Generator "D=ABC": the left side must be the next factor, the right side a signed word of base factors.
    std::string gen;
    for (char c : generators[g])
      if (c != ' ') gen += c;
    const auto eq = gen.find('=');
    const std::string expect = d.factors[base + g];
    if (eq == std::string::npos || gen.substr(0, eq) != expect)
      throw std::invalid_argument(fmt::format("generator '{}' must define factor {} (like {}=AB...)",
                                              generators[g], expect, expect));
    std::string word = gen.substr(eq + 1);
    double sign = 1.0;
    if (!word.empty() && (word[0] == '-' || word[0] == '+')) {
      sign = word[0] == '-' ? -1.0 : 1.0;
      word.erase(0, 1);
    }
    if (word.empty()) throw std::invalid_argument(fmt::format("generator '{}' has an empty word", generators[g]));
    Eigen::VectorXd col = Eigen::VectorXd::Constant(d.runs(), sign);
    for (char c : word) {
      int j = -1;
      for (int b = 0; b < base + g; ++b)
        if (d.factors[b] == std::string(1, c)) j = b;
      if (j < 0)
        throw std::invalid_argument(fmt::format("generator '{}': '{}' is not an earlier factor", generators[g], c));
      col = col.cwiseProduct(m.col(j));
    }
    m.col(base + g) = col;
  }
  d.coded = m;
  return d;
}

double ccd_alpha(int k, const CcdOptions& o) {
  switch (o.alpha_kind) {
    case AlphaKind::Rotatable: {
      const int fk = k - static_cast<int>(o.generators.size());
      return std::pow(std::pow(2.0, fk), 0.25);
    }
    case AlphaKind::FaceCentred: return 1.0;
    case AlphaKind::Custom:
      if (!(o.alpha > 0)) throw std::invalid_argument("central_composite: custom alpha must be > 0");
      return o.alpha;
  }
  return 1.0;
}

Design central_composite(int k, const CcdOptions& o) {
  if (k < 2) throw std::invalid_argument("central_composite: k must be at least 2");
  if (o.center_points < 0) throw std::invalid_argument("central_composite: negative number of centre points");
  const double a = ccd_alpha(k, o);
  Design core = o.generators.empty() ? full_factorial_2level(k) : fractional_factorial(k, o.generators);
  const int nf = static_cast<int>(core.runs());
  const int n = nf + 2 * k + o.center_points;
  Design d;
  d.factors = default_factor_names(k);
  d.coded = Eigen::MatrixXd::Zero(n, k);
  d.coded.topRows(nf) = core.coded;
  d.type.assign(nf, PointType::Factorial);
  for (int j = 0; j < k; ++j) {
    d.coded(nf + 2 * j, j) = -a;
    d.coded(nf + 2 * j + 1, j) = a;
    d.type.push_back(PointType::Axial);
    d.type.push_back(PointType::Axial);
  }
  for (int c = 0; c < o.center_points; ++c) d.type.push_back(PointType::Center);
  number_rows(d);
  return d;
}

Design box_behnken(int k, int center_points) {
  // For k = 3, 4, 5 the Box-Behnken (1960) design is the set of 2^2 factorials on all factor pairs; k = 6, 7 use
  // incomplete block arrangements that are not implemented here.
  if (k < 3 || k > 5) throw std::invalid_argument("box_behnken: implemented for k = 3..5");
  if (center_points < 0) throw std::invalid_argument("box_behnken: negative number of centre points");
  Design d;
  d.factors = default_factor_names(k);
  const int pairs = k * (k - 1) / 2;
  const int n = 4 * pairs + center_points;
  d.coded = Eigen::MatrixXd::Zero(n, k);
  int r = 0;
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j)
      for (int s = 0; s < 4; ++s, ++r) {
        d.coded(r, i) = s & 1 ? 1.0 : -1.0;
        d.coded(r, j) = s & 2 ? 1.0 : -1.0;
        d.type.push_back(PointType::Edge);
      }
  for (int c = 0; c < center_points; ++c) d.type.push_back(PointType::Center);
  number_rows(d);
  return d;
}

Design latin_hypercube(int n, int k, std::uint64_t seed) {
  if (n < 1 || k < 1) throw std::invalid_argument("latin_hypercube: n and k must be positive");
  std::mt19937_64 rng(seed);
  Design d;
  d.factors = default_factor_names(k);
  d.coded.resize(n, k);
  for (int j = 0; j < k; ++j) {
    std::vector<int> perm(n);
    std::iota(perm.begin(), perm.end(), 0);
    shuffle(perm, rng);
    for (int r = 0; r < n; ++r) d.coded(r, j) = -1.0 + 2.0 * (perm[r] + uniform01(rng)) / n;
  }
  d.type.assign(n, PointType::Space);
  number_rows(d);
  return d;
}

void randomize_run_order(Design& d, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<int> order(d.runs());
  std::iota(order.begin(), order.end(), 1);
  shuffle(order, rng);
  d.run_order = order;
}

Eigen::MatrixXd in_run_order(const Design& d) {
  Eigen::MatrixXd m(d.coded.rows(), d.coded.cols());
  for (std::size_t r = 0; r < d.runs(); ++r) m.row(d.run_order[r] - 1) = d.coded.row(static_cast<long>(r));
  return m;
}

Eigen::MatrixXd coded_to_actual(const Eigen::MatrixXd& coded, const std::vector<double>& low,
                                const std::vector<double>& high) {
  if (static_cast<long>(low.size()) != coded.cols() || static_cast<long>(high.size()) != coded.cols())
    throw std::invalid_argument("coded_to_actual: one low/high pair per factor is needed");
  Eigen::MatrixXd a(coded.rows(), coded.cols());
  for (long j = 0; j < coded.cols(); ++j) {
    const double mid = 0.5 * (low[j] + high[j]), half = 0.5 * (high[j] - low[j]);
    a.col(j) = (coded.col(j).array() * half + mid).matrix();
  }
  return a;
}

}  // namespace granum::study
