#pragma once
// Walls: analytic (drum, plane) or meshed (STL). A wall moves rigidly with its motion; the core calls it once per
// step (update pose) and once per neighbour rebuild (candidates) and once per step for all candidates (exact
// geometry), never once per contact.
#include <array>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "granum/api/state.hpp"
#include "granum/core/types.hpp"
#include "granum/export.hpp"

namespace granum {


// A (sphere, feature) pair that may touch within the skin. `feature` is wall-defined (drum: part id; STL: triangle).
struct WallCandidate {
  Index sphere;
  Index feature;
};

// Exact contact geometry for one candidate; `touching` false when the sphere is clear of the feature this step (by
// more than the wall's contact_reach(): within it, `touching` is true with overlap = -gap <= 0).
struct WallContactGeom {
  bool touching = false;
  Vec3 n = Vec3::Zero();          // unit normal from the wall into the particle
  Real overlap = 0;               // m (<= 0: a gap below the contact reach)
  Vec3 point = Vec3::Zero();      // contact point on the wall surface, world
  Vec3 wall_velocity = Vec3::Zero();  // velocity of the wall's material point at `point`
  Index part = 0;                 // wall part (material slot): drum 0 shell, 1 base, 2 cover
  Index feature_key = 0;          // identifies the contact for history carry-over (e.g. triangle id, or part id)
};

struct WallPart {
  std::string name;      // "shell", "base", "cover", "mesh", ...
  Index material = -1;   // material id
};

// A simple triangle soup for pictures and VTK output.
struct WallMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<Index, 3>> triangles;
  std::vector<Index> part;  // part id per triangle
};

class GRANUM_API Wall {
 public:
  virtual ~Wall();
  virtual const std::vector<WallPart>& parts() const = 0;
  // Moves the wall to its pose at time t (rigid motion declared in the wall's table).
  virtual void set_time(Real t) = 0;
  // Appends candidates whose surface distance is below `cutoff` (sphere radius + skin is added by the wall).
  virtual void find_candidates(const SphereArrays& spheres, Real skin, std::vector<WallCandidate>& out) const = 0;
  // Exact geometry for every candidate; out.size() == candidates.size().
  virtual void evaluate(const SphereArrays& spheres, std::span<const WallCandidate> candidates,
                        std::span<WallContactGeom> out) const = 0;
  // Signed distance of a point to the wall, positive on the particles' side (used by inserters to place
  // particles inside the domain); +infinity when the wall cannot tell.
  virtual Real clearance(const Vec3& x) const = 0;
  // Surface for pictures/VTK, in the current pose.
  virtual WallMesh mesh() const = 0;
  // Geometric frame for observers (e.g. the drum: axis, centre of the base). Identity by default.
  struct Frame { Vec3 origin = Vec3::Zero(); Vec3 axis = Vec3::UnitZ(); Real radius = 0; Real length = 0; };
  virtual Frame frame() const { return {}; }
  // Angular velocity of the wall's rigid motion (rad/s, world), for regime estimates.
  virtual Vec3 angular_velocity() const { return Vec3::Zero(); }
  // How far beyond touching a contact counts (m): the core sets the contact model's reach before the run (0 for
  // a model that acts only on touching spheres). evaluate() reports a sphere whose gap to the surface is below it
  // as touching, with overlap = -gap.
  void set_contact_reach(Real reach) { reach_ = reach; }
  Real contact_reach() const { return reach_; }
  // Upper bound of how fast the wall's surface moves IN SPACE (m/s) at the current time; the engine adds
  // bound * dt to the displacement that triggers a neighbour rebuild (candidates are found with a skin). 0 for a
  // static wall or one whose surface maps onto itself (a drum spinning about its axis). The default, +infinity,
  // is always correct (candidates rebuilt every step) but slow.
  virtual Real surface_speed_bound() const { return std::numeric_limits<Real>::infinity(); }

 private:
  Real reach_ = 0;
};

}  // namespace granum
