#pragma once
// Analytic rotating drum: a cylinder of inner diameter D and inner length L closed by a base (at `center`, the
// "material" end) and a cover. Parts: 0 shell, 1 base, 2 cover, each with its own material.
//
// Frame: the axis a = (0, sin(alpha), cos(alpha)) with alpha = plate_angle_deg, pointing from the base to the cover.
//   alpha = 90: axis horizontal along +y (gravity along -z); alpha = 45: axis raised 45 deg, base below the cover;
//   alpha = 0: axis vertical, base at the bottom. For a point x: s = (x - center).a (0 at the base, L at the cover),
//   rho = |x - center - s a|.
// Contacts of a sphere (centre x, radius r) inside the drum: shell when rho + r > R and 0 < s < L (normal towards the
//   axis, point at radius R); base when s < r and rho < R (normal +a); cover when L - s < r and rho < R (normal -a).
//   The interior concave rim is handled by two contacts (shell + cap), which is exact for a concave corner.
// Rotation: rpm about +a (right-handed; direction = "cw" reverses), from start_time on; the wall velocity at the
//   contact point is omega a x (p - center). With caps_rotate = false the caps are at rest (a drum sliding past fixed
//   end plates). The surface maps onto itself, so rotation never forces a neighbour rebuild.
#include <vector>

#include "granum/api/wall.hpp"

namespace granum {

struct DrumConfig {
  Real inner_diameter = 0.15;
  Real inner_length = 0.05;
  Vec3 center = Vec3::Zero();
  Real plate_angle_deg = 90;
  Real rpm = 0;
  bool clockwise = false;
  Real start_time = 0;
  bool caps_rotate = true;
  Index shell_material = 0, base_material = 0, cover_material = 0;
  int mesh_segments = 72;
};

class DrumWall final : public Wall {
 public:
  explicit DrumWall(const DrumConfig& c);
  ~DrumWall() override;
  const std::vector<WallPart>& parts() const override { return parts_; }
  void set_time(Real t) override;
  void find_candidates(const SphereArrays& spheres, Real skin, std::vector<WallCandidate>& out) const override;
  void evaluate(const SphereArrays& spheres, std::span<const WallCandidate> candidates,
                std::span<WallContactGeom> out) const override;
  Real clearance(const Vec3& x) const override;
  WallMesh mesh() const override;
  Frame frame() const override;
  Vec3 angular_velocity() const override;
  Real surface_speed_bound() const override { return 0; }

  const Vec3& axis() const { return axis_; }
  Real omega() const { return omega_; }  // rad/s about axis()

 private:
  DrumConfig c_;
  std::vector<WallPart> parts_;
  Vec3 axis_, e1_, e2_;  // e1, e2: radial frame at t = 0 (e1 = world "down" projected, for pictures)
  Real radius_, omega_;
  Real time_ = 0;
};

}  // namespace granum
