// Response transform families (see transform.hpp for the definitions and why they are parametrised this way).
#include "granum/trace/transform.hpp"

#include <cmath>
#include <limits>

#include "granum/core/types.hpp"

namespace granum::trace {

namespace {
constexpr double kDeg = M_PI / 180.0;
// Below this |strength| the series expansion is used: it avoids 0/0 and loses nothing (the next term is O(s^2)).
constexpr double kSmall = 1e-7;
}  // namespace

double Transform::forward(double y) const {
  switch (kind) {
    case TransformKind::Identity: return y;
    case TransformKind::TanDeg: {
      const double s = strength;
      if (std::abs(s) < kSmall) return y + s * kDeg * kDeg * y * y * y / 3.0;
      const double r = std::sqrt(std::abs(s));
      const double a = r * y * kDeg;
      if (s > 0) {
        if (std::abs(a) >= M_PI / 2) return kNaN;
        return std::tan(a) / (r * kDeg);
      }
      return std::tanh(a) / (r * kDeg);
    }
    case TransformKind::BoxCox: {
      if (!(y > 0)) return kNaN;
      const double l = strength;
      if (std::abs(l) < kSmall) return std::log(y) + 0.5 * l * std::log(y) * std::log(y);
      return (std::pow(y, l) - 1.0) / l;
    }
  }
  return kNaN;
}

double Transform::inverse(double z) const {
  switch (kind) {
    case TransformKind::Identity: return z;
    case TransformKind::TanDeg: {
      const double s = strength;
      if (std::abs(s) < kSmall) return z - s * kDeg * kDeg * z * z * z / 3.0;
      const double r = std::sqrt(std::abs(s));
      const double b = z * r * kDeg;
      if (s > 0) return std::atan(b) / (r * kDeg);
      if (std::abs(b) >= 1.0) return kNaN;
      return std::atanh(b) / (r * kDeg);
    }
    case TransformKind::BoxCox: {
      const double l = strength;
      if (std::abs(l) < kSmall) return std::exp(z);
      const double base = l * z + 1.0;
      if (!(base > 0)) return kNaN;
      return std::pow(base, 1.0 / l);
    }
  }
  return kNaN;
}

double Transform::log_derivative(double y) const {
  switch (kind) {
    case TransformKind::Identity: return 0.0;
    case TransformKind::TanDeg: {
      const double s = strength;
      if (s == 0.0) return 0.0;
      const double a = std::sqrt(std::abs(s)) * y * kDeg;
      if (s > 0) {
        if (std::abs(a) >= M_PI / 2) return kNaN;
        return -2.0 * std::log(std::abs(std::cos(a)));  // g' = sec^2(a)
      }
      return -2.0 * std::log(std::cosh(a));              // g' = sech^2(a)
    }
    case TransformKind::BoxCox:
      if (!(y > 0)) return kNaN;
      return (strength - 1.0) * std::log(y);             // g' = y^(lambda - 1)
  }
  return kNaN;
}

Eigen::VectorXd Transform::forward(const Eigen::VectorXd& y) const {
  Eigen::VectorXd z(y.size());
  for (long i = 0; i < y.size(); ++i) z(i) = forward(y(i));
  return z;
}

Eigen::VectorXd Transform::inverse(const Eigen::VectorXd& z) const {
  Eigen::VectorXd y(z.size());
  for (long i = 0; i < z.size(); ++i) y(i) = inverse(z(i));
  return y;
}

double Transform::log_jacobian(const Eigen::VectorXd& y) const {
  double s = 0;
  for (long i = 0; i < y.size(); ++i) s += log_derivative(y(i));
  return s;
}

StrengthRange strength_range(TransformKind kind, const Eigen::VectorXd& y) {
  switch (kind) {
    case TransformKind::Identity: return {0, 0};
    case TransformKind::TanDeg: {
      const double ymax = y.size() ? y.cwiseAbs().maxCoeff() : 0.0;
      if (!(ymax > 0)) return {0, 0};
      // Stay clear of the pole at 90 deg: near it g explodes and any fit is meaningless.
      const double hi = 0.98 * (90.0 / ymax) * (90.0 / ymax);
      return {-hi, hi};
    }
    case TransformKind::BoxCox:
      if (y.size() == 0 || !(y.minCoeff() > 0)) return {1, 0};
      return {-3.0, 4.0};
  }
  return {0, 0};
}

}  // namespace granum::trace
