#pragma once
// Indexed triangle mesh (walls from STL, generated drum/plane meshes, VTK output), plus generators.
#include <array>
#include <vector>

#include "granum/core/types.hpp"

namespace granum {

struct TriangleMesh {
  std::vector<Vec3> vertices;                  // m
  std::vector<std::array<Index, 3>> triangles;  // counter-clockwise seen from the side the normal points to
};

Vec3 triangle_normal(const TriangleMesh& mesh, std::size_t t);  // unit normal (right-hand rule), zero if degenerate
Real triangle_area(const TriangleMesh& mesh, std::size_t t);

// x' = rotation * x + translation for every vertex (to place a generated mesh in the world).
void transform_mesh(TriangleMesh& mesh, const Mat3& rotation, const Vec3& translation);

// Cylinder of the given radius about +z, from z = 0 (base) to z = length, with n_segments ≥ 3 facets around.
// Vertices lie ON the circle, so the flat facets are inside the true surface by up to r (1 − cos(π/n))
// (see cylinder_mesh_max_deviation); the engine's STL-vs-analytic drum comparison must use an n that makes this
// small compared with the contact overlaps (or compare with an analytic drum of that inner radius).
// capped = also the two end discs (triangle fans around a centre vertex). Normals point OUTWARD of the solid
// cylinder unless normals_inward (a drum seen by the particles inside it).
TriangleMesh make_cylinder_mesh(Real radius, Real length, int n_segments, bool capped, bool normals_inward = false);
Real cylinder_mesh_max_deviation(Real radius, int n_segments);

// Rectangle centred at `centre`, normal `normal` (triangles wound so triangle_normal == normal), extents size_u ×
// size_v along in-plane axes u, v, subdivided into nu × nv cells (2 triangles each). u = normalised component of
// `u_hint` orthogonal to the normal (default: a fixed world axis least aligned with the normal), v = normal × u.
TriangleMesh make_plane_mesh(const Vec3& centre, const Vec3& normal, Real size_u, Real size_v, int nu = 1, int nv = 1,
                             const Vec3& u_hint = Vec3::Zero());

}  // namespace granum
