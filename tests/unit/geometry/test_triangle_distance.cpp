// Closest point on a triangle: every Voronoi region against hand-computed points, and shared-feature ids.
#include <catch2/catch.hpp>

#include "granum/geometry/triangle_distance.hpp"

using namespace granum;

namespace {
// Right triangle in the z = 0 plane: a = origin, b = (2,0,0), c = (0,2,0).
const Vec3 A(0, 0, 0), B(2, 0, 0), C(0, 2, 0);
void check(const Vec3& p, const Vec3& expected, TriangleFeature f) {
  const TriangleClosestPoint cp = closest_point_on_triangle(p, A, B, C);
  INFO("p = " << p.transpose() << " -> " << cp.point.transpose());
  CHECK((cp.point - expected).norm() < 1e-12);
  CHECK(cp.feature == f);
  CHECK(cp.distance_squared == Approx((p - expected).squaredNorm()));
  CHECK((cp.barycentric[0] * A + cp.barycentric[1] * B + cp.barycentric[2] * C - cp.point).norm() < 1e-12);
}
}  // namespace

TEST_CASE("closest point regions", "[triangle]") {
  check(Vec3(0.5, 0.5, 1), Vec3(0.5, 0.5, 0), TriangleFeature::Face);
  check(Vec3(0.5, 0.5, -3), Vec3(0.5, 0.5, 0), TriangleFeature::Face);
  check(Vec3(-1, -1, 0.5), A, TriangleFeature::VertexA);
  check(Vec3(3, -0.5, 0), B, TriangleFeature::VertexB);
  check(Vec3(-0.1, 5, 2), C, TriangleFeature::VertexC);
  check(Vec3(1, -1, 1), Vec3(1, 0, 0), TriangleFeature::EdgeAB);
  check(Vec3(-2, 1.5, 0), Vec3(0, 1.5, 0), TriangleFeature::EdgeCA);
  // Hypotenuse x + y = 2: from (2,2,0) the foot is (1,1,0).
  check(Vec3(2, 2, 0.3), Vec3(1, 1, 0), TriangleFeature::EdgeBC);
  // Point on an edge belongs to that edge or the face; on the vertex exactly: that vertex.
  check(B, B, TriangleFeature::VertexB);
}

TEST_CASE("sphere–triangle contact and shared features", "[triangle]") {
  const auto k = sphere_triangle_contact(Vec3(0.5, 0.5, 0.8), 1.0, A, B, C);
  REQUIRE(k);
  CHECK(k->overlap == Approx(0.2));
  CHECK((k->normal - Vec3::UnitZ()).norm() < 1e-12);
  CHECK_FALSE(sphere_triangle_contact(Vec3(0.5, 0.5, 1.2), 1.0, A, B, C));
  // Two triangles sharing edge (1,2) of a square: a sphere above that diagonal hits the same MeshFeature twice.
  TriangleMesh sq;
  sq.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  sq.triangles = {{0, 1, 2}, {1, 3, 2}};
  const Vec3 p(0.5, 0.5, 0.3);  // above the shared diagonal: both triangles report their edge
  const auto c0 = closest_point_on_triangle(p, sq.vertices[0], sq.vertices[1], sq.vertices[2]);
  const auto c1 = closest_point_on_triangle(p, sq.vertices[1], sq.vertices[3], sq.vertices[2]);
  // Exactly on the diagonal both triangles may classify it as face or edge depending on round-off; shift it.
  const Vec3 q(0.75, 0.75, 0.3);  // beyond the diagonal for triangle 0 → its edge BC = vertices (1, 2)
  const auto e0 = closest_point_on_triangle(q, sq.vertices[0], sq.vertices[1], sq.vertices[2]);
  CHECK(e0.feature == TriangleFeature::EdgeBC);
  const MeshFeature f0 = mesh_feature(sq, 0, e0.feature);
  CHECK(f0 == MeshFeature{MeshFeature::Kind::Edge, 1, 2});
  CHECK(mesh_feature(sq, 1, TriangleFeature::EdgeCA) == f0);  // triangle 1's edge (2, 1): same id
  CHECK(mesh_feature(sq, 1, TriangleFeature::VertexA) == mesh_feature(sq, 0, TriangleFeature::VertexB));
  CHECK((c0.point - c1.point).norm() < 1e-12);
}
