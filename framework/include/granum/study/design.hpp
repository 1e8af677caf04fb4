#pragma once
// Designs of experiments in coded units (factorial points at ±1), in standard order as tabulated by Montgomery
// ("Design and Analysis of Experiments") and Design-Expert: factor A changes fastest in the factorial part.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace granum::study {

enum class PointType { Factorial, Axial, Center, Edge, Space };

struct Design {
  std::vector<std::string> factors;  // factor names, one per column
  Eigen::MatrixXd coded;             // runs × factors, coded units
  std::vector<PointType> type;       // per run
  std::vector<int> std_order;        // 1-based standard order of each row (rows are stored in standard order)
  std::vector<int> run_order;        // 1-based run order (= std_order until randomised)
  std::size_t runs() const { return static_cast<std::size_t>(coded.rows()); }
};

// Default factor names A, B, C, ... (skipping I, which Design-Expert reserves for the intercept).
std::vector<std::string> default_factor_names(int k);

enum class AlphaKind { Rotatable, FaceCentred, Custom };
struct CcdOptions {
  AlphaKind alpha_kind = AlphaKind::Rotatable;  // rotatable: alpha = (2^(k-p))^(1/4)
  double alpha = 0.0;                            // used when alpha_kind == Custom
  int center_points = 5;
  std::vector<std::string> generators;           // optional fractional factorial core ("E=ABCD")
};
// Central composite: 2^k (or 2^(k-p)) factorial core, 2k axial points (-a A, +a A, -a B, ...), centre points.
Design central_composite(int k, const CcdOptions& options = {});
double ccd_alpha(int k, const CcdOptions& options);

// 2-level full factorial 2^k in standard (Yates) order, coded ±1.
Design full_factorial_2level(int k);
// General full factorial: factor i has levels[i] equally spaced coded levels in [-1, 1]; first factor fastest.
Design full_factorial(const std::vector<int>& levels);
// 2^(k-p) fractional factorial: the first k-p factors form a full factorial, each generator defines one more
// factor as a signed product, e.g. {"D=ABC"} or {"E=-ABD"}. Throws std::invalid_argument on bad generators.
Design fractional_factorial(int k, const std::vector<std::string>& generators);
// Box-Behnken for k = 3..5: a 2^2 factorial on every pair of factors with the others at 0, plus centre points.
Design box_behnken(int k, int center_points = 3);
// Latin hypercube with n runs on [-1, 1]^k: every factor hits each of n equal strata once. Deterministic for a
// given seed on every platform (own 53-bit uniform and Fisher-Yates, not std:: distributions).
Design latin_hypercube(int n, int k, std::uint64_t seed);

// Randomises the run order (seeded, deterministic); the rows stay in standard order, run_order gets a permutation.
void randomize_run_order(Design& design, std::uint64_t seed);
// Rows of `design` sorted by run order (what a lab sheet prints).
Eigen::MatrixXd in_run_order(const Design& design);

// Maps coded to actual values with the factorial levels: coded -1 -> low[i], +1 -> high[i] (axial points fall
// outside [low, high] when alpha > 1).
Eigen::MatrixXd coded_to_actual(const Eigen::MatrixXd& coded, const std::vector<double>& low,
                                const std::vector<double>& high);

}  // namespace granum::study
