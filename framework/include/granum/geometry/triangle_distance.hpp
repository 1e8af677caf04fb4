#pragma once
// Closest point of a triangle to a point (Ericson, "Real-Time Collision Detection", §5.1.5: Voronoi-region
// classification), with the feature it lies on, so that a sphere touching two triangles at their shared edge or
// vertex can be counted once by the engine (keep one contact per mesh feature, see MeshFeature).
#include <array>
#include <optional>

#include "granum/core/types.hpp"
#include "granum/geometry/triangle_mesh.hpp"

namespace granum {

// Local feature of triangle (a, b, c): its interior, one of its edges (ab, bc, ca) or one of its vertices.
enum class TriangleFeature : std::uint8_t { Face, EdgeAB, EdgeBC, EdgeCA, VertexA, VertexB, VertexC };

struct TriangleClosestPoint {
  Vec3 point = Vec3::Zero();
  Vec3 barycentric = Vec3::Zero();  // weights of a, b, c (sum 1)
  TriangleFeature feature = TriangleFeature::Face;
  Real distance_squared = 0;
};

TriangleClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

// A feature of a mesh identified by global vertex indices: a face by its triangle, an edge by its (sorted) vertex
// pair, a vertex by its index. Two triangles sharing an edge report the same MeshFeature for a contact on that edge.
struct MeshFeature {
  enum class Kind : std::uint8_t { Face, Edge, Vertex } kind = Kind::Face;
  Index a = -1;  // Face: triangle index; Edge: smaller vertex index; Vertex: vertex index
  Index b = -1;  // Edge: larger vertex index; otherwise −1
  bool operator==(const MeshFeature&) const = default;
};
MeshFeature mesh_feature(const TriangleMesh& mesh, std::size_t triangle, TriangleFeature local);

// Sphere (centre, radius) against one triangle: the closest point when the distance is below the radius.
struct SphereTriangleContact {
  TriangleClosestPoint closest;
  Real overlap = 0;        // radius − distance, > 0
  Vec3 normal = Vec3::Zero();  // unit, from the closest point towards the centre (face normal if the centre is on it)
};
std::optional<SphereTriangleContact> sphere_triangle_contact(const Vec3& centre, Real radius, const Vec3& a,
                                                             const Vec3& b, const Vec3& c);

}  // namespace granum
