#pragma once
// Triangle-mesh wall (STL, ASCII or binary), per-mesh material, optional rigid motion. Vertices are welded on load so
// that shared edges and vertices are known. Contacts: closest point on each candidate triangle (face, edge or vertex
// feature); per sphere, a face contact is always kept; an edge or vertex contact is dropped when a face contact of
// this sphere comes from a triangle that contains that edge/vertex, or when another triangle of this sphere already
// reported the same edge/vertex (lowest triangle id wins) — so a sphere on a flat tiled surface or on a ridge feels
// one contact, and a sphere in a concave corner feels both faces. Candidates come from a uniform grid over the
// triangles in the mesh's own (t = 0) frame; sphere centres are mapped into it by the inverse motion.
#include <array>
#include <filesystem>
#include <vector>

#include "granum/api/wall.hpp"
#include "granum/api/motion.hpp"

namespace granum {

struct StlTriangles {
  std::vector<Vec3> vertices;
  std::vector<std::array<Index, 3>> triangles;
};

// Reads ASCII or binary STL through the geometry module's reader (granum/geometry/stl.hpp: scaling, welding with
// a tolerance, validation); its StlError becomes a ConfigError naming the file.
StlTriangles read_stl_file(const std::filesystem::path& file, Real scale = 1.0);

// Closest point on triangle (a, b, c) to p. feature: 0 face, 1..3 edge ab, bc, ca, 4..6 vertex a, b, c.
Vec3 triangle_closest_point_feature(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& feature);

class StlWall final : public Wall {
 public:
  StlWall(StlTriangles mesh, Index material, Motion motion = {}, std::string part_name = "mesh");
  ~StlWall() override;
  const std::vector<WallPart>& parts() const override { return parts_; }
  void set_time(Real t) override;
  void find_candidates(const SphereArrays& spheres, Real skin, std::vector<WallCandidate>& out) const override;
  void evaluate(const SphereArrays& spheres, std::span<const WallCandidate> candidates,
                std::span<WallContactGeom> out) const override;
  // Signed distance to the mesh, positive inside a CLOSED mesh (every edge shared by exactly two triangles: a drum
  // with its plates, a box), so that inserters place particles inside an STL container. Inside/outside comes from
  // the generalised winding number (Jacobson et al. 2013: the solid angles of all triangles over 4 pi; |w| > 1/2
  // inside, whatever the triangles' orientation). An open mesh (a chute, a funnel) has no inside: +infinity.
  // O(triangles) per call: inserters call it, the time loop never does.
  Real clearance(const Vec3& x) const override;
  bool closed() const { return closed_; }
  // A closed mesh that rotates is taken as a drum: its frame (for the AOR, regime and mass-check observers and the
  // inserters) has the rotation axis, the base centre at the axis end the axis points away from (smallest
  // coordinate along it), the largest vertex distance from the axis as radius and the extent along it as length.
  // Other meshes have the identity frame (radius 0: not a drum).
  Frame frame() const override;
  WallMesh mesh() const override;
  Vec3 angular_velocity() const override { return motion_.angular_velocity(time_); }
  Real surface_speed_bound() const override;
  std::size_t n_triangles() const { return mesh_.triangles.size(); }

 private:
  void build_grid();
  StlTriangles mesh_;  // t = 0 frame
  std::vector<WallPart> parts_;
  Motion motion_;
  Real time_ = 0;
  Vec3 lo_, hi_;
  Real cell_ = 1;
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<Index> cell_start_, cell_items_;
  Real max_arm_ = 0;  // largest vertex distance from the rotation centre (speed bound)
  bool closed_ = false;
  Frame drum_frame_{};  // t = 0, radius 0 unless a closed rotating mesh
};

}  // namespace granum
