#pragma once
// The particle state, owned by the core as arrays per quantity (structure of arrays). Every particle is a rigid
// body made of one or more spheres; a plain sphere is a one-sphere body. Sphere world positions are rebuilt from
// (x, q) and the body-frame offsets after every position update.
#include <vector>

#include "granum/core/types.hpp"

namespace granum {

struct BodyArrays {
  std::vector<Vec3> x;        // centre of mass, world, m
  std::vector<Vec3> v;        // velocity, m/s
  std::vector<Quat> q;        // orientation: body (principal) frame -> world
  std::vector<Vec3> L;        // angular momentum about the COM, world frame, kg m^2/s
  std::vector<Vec3> omega;    // angular velocity, world frame, rad/s (derived from L)
  std::vector<Vec3> force;    // total force this step, N
  std::vector<Vec3> torque;   // total torque about the COM this step, world, N m
  std::vector<Real> mass;     // kg
  std::vector<Vec3> inertia;  // principal moments (body frame), kg m^2
  std::vector<Index> shape;   // shape class id (ShapeLibrary index)
  std::vector<Index> first_sphere;  // spheres of body b: [first_sphere[b], first_sphere[b] + n_spheres[b])
  std::vector<Index> n_spheres;
  // Identity: the body's number in the order bodies were added (0, 1, ...). The engine may renumber the arrays
  // (spatial sorting at neighbour rebuilds, SimulationSetup::reorder_every); a body keeps its id.
  std::vector<Index> id;
  std::size_t size() const { return x.size(); }
};

struct SphereArrays {
  std::vector<Vec3> x;        // centre, world, m
  std::vector<Vec3> offset;   // centre in the body frame, m
  std::vector<Real> radius;   // m
  std::vector<Index> body;    // owning body
  std::vector<Index> material;
  std::size_t size() const { return x.size(); }
};

struct ParticleState {
  BodyArrays bodies;
  SphereArrays spheres;
};

}  // namespace granum
