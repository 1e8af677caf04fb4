// Analytic drum wall (see granum/walls/drum_wall.hpp for the frame and the contact rules).
#include "granum/walls/drum_wall.hpp"

#include <cmath>

#include "granum/diagnostics.hpp"

namespace granum {

DrumWall::DrumWall(const DrumConfig& c) : c_(c) {
  if (!(c.inner_diameter > 0) || !(c.inner_length > 0))
    throw ConfigError(SourceLocation{}, "inner_diameter", "drum diameter and length must be positive");
  parts_ = {{"shell", c.shell_material}, {"base", c.base_material}, {"cover", c.cover_material}};
  const Real a = c.plate_angle_deg / kDegPerRad;
  axis_ = Vec3(0, std::sin(a), std::cos(a));
  // e1: the world -z direction projected onto the plane normal to the axis (the "bottom" of the drum), or x.
  Vec3 down = Vec3(0, 0, -1) - axis_.dot(Vec3(0, 0, -1)) * axis_;
  e1_ = down.norm() > 1e-9 ? down.normalized() : Vec3(1, 0, 0);
  e2_ = axis_.cross(e1_);
  radius_ = 0.5 * c.inner_diameter;
  omega_ = (c.clockwise ? -1.0 : 1.0) * c.rpm * 2.0 * kPi / 60.0;
}

DrumWall::~DrumWall() = default;

void DrumWall::set_time(Real t) { time_ = t; }

void DrumWall::find_candidates(const SphereArrays& sp, Real skin, std::vector<WallCandidate>& out) const {
  const std::size_t n = sp.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = sp.x[i] - c_.center;
    const Real s = d.dot(axis_);
    const Real rho = (d - s * axis_).norm();
    const Real cut = sp.radius[i] + skin;
    const auto id = static_cast<Index>(i);
    if (radius_ - rho < cut && s > -cut && s < c_.inner_length + cut) out.push_back({id, 0});
    if (s < cut && rho < radius_ + cut) out.push_back({id, 1});
    if (c_.inner_length - s < cut && rho < radius_ + cut) out.push_back({id, 2});
  }
}

void DrumWall::evaluate(const SphereArrays& sp, std::span<const WallCandidate> cand,
                        std::span<WallContactGeom> out) const {
  const bool spinning = omega_ != 0 && time_ > c_.start_time;
  const Real reach = contact_reach();  // a gap below it counts (overlap = -gap), for models that act across one
  const Vec3 w = spinning ? Vec3(omega_ * axis_) : Vec3::Zero();
  for (std::size_t k = 0; k < cand.size(); ++k) {
    WallContactGeom& g = out[k];
    g.touching = false;
    const Index i = cand[k].sphere;
    const Real r = sp.radius[static_cast<std::size_t>(i)];
    const Vec3 x = sp.x[static_cast<std::size_t>(i)];
    const Vec3 d = x - c_.center;
    const Real s = d.dot(axis_);
    const Vec3 radial = d - s * axis_;
    const Real rho = radial.norm();
    g.part = cand[k].feature;
    g.feature_key = cand[k].feature;
    switch (cand[k].feature) {
      case 0: {  // shell
        const Real ov = rho + r - radius_;
        if (ov > -reach && s > 0 && s < c_.inner_length && rho > 0) {
          const Vec3 u = radial / rho;
          g.touching = true;
          g.overlap = ov;
          g.n = -u;
          g.point = c_.center + s * axis_ + radius_ * u;
        }
        break;
      }
      case 1: {  // base, normal +a
        const Real ov = r - s;
        if (ov > -reach && rho < radius_ && s > -r) {
          g.touching = true;
          g.overlap = ov;
          g.n = axis_;
          g.point = x - s * axis_;
        }
        break;
      }
      case 2: {  // cover, normal -a
        const Real ov = r - (c_.inner_length - s);
        if (ov > -reach && rho < radius_ && c_.inner_length - s > -r) {
          g.touching = true;
          g.overlap = ov;
          g.n = -axis_;
          g.point = x + (c_.inner_length - s) * axis_;
        }
        break;
      }
      default: break;
    }
    if (g.touching) {
      const bool moves = g.part == 0 || c_.caps_rotate;
      g.wall_velocity = moves ? Vec3(w.cross(g.point - c_.center)) : Vec3::Zero();
    }
  }
}

Real DrumWall::clearance(const Vec3& x) const {
  const Vec3 d = x - c_.center;
  const Real s = d.dot(axis_);
  const Real rho = (d - s * axis_).norm();
  return std::min({radius_ - rho, s, c_.inner_length - s});
}

WallMesh DrumWall::mesh() const {
  WallMesh m;
  const int ns = std::max(8, c_.mesh_segments);
  const Real phi0 = (time_ > c_.start_time ? omega_ * (time_ - c_.start_time) : 0.0);
  auto ring = [&](Real s, Real r, int j) {
    const Real phi = phi0 + 2.0 * kPi * j / ns;
    return Vec3(c_.center + s * axis_ + r * (std::cos(phi) * e1_ + std::sin(phi) * e2_));
  };
  // shell: two rings
  for (int j = 0; j < ns; ++j) {
    m.vertices.push_back(ring(0, radius_, j));
    m.vertices.push_back(ring(c_.inner_length, radius_, j));
  }
  for (int j = 0; j < ns; ++j) {
    const Index a = 2 * j, b = 2 * j + 1, c = 2 * ((j + 1) % ns), d = 2 * ((j + 1) % ns) + 1;
    m.triangles.push_back({a, c, b});
    m.triangles.push_back({b, c, d});
    m.part.push_back(0);
    m.part.push_back(0);
  }
  // caps: fans around their centres
  const Index cb = static_cast<Index>(m.vertices.size());
  m.vertices.push_back(c_.center);
  const Index cc = static_cast<Index>(m.vertices.size());
  m.vertices.push_back(c_.center + c_.inner_length * axis_);
  for (int j = 0; j < ns; ++j) {
    const Index a = 2 * j, c = 2 * ((j + 1) % ns);
    m.triangles.push_back({cb, c, a});
    m.part.push_back(1);
    m.triangles.push_back({cc, a + 1, c + 1});
    m.part.push_back(2);
  }
  return m;
}

Wall::Frame DrumWall::frame() const {
  Frame f;
  f.origin = c_.center;
  f.axis = axis_;
  f.radius = radius_;
  f.length = c_.inner_length;
  return f;
}

Vec3 DrumWall::angular_velocity() const {
  return (omega_ != 0 && time_ > c_.start_time) ? Vec3(omega_ * axis_) : Vec3::Zero();
}

}  // namespace granum
