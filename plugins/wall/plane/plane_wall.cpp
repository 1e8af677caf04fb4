// Plane wall, infinite or a finite rectangle, with optional rigid motion.
#include "granum/walls/plane_wall.hpp"

#include <cmath>
#include <limits>

#include "granum/diagnostics.hpp"

namespace granum {

PlaneWall::PlaneWall(const PlaneConfig& c) : c_(c) {
  if (!(c.normal.norm() > 0)) throw ConfigError(SourceLocation{}, "normal", "plane normal must be non-zero");
  c_.normal = c.normal.normalized();
  Vec3 u = c.u_axis - c.u_axis.dot(c_.normal) * c_.normal;
  if (u.norm() < 1e-12) {
    u = std::abs(c_.normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    u -= u.dot(c_.normal) * c_.normal;
  }
  u0_ = u.normalized();
  v0_ = c_.normal.cross(u0_);
  if ((c.half_u > 0) != (c.half_v > 0))
    throw ConfigError(SourceLocation{}, "half_size", "a finite plane needs both half sizes > 0");
  if (c.motion.type == Motion::Type::rotation && !finite())
    throw ConfigError(SourceLocation{}, "motion", "a rotating plane must be finite (give its half sizes)");
  parts_ = {{"plane", c.material}};
  set_time(0);
}

PlaneWall::~PlaneWall() = default;

void PlaneWall::set_time(Real t) {
  time_ = t;
  p_ = c_.motion.apply(c_.point, t);
  n_ = c_.motion.apply_direction(c_.normal, t);
  u_ = c_.motion.apply_direction(u0_, t);
  v_ = c_.motion.apply_direction(v0_, t);
}

Vec3 PlaneWall::closest(const Vec3& x) const {
  const Vec3 d = x - p_;
  if (!finite()) return x - d.dot(n_) * n_;
  const Real a = std::clamp(d.dot(u_), -c_.half_u, c_.half_u);
  const Real b = std::clamp(d.dot(v_), -c_.half_v, c_.half_v);
  return p_ + a * u_ + b * v_;
}

void PlaneWall::find_candidates(const SphereArrays& sp, Real skin, std::vector<WallCandidate>& out) const {
  for (std::size_t i = 0; i < sp.size(); ++i) {
    const Real r = sp.radius[i];
    const Vec3 cp = closest(sp.x[i]);
    const Real dn = (sp.x[i] - p_).dot(n_);
    if (dn > -r && (sp.x[i] - cp).norm() < r + skin) out.push_back({static_cast<Index>(i), 0});
  }
}

void PlaneWall::evaluate(const SphereArrays& sp, std::span<const WallCandidate> cand,
                         std::span<WallContactGeom> out) const {
  for (std::size_t k = 0; k < cand.size(); ++k) {
    WallContactGeom& g = out[k];
    g.touching = false;
    const std::size_t i = static_cast<std::size_t>(cand[k].sphere);
    const Vec3& x = sp.x[i];
    const Real r = sp.radius[i];
    const Real dn = (x - p_).dot(n_);
    if (dn <= -r) continue;
    const Vec3 cp = closest(x);
    const Vec3 d = x - cp;
    const Real dist = d.norm();
    Real ov;
    Vec3 n;
    if (dist > 1e-12 * r && dn > 0) {
      ov = r - dist;
      n = d / dist;
    } else {  // centre on or behind the plane face (inside the rectangle)
      ov = r - dn;
      n = n_;
    }
    if (ov <= -contact_reach()) continue;  // a gap below the contact reach counts (overlap = -gap)
    g.touching = true;
    g.overlap = ov;
    g.n = n;
    g.point = cp;
    g.part = 0;
    g.feature_key = 0;
    g.wall_velocity = c_.motion.velocity_at(cp, time_);
  }
}

Real PlaneWall::clearance(const Vec3& x) const {
  if (finite()) return std::numeric_limits<Real>::infinity();
  return (x - p_).dot(n_);
}

WallMesh PlaneWall::mesh() const {
  WallMesh m;
  const Real hu = finite() ? c_.half_u : 1.0, hv = finite() ? c_.half_v : 1.0;
  m.vertices = {p_ - hu * u_ - hv * v_, p_ + hu * u_ - hv * v_, p_ + hu * u_ + hv * v_, p_ - hu * u_ + hv * v_};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  m.part = {0, 0};
  return m;
}

Wall::Frame PlaneWall::frame() const {
  Frame f;
  f.origin = p_;
  f.axis = n_;
  return f;
}

Real PlaneWall::surface_speed_bound() const {
  const Motion& m = c_.motion;
  switch (m.type) {
    case Motion::Type::none: return 0;
    case Motion::Type::translation: return m.velocity.norm();
    case Motion::Type::rotation:
      return std::abs(m.omega) * ((p_ - m.center).norm() + std::hypot(c_.half_u, c_.half_v));
  }
  return 0;
}

}  // namespace granum
