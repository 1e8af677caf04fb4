#include "granum/api/motion.hpp"

#include <Eigen/Geometry>

namespace granum {

Quat Motion::rotation(Real t) const {
  if (type != Type::rotation) return Quat::Identity();
  return Quat(Eigen::AngleAxis<Real>(omega * moving_time(t), axis));
}

Vec3 Motion::apply(const Vec3& p0, Real t) const {
  switch (type) {
    case Type::none: return p0;
    case Type::rotation: return center + rotation(t) * (p0 - center);
    case Type::translation: return p0 + velocity * moving_time(t);
  }
  return p0;
}

Vec3 Motion::apply_direction(const Vec3& d0, Real t) const {
  return type == Type::rotation ? Vec3(rotation(t) * d0) : d0;
}

Vec3 Motion::inverse(const Vec3& p, Real t) const {
  switch (type) {
    case Type::none: return p;
    case Type::rotation: return center + rotation(t).conjugate() * (p - center);
    case Type::translation: return p - velocity * moving_time(t);
  }
  return p;
}

Vec3 Motion::velocity_at(const Vec3& p, Real t) const {
  if (!moving(t)) return Vec3::Zero();
  if (type == Type::rotation) return (omega * axis).cross(p - center);
  return velocity;
}

Vec3 Motion::angular_velocity(Real t) const {
  return (type == Type::rotation && moving(t)) ? Vec3(omega * axis) : Vec3::Zero();
}

}  // namespace granum
