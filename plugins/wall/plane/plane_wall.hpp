#pragma once
// Plane wall through `point` with unit `normal` (pointing to the particles' side), infinite or a finite rectangle
// (half sizes along u and v = normal x u). Finite planes have exact edge/corner contacts (closest point on the
// rectangle). A sphere touches when its distance to the closest point is below r; for an infinite plane a sphere whose
// centre is behind the plane by less than r still gets the (large) overlap r - d, beyond that it is ignored.
// Optional rigid motion (granum/api/motion.hpp). A rotating plane must be finite (its speed is unbounded).
#include <vector>

#include "granum/api/wall.hpp"
#include "granum/api/motion.hpp"

namespace granum {

struct PlaneConfig {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::UnitZ();
  Vec3 u_axis = Vec3::Zero();  // in-plane axis of the rectangle; zero = any
  Real half_u = 0, half_v = 0; // 0 = infinite
  Index material = 0;
  Motion motion;
};

class PlaneWall final : public Wall {
 public:
  explicit PlaneWall(const PlaneConfig& c);
  ~PlaneWall() override;
  const std::vector<WallPart>& parts() const override { return parts_; }
  void set_time(Real t) override;
  void find_candidates(const SphereArrays& spheres, Real skin, std::vector<WallCandidate>& out) const override;
  void evaluate(const SphereArrays& spheres, std::span<const WallCandidate> candidates,
                std::span<WallContactGeom> out) const override;
  Real clearance(const Vec3& x) const override;
  WallMesh mesh() const override;
  Frame frame() const override;
  Vec3 angular_velocity() const override { return c_.motion.angular_velocity(time_); }
  Real surface_speed_bound() const override;

 private:
  bool finite() const { return c_.half_u > 0 && c_.half_v > 0; }
  // Closest point of the (current) plane region to x.
  Vec3 closest(const Vec3& x) const;
  PlaneConfig c_;
  std::vector<WallPart> parts_;
  Vec3 u0_, v0_;
  Vec3 p_, n_, u_, v_;  // current pose
  Real time_ = 0;
};

}  // namespace granum
