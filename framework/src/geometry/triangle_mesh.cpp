// Triangle mesh helpers and generators (cylinder for the drum, rectangle for planes).
#include "granum/geometry/triangle_mesh.hpp"

#include <cmath>
#include <stdexcept>

namespace granum {

Vec3 triangle_normal(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  const Vec3 n = (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]);
  const Real len = n.norm();
  return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

Real triangle_area(const TriangleMesh& m, std::size_t t) {
  const auto& tri = m.triangles[t];
  return 0.5 * (m.vertices[tri[1]] - m.vertices[tri[0]]).cross(m.vertices[tri[2]] - m.vertices[tri[0]]).norm();
}

void transform_mesh(TriangleMesh& mesh, const Mat3& rotation, const Vec3& translation) {
  for (Vec3& v : mesh.vertices) v = rotation * v + translation;
}

Real cylinder_mesh_max_deviation(Real radius, int n) { return radius * (1 - std::cos(kPi / n)); }

TriangleMesh make_cylinder_mesh(Real radius, Real length, int n, bool capped, bool normals_inward) {
  if (!(radius > 0) || !(length > 0) || n < 3)
    throw std::invalid_argument("make_cylinder_mesh: need radius > 0, length > 0, n_segments >= 3");
  TriangleMesh m;
  // Ring vertices: 0..n-1 at z = 0, n..2n-1 at z = length.
  for (int ring = 0; ring < 2; ++ring)
    for (int i = 0; i < n; ++i) {
      const Real phi = 2 * kPi * i / n;
      m.vertices.emplace_back(radius * std::cos(phi), radius * std::sin(phi), ring * length);
    }
  auto add = [&](Index a, Index b, Index c) {
    if (normals_inward) m.triangles.push_back({a, c, b});
    else m.triangles.push_back({a, b, c});
  };
  for (int i = 0; i < n; ++i) {
    const Index a = i, b = (i + 1) % n, c = n + (i + 1) % n, d = n + i;
    // (a, b, c) is counter-clockwise seen from outside (+radial): outward normal.
    add(a, b, c);
    add(a, c, d);
  }
  if (capped) {
    const Index c0 = static_cast<Index>(m.vertices.size());
    m.vertices.emplace_back(0, 0, 0);
    m.vertices.emplace_back(0, 0, length);
    for (int i = 0; i < n; ++i) {
      const Index a = i, b = (i + 1) % n;
      add(c0, b, a);                   // base: outward = −z
      add(c0 + 1, n + a, n + b);       // cover: outward = +z
    }
  }
  return m;
}

TriangleMesh make_plane_mesh(const Vec3& centre, const Vec3& normal, Real size_u, Real size_v, int nu, int nv,
                             const Vec3& u_hint) {
  if (!(normal.norm() > 0) || !(size_u > 0) || !(size_v > 0) || nu < 1 || nv < 1)
    throw std::invalid_argument("make_plane_mesh: need a non-zero normal, positive sizes and nu, nv >= 1");
  const Vec3 n = normal.normalized();
  Vec3 hint = u_hint;
  if (hint.norm() == 0 || hint.cross(n).norm() < 1e-9 * hint.norm()) {
    Eigen::Index k = 0;
    n.cwiseAbs().minCoeff(&k);  // the world axis least aligned with n
    hint = Vec3::Unit(k);
  }
  const Vec3 u = (hint - hint.dot(n) * n).normalized();
  const Vec3 v = n.cross(u);
  TriangleMesh m;
  for (int j = 0; j <= nv; ++j)
    for (int i = 0; i <= nu; ++i)
      m.vertices.push_back(centre + (static_cast<Real>(i) / nu - 0.5) * size_u * u +
                           (static_cast<Real>(j) / nv - 0.5) * size_v * v);
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const Index a = j * (nu + 1) + i, b = a + 1, c = a + (nu + 1) + 1, d = a + (nu + 1);
      m.triangles.push_back({a, b, c});  // u × v = n: counter-clockwise seen from +n
      m.triangles.push_back({a, c, d});
    }
  return m;
}

}  // namespace granum
