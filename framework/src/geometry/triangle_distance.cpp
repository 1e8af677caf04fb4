// Ericson's closest-point-on-triangle by Voronoi regions, returning the feature (face, edge or vertex).
#include "granum/geometry/triangle_distance.hpp"

#include <cmath>

namespace granum {

TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  TriangleClosestPoint r;
  auto done = [&](const Vec3& w, TriangleFeature f) {
    r.barycentric = w;
    r.point = w[0] * a + w[1] * b + w[2] * c;
    r.feature = f;
    r.distance_squared = (p - r.point).squaredNorm();
    return r;
  };
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Real d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return done(Vec3(1, 0, 0), TriangleFeature::VertexA);
  const Vec3 bp = p - b;
  const Real d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return done(Vec3(0, 1, 0), TriangleFeature::VertexB);
  const Real vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const Real v = d1 / (d1 - d3);
    return done(Vec3(1 - v, v, 0), TriangleFeature::EdgeAB);
  }
  const Vec3 cp = p - c;
  const Real d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return done(Vec3(0, 0, 1), TriangleFeature::VertexC);
  const Real vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const Real w = d2 / (d2 - d6);
    return done(Vec3(1 - w, 0, w), TriangleFeature::EdgeCA);
  }
  const Real va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const Real w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return done(Vec3(0, 1 - w, w), TriangleFeature::EdgeBC);
  }
  const Real denom = 1 / (va + vb + vc);
  const Real v = vb * denom, w = vc * denom;
  return done(Vec3(1 - v - w, v, w), TriangleFeature::Face);
}

MeshFeature mesh_feature(const TriangleMesh& mesh, std::size_t triangle, TriangleFeature local) {
  const auto& t = mesh.triangles[triangle];
  auto edge = [](Index i, Index j) {
    return MeshFeature{MeshFeature::Kind::Edge, std::min(i, j), std::max(i, j)};
  };
  switch (local) {
    case TriangleFeature::Face: return {MeshFeature::Kind::Face, static_cast<Index>(triangle), -1};
    case TriangleFeature::EdgeAB: return edge(t[0], t[1]);
    case TriangleFeature::EdgeBC: return edge(t[1], t[2]);
    case TriangleFeature::EdgeCA: return edge(t[2], t[0]);
    case TriangleFeature::VertexA: return {MeshFeature::Kind::Vertex, t[0], -1};
    case TriangleFeature::VertexB: return {MeshFeature::Kind::Vertex, t[1], -1};
    case TriangleFeature::VertexC: return {MeshFeature::Kind::Vertex, t[2], -1};
  }
  return {};
}

std::optional<SphereTriangleContact> sphere_triangle_contact(const Vec3& centre, Real radius, const Vec3& a,
                                                             const Vec3& b, const Vec3& c) {
  const TriangleClosestPoint cp = closest_point_on_triangle(centre, a, b, c);
  if (!(cp.distance_squared < radius * radius)) return std::nullopt;
  SphereTriangleContact k;
  k.closest = cp;
  const Real d = std::sqrt(cp.distance_squared);
  k.overlap = radius - d;
  if (d > 0) {
    k.normal = (centre - cp.point) / d;
  } else {
    k.normal = (b - a).cross(c - a).normalized();  // centre exactly on the triangle: take the face normal
  }
  return k;
}

}  // namespace granum
