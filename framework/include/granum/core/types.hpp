#pragma once
// Basic numeric types shared by every module. SI units everywhere inside Granum.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <limits>

namespace granum {

using Real = double;
using Vec3 = Eigen::Matrix<Real, 3, 1>;
using Mat3 = Eigen::Matrix<Real, 3, 3>;
using Quat = Eigen::Quaternion<Real>;
using Index = std::int32_t;

inline constexpr Real kPi = 3.14159265358979323846;
inline constexpr Real kDegPerRad = 180.0 / kPi;
inline constexpr Real kNaN = std::numeric_limits<Real>::quiet_NaN();  // "no value" in statistics results

}  // namespace granum
