// Union mass properties of a sphere clump: closed form when the spheres do not overlap, otherwise a 2-D midpoint grid
// across the longest axis with exact integration along it (see mass_properties.hpp for the method and error).
#include "granum/geometry/mass_properties.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

namespace granum {
namespace {

// Raw moments of a uniform unit-density body relative to a reference point: ∫1, ∫x, ∫x xᵀ.
struct RawMoments {
  Real v = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
};

void validate(std::span<const Vec3> centres, std::span<const Real> radii, Real density) {
  if (centres.size() != radii.size())
    throw std::invalid_argument("union_mass_properties: " + std::to_string(centres.size()) + " centres but " +
                                std::to_string(radii.size()) + " radii");
  if (centres.empty()) throw std::invalid_argument("union_mass_properties: no spheres");
  if (!(density > 0) || !std::isfinite(density))
    throw std::invalid_argument("union_mass_properties: density must be positive and finite");
  for (std::size_t i = 0; i < radii.size(); ++i) {
    if (!(radii[i] > 0) || !std::isfinite(radii[i]))
      throw std::invalid_argument("union_mass_properties: radius " + std::to_string(i) + " must be positive");
    if (!centres[i].allFinite())
      throw std::invalid_argument("union_mass_properties: centre " + std::to_string(i) + " is not finite");
  }
}

bool spheres_disjoint(std::span<const Vec3> c, std::span<const Real> r) {
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      if ((c[i] - c[j]).norm() < r[i] + r[j]) return false;
  return true;
}

// Closed form for non-overlapping spheres: sum of spheres, parallel-axis theorem (about `ref`).
RawMoments analytic_moments(std::span<const Vec3> c, std::span<const Real> r, const Vec3& ref) {
  RawMoments m;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Real v = 4.0 / 3.0 * kPi * r[i] * r[i] * r[i];
    const Vec3 d = c[i] - ref;
    m.v += v;
    m.first += v * d;
    // ∫ x xᵀ over a ball about its centre = (v r²/5) Id.
    m.second += v * (r[i] * r[i] / 5.0) * Mat3::Identity() + v * d * d.transpose();
  }
  return m;
}

// Column integration (see header). `k` is the column axis, (a, b) the grid axes; coordinates relative to `ref`.
RawMoments column_moments(std::span<const Vec3> c, std::span<const Real> r, Real h_target, int k, const Vec3& lo,
                          const Vec3& hi, const Vec3& ref) {
  const int a = (k + 1) % 3, b = (k + 2) % 3;
  const auto cells = [&](int ax) { return std::max<long>(1, static_cast<long>(std::ceil((hi[ax] - lo[ax]) / h_target))); };
  const long na = cells(a), nb = cells(b);
  const Real ha = (hi[a] - lo[a]) / static_cast<Real>(na), hb = (hi[b] - lo[b]) / static_cast<Real>(nb);
  const Real w = ha * hb;

  // Sums over columns of L0 = ∫dz, L1 = ∫z dz, L2 = ∫z² dz (z relative to ref) weighted by the in-plane position.
  Real s0 = 0, su = 0, sv = 0, sz = 0, suu = 0, svv = 0, suv = 0, suz = 0, svz = 0, szz = 0;
  std::vector<std::size_t> row;              // spheres whose extent covers the current grid row
  std::vector<std::pair<Real, Real>> iv;     // chord intervals of the current column
  row.reserve(c.size());
  iv.reserve(c.size());
  for (long ia = 0; ia < na; ++ia) {
    const Real u = lo[a] + (static_cast<Real>(ia) + 0.5) * ha;
    row.clear();
    for (std::size_t s = 0; s < c.size(); ++s)
      if (std::abs(u - c[s][a]) < r[s]) row.push_back(s);
    if (row.empty()) continue;
    const Real ur = u - ref[a];
    for (long ib = 0; ib < nb; ++ib) {
      const Real v = lo[b] + (static_cast<Real>(ib) + 0.5) * hb;
      iv.clear();
      for (std::size_t s : row) {
        const Real du = u - c[s][a], dv = v - c[s][b];
        const Real q = r[s] * r[s] - du * du - dv * dv;
        if (q <= 0) continue;
        const Real half = std::sqrt(q);
        iv.emplace_back(c[s][k] - ref[k] - half, c[s][k] - ref[k] + half);
      }
      if (iv.empty()) continue;
      std::sort(iv.begin(), iv.end());
      // Merge overlapping chords so that each point of the union is counted once.
      Real l0 = 0, l1 = 0, l2 = 0;
      Real z0 = iv[0].first, z1 = iv[0].second;
      auto flush = [&] {
        l0 += z1 - z0;
        l1 += (z1 * z1 - z0 * z0) / 2.0;
        l2 += (z1 * z1 * z1 - z0 * z0 * z0) / 3.0;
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
      const Real vr = v - ref[b];
      s0 += l0;
      su += ur * l0;
      sv += vr * l0;
      sz += l1;
      suu += (ur * ur + ha * ha / 12.0) * l0;  // exact ∫u² over a prism cell of constant chord
      svv += (vr * vr + hb * hb / 12.0) * l0;
      suv += ur * vr * l0;
      suz += ur * l1;
      svz += vr * l1;
      szz += l2;
    }
  }
  RawMoments m;
  m.v = w * s0;
  m.first[a] = w * su;
  m.first[b] = w * sv;
  m.first[k] = w * sz;
  m.second(a, a) = w * suu;
  m.second(b, b) = w * svv;
  m.second(k, k) = w * szz;
  m.second(a, b) = m.second(b, a) = w * suv;
  m.second(a, k) = m.second(k, a) = w * suz;
  m.second(b, k) = m.second(k, b) = w * svz;
  return m;
}

MassProperties finish(const RawMoments& m, Real density, const Vec3& ref) {
  MassProperties p;
  p.volume = m.v;
  p.mass = density * m.v;
  const Vec3 c_rel = m.first / m.v;
  p.com = ref + c_rel;
  // Central second moments, then I = ρ (tr(S) Id − S).
  const Mat3 s = m.second - m.v * c_rel * c_rel.transpose();
  p.inertia = density * (s.trace() * Mat3::Identity() - s);
  p.inertia = 0.5 * (p.inertia + p.inertia.transpose());
  compute_principal_axes(p);
  return p;
}

MassProperties compute(std::span<const Vec3> c, std::span<const Real> r, Real density,
                       const MassPropertiesOptions& opt) {
  Vec3 lo = c[0] - Vec3::Constant(r[0]), hi = c[0] + Vec3::Constant(r[0]);
  for (std::size_t i = 1; i < c.size(); ++i) {
    lo = lo.cwiseMin(c[i] - Vec3::Constant(r[i]));
    hi = hi.cwiseMax(c[i] + Vec3::Constant(r[i]));
  }
  const Vec3 ref = 0.5 * (lo + hi);  // moments about the box centre keep the subtraction in `finish` well conditioned
  if (spheres_disjoint(c, r)) {
    MassProperties p = finish(analytic_moments(c, r, ref), density, ref);
    p.exact = true;
    return p;
  }
  if (!(opt.voxel_fraction_of_min_radius > 0) || opt.voxel_fraction_of_min_radius > 1)
    throw std::invalid_argument("union_mass_properties: voxel_fraction_of_min_radius must be in (0, 1]");
  const Real rmin = *std::min_element(r.begin(), r.end());
  const Real h = opt.voxel_fraction_of_min_radius * rmin;
  int k = 0;  // columns along the longest box axis: the cross-section grid is then smallest
  const Vec3 ext = hi - lo;
  if (ext[1] > ext[k]) k = 1;
  if (ext[2] > ext[k]) k = 2;
  MassProperties fine = finish(column_moments(c, r, h, k, lo, hi, ref), density, ref);
  const MassProperties coarse = finish(column_moments(c, r, 2.0 * h, k, lo, hi, ref), density, ref);
  const Real dv = std::abs(fine.volume - coarse.volume) / fine.volume;
  const Real di = (fine.inertia - coarse.inertia).norm() / fine.inertia.norm();
  fine.relative_error = std::max(dv, di);
  fine.voxel_edge = h;
  fine.exact = false;
  return fine;
}

std::vector<double> cache_key(std::span<const Vec3> c, std::span<const Real> r, Real density,
                              const MassPropertiesOptions& opt) {
  std::vector<double> key;
  key.reserve(4 * c.size() + 2);
  for (std::size_t i = 0; i < c.size(); ++i) {
    key.insert(key.end(), {c[i][0], c[i][1], c[i][2], r[i]});
  }
  key.push_back(density);
  key.push_back(opt.voxel_fraction_of_min_radius);
  return key;
}

// Byte-wise comparison so that the key is "the exact geometry" (and -0.0 vs 0.0 are different keys, harmlessly).
struct BytesLess {
  bool operator()(const std::vector<double>& x, const std::vector<double>& y) const {
    if (x.size() != y.size()) return x.size() < y.size();
    return std::memcmp(x.data(), y.data(), x.size() * sizeof(double)) < 0;
  }
};

}  // namespace

void compute_principal_axes(MassProperties& p) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(p.inertia);
  if (es.info() != Eigen::Success) throw std::runtime_error("union_mass_properties: eigen-decomposition failed");
  p.principal_moments = es.eigenvalues();  // ascending
  Mat3 ax = es.eigenvectors();
  for (int j = 0; j < 2; ++j) {
    Eigen::Index imax = 0;
    ax.col(j).cwiseAbs().maxCoeff(&imax);
    if (ax(imax, j) < 0) ax.col(j) = -ax.col(j);
  }
  ax.col(2) = ax.col(0).cross(ax.col(1)).normalized();
  p.principal_axes = ax;
}

MassProperties union_mass_properties(std::span<const Vec3> centres, std::span<const Real> radii, Real density,
                                     const MassPropertiesOptions& options) {
  validate(centres, radii, density);
  if (!options.use_cache) return compute(centres, radii, density, options);
  static std::mutex mutex;
  static std::map<std::vector<double>, MassProperties, BytesLess> cache;
  auto key = cache_key(centres, radii, density, options);
  {
    std::lock_guard lock(mutex);
    if (auto it = cache.find(key); it != cache.end()) return it->second;
  }
  MassProperties p = compute(centres, radii, density, options);  // outside the lock: may take milliseconds
  std::lock_guard lock(mutex);
  if (cache.size() >= 1024) cache.clear();  // bounded: templates are few; a runaway caller must not grow memory
  cache.emplace(std::move(key), p);
  return p;
}

}  // namespace granum
