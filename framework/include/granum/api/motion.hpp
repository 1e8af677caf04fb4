#pragma once
// Rigid wall motion shared by the plane and STL walls (and the drum's spin): none, rotation about an axis through
// a centre at a constant rate, or translation at a constant velocity, starting at `start_time` (at rest before).
// TOML: motion = {type = "rotation", rpm = 5, axis = [0, 1, 0], center = [0, 0, 0], start_time = 0.5}
//       motion = {type = "translation", velocity = [0, 0, -0.1]}
// `angular_velocity` (rad/s) may replace rpm; the sense is right-handed about `axis` (negative rates reverse it).
#include "granum/core/types.hpp"
#include "granum/export.hpp"
#include "granum/params.hpp"

namespace granum {

struct Motion {
  enum class Type { none, rotation, translation };
  Type type = Type::none;
  Vec3 axis = Vec3::UnitZ();     // unit
  Vec3 center = Vec3::Zero();
  Real omega = 0;                // rad/s about axis (right-handed)
  Vec3 velocity = Vec3::Zero();  // m/s
  Real start_time = 0;           // s

  Real moving_time(Real t) const { return t > start_time ? t - start_time : 0.0; }
  bool moving(Real t) const { return type != Type::none && t > start_time; }
  // Rotation part of the pose at t (identity for translation / none).
  Quat rotation(Real t) const;
  // World position at t of the wall point that was at p0 at t = 0.
  Vec3 apply(const Vec3& p0, Real t) const;
  // Rotated direction.
  Vec3 apply_direction(const Vec3& d0, Real t) const;
  // Inverse of apply: the t = 0 position of the wall point now at p.
  Vec3 inverse(const Vec3& p, Real t) const;
  // Velocity at t of the wall's material point at world position p (zero before start_time).
  Vec3 velocity_at(const Vec3& p, Real t) const;
  Vec3 angular_velocity(Real t) const;
};

// Schema of the nested `motion` table (so every wall plugin declares it identically) and its reader.
GRANUM_API ParamSpec motion_param_spec();
GRANUM_API Motion parse_motion(const ParamTable& motion_table);

}  // namespace granum
