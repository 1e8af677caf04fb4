#pragma once
// Response transforms of a surrogate, each a one-parameter family that passes through the identity at its "off"
// value, so that "is a transform missing?" becomes "is the strength away from off?" and can be tested like any
// other candidate (profile likelihood, likelihood ratio) instead of comparing unrelated fixed models.
//
//   tan_deg  (strength s, off 0): g_s(y) = (180/pi) tan(sqrt(s) y pi/180) / sqrt(s) for s > 0,
//            (180/pi) tanh(sqrt(-s) y pi/180) / sqrt(-s) for s < 0, and y at s = 0. s = 1 is tan(y deg) up to a
//            constant factor (which no least-squares fit sees). The family is smooth through s = 0
//            (g = y + s (pi/180)^2 y^3 / 3 + O(s^2)), which tan(theta y)/theta would not be (it is even in theta).
//   boxcox   (strength lambda, off 1): g(y) = (y^lambda - 1)/lambda, log y at lambda = 0; needs y > 0.
//            "log" and "sqrt" are this family with the named value 0 and 0.5: the trace estimates lambda and
//            reports whether the named value lies in its interval.
#include <string>

#include <Eigen/Core>

namespace granum::trace {

enum class TransformKind { Identity, TanDeg, BoxCox };

struct Transform {
  TransformKind kind = TransformKind::Identity;
  double strength = 0.0;  // s for TanDeg, lambda for BoxCox; unused for Identity

  static Transform identity() { return {}; }
  double off_value() const { return kind == TransformKind::BoxCox ? 1.0 : 0.0; }
  bool is_off() const { return kind == TransformKind::Identity || strength == off_value(); }

  double forward(double y) const;       // z = g(y); NaN outside the domain
  double inverse(double z) const;       // y = g^-1(z); NaN where z has no preimage
  double log_derivative(double y) const;  // log g'(y), the Jacobian term of the likelihood on the original scale

  Eigen::VectorXd forward(const Eigen::VectorXd& y) const;
  Eigen::VectorXd inverse(const Eigen::VectorXd& z) const;
  double log_jacobian(const Eigen::VectorXd& y) const;  // sum of log g'(y_i)
};

// Range of strengths over which the family is defined and monotone on the responses y (used by the profile
// search): tan_deg needs sqrt(s) max|y| < 90 deg; boxcox needs y > 0 (returns an empty range, lo > hi, otherwise).
struct StrengthRange {
  double lo = 0, hi = 0;
  bool empty() const { return !(lo < hi); }
};
StrengthRange strength_range(TransformKind kind, const Eigen::VectorXd& y);

}  // namespace granum::trace
