// Mass/bulk density inside a cylindrical vessel, with exact in/out classification and column integration for
// bodies cut by the vessel boundary (method in mass_check.hpp).
#include "granum/analysis/mass_check.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

namespace granum {
namespace {

struct Local {
  Vec3 eu, ev, a;
};

Local local_axes(const CylindricalVessel& v) {
  if (!(v.axis.norm() > 0) || !(v.inner_radius > 0) || !(v.height > 0))
    throw std::invalid_argument("mass check: vessel needs a non-zero axis, radius > 0 and height > 0");
  Local l;
  l.a = v.axis.normalized();
  Eigen::Index k = 0;
  l.a.cwiseAbs().minCoeff(&k);
  l.eu = (Vec3::Unit(k) - Vec3::Unit(k).dot(l.a) * l.a).normalized();
  l.ev = l.a.cross(l.eu);
  return l;
}

Vec3 to_local(const Vec3& p, const CylindricalVessel& v, const Local& l) {
  const Vec3 d = p - v.base_centre;
  return Vec3(d.dot(l.eu), d.dot(l.ev), d.dot(l.a));
}

bool sphere_inside(const Vec3& q, Real r, const CylindricalVessel& v) {
  return std::hypot(q.x(), q.y()) + r <= v.inner_radius && q.z() - r >= 0 && q.z() + r <= v.height;
}
bool sphere_outside(const Vec3& q, Real r, const CylindricalVessel& v) {
  return std::hypot(q.x(), q.y()) - r >= v.inner_radius || q.z() + r <= 0 || q.z() - r >= v.height;
}

// Column integration of one body given in vessel-local coordinates.
Real fraction_local(const std::vector<Vec3>& q, const std::vector<Real>& r, const CylindricalVessel& v, int res) {
  const Real rmin = *std::min_element(r.begin(), r.end());
  const Real h = rmin / std::max(res, 1);
  Real u0 = q[0].x() - r[0], u1 = q[0].x() + r[0], v0 = q[0].y() - r[0], v1 = q[0].y() + r[0];
  for (std::size_t i = 1; i < q.size(); ++i) {
    u0 = std::min(u0, q[i].x() - r[i]);
    u1 = std::max(u1, q[i].x() + r[i]);
    v0 = std::min(v0, q[i].y() - r[i]);
    v1 = std::max(v1, q[i].y() + r[i]);
  }
  const long nu = std::max<long>(1, std::lround(std::ceil((u1 - u0) / h)));
  const long nv = std::max<long>(1, std::lround(std::ceil((v1 - v0) / h)));
  const Real hu = (u1 - u0) / nu, hv = (v1 - v0) / nv;
  Real inside = 0, total = 0;
  std::vector<std::pair<Real, Real>> iv;
  for (long i = 0; i < nu; ++i) {
    const Real u = u0 + (i + 0.5) * hu;
    for (long j = 0; j < nv; ++j) {
      const Real w = v0 + (j + 0.5) * hv;
      iv.clear();
      for (std::size_t s = 0; s < q.size(); ++s) {
        const Real d2 = r[s] * r[s] - (u - q[s].x()) * (u - q[s].x()) - (w - q[s].y()) * (w - q[s].y());
        if (d2 > 0) {
          const Real hz = std::sqrt(d2);
          iv.emplace_back(q[s].z() - hz, q[s].z() + hz);
        }
      }
      if (iv.empty()) continue;
      std::sort(iv.begin(), iv.end());
      // Share of this column's cell inside the wall: a linear ramp across the cell (width = the cell's extent along
      // the radial direction) instead of an in/out test of its midpoint, so that a wall through a row of column
      // centres is not counted all-or-nothing (that left O(h/r) errors per body; the ramp is exact for a straight
      // wall parallel to a cell edge and second order otherwise).
      const Real rho = std::sqrt(u * u + w * w);
      Real in_radius = 1;
      if (rho > 0) {
        const Real ramp = hu * std::abs(u) / rho + hv * std::abs(w) / rho;
        in_radius = std::clamp<Real>(0.5 + (v.inner_radius - rho) / ramp, 0, 1);
      }
      Real z0 = iv[0].first, z1 = iv[0].second;
      auto flush = [&] {
        total += z1 - z0;
        if (in_radius > 0) inside += in_radius * std::max<Real>(0, std::min(z1, v.height) - std::max<Real>(z0, 0));
      };
      for (std::size_t t = 1; t < iv.size(); ++t) {
        if (iv[t].first <= z1) {
          z1 = std::max(z1, iv[t].second);
        } else {
          flush();
          z0 = iv[t].first;
          z1 = iv[t].second;
        }
      }
      flush();
    }
  }
  return total > 0 ? inside / total : 0;
}

void finish(MassCheckResult& r, const CylindricalVessel& v, const MassCheckOptions& opt) {
  r.vessel_volume = kPi * v.inner_radius * v.inner_radius * v.height;
  r.bulk_density = r.mass / r.vessel_volume;
  r.solid_fraction = r.solid_volume / r.vessel_volume;
  if (opt.measured_mass) {
    if (!(*opt.measured_mass > 0)) throw std::invalid_argument("mass check: measured mass must be > 0");
    r.relative_error = (r.mass - *opt.measured_mass) / *opt.measured_mass;
  }
}

}  // namespace

Real union_fraction_inside(std::span<const Vec3> centres, std::span<const Real> radii, const CylindricalVessel& vessel,
                           int resolution) {
  if (centres.size() != radii.size() || centres.empty())
    throw std::invalid_argument("union_fraction_inside: need equally many (≥ 1) centres and radii");
  const Local l = local_axes(vessel);
  std::vector<Vec3> q;
  std::vector<Real> r(radii.begin(), radii.end());
  bool all_in = true, all_out = true;
  for (std::size_t i = 0; i < centres.size(); ++i) {
    q.push_back(to_local(centres[i], vessel, l));
    all_in = all_in && sphere_inside(q.back(), r[i], vessel);
    all_out = all_out && sphere_outside(q.back(), r[i], vessel);
  }
  if (all_in) return 1;
  if (all_out) return 0;
  return fraction_local(q, r, vessel, resolution);
}

MassCheckResult mass_in_vessel_clumps(std::span<const Vec3> centres, std::span<const Real> radii,
                                      std::span<const Index> body_of_sphere, std::span<const Real> body_mass,
                                      std::span<const Real> body_volume, const CylindricalVessel& vessel,
                                      const MassCheckOptions& opt) {
  if (centres.size() != radii.size() || centres.size() != body_of_sphere.size() ||
      body_mass.size() != body_volume.size())
    throw std::invalid_argument("mass_in_vessel_clumps: size mismatch");
  const Local l = local_axes(vessel);
  std::vector<std::vector<std::size_t>> members(body_mass.size());
  for (std::size_t i = 0; i < centres.size(); ++i) {
    const Index b = body_of_sphere[i];
    if (b < 0 || static_cast<std::size_t>(b) >= body_mass.size())
      throw std::invalid_argument("mass_in_vessel_clumps: sphere " + std::to_string(i) + " has body id out of range");
    members[b].push_back(i);
  }
  MassCheckResult res;
  std::vector<Vec3> q;
  std::vector<Real> r;
  for (std::size_t b = 0; b < members.size(); ++b) {
    if (members[b].empty()) continue;
    q.clear();
    r.clear();
    bool all_in = true, all_out = true;
    for (std::size_t i : members[b]) {
      q.push_back(to_local(centres[i], vessel, l));
      r.push_back(radii[i]);
      all_in = all_in && sphere_inside(q.back(), r.back(), vessel);
      all_out = all_out && sphere_outside(q.back(), r.back(), vessel);
    }
    Real f = 0;
    if (all_in) {
      f = 1;
      ++res.bodies_inside;
    } else if (!all_out) {
      f = fraction_local(q, r, vessel, opt.resolution);
      ++res.bodies_cut;
    }
    res.mass += f * body_mass[b];
    res.solid_volume += f * body_volume[b];
  }
  finish(res, vessel, opt);
  return res;
}

MassCheckResult mass_in_vessel(std::span<const Vec3> centres, std::span<const Real> radii, Real density,
                               const CylindricalVessel& vessel, const MassCheckOptions& opt) {
  if (centres.size() != radii.size()) throw std::invalid_argument("mass_in_vessel: size mismatch");
  std::vector<Index> body(centres.size());
  std::vector<Real> mass(centres.size()), volume(centres.size());
  for (std::size_t i = 0; i < centres.size(); ++i) {
    body[i] = static_cast<Index>(i);
    volume[i] = 4.0 / 3.0 * kPi * radii[i] * radii[i] * radii[i];
    mass[i] = density * volume[i];
  }
  return mass_in_vessel_clumps(centres, radii, body, mass, volume, vessel, opt);
}

}  // namespace granum
